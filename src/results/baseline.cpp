// Baselines (results/baseline/<name>.json) and the regression check.
#include <fmt/format.h>

#include <cmath>

#include "results/results.hpp"

namespace symgrasp::results {

std::string to_string(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "ok";
    case Verdict::kImproved: return "improved: update the baseline";
    case Verdict::kRegressed: return "REGRESSED";
    case Verdict::kMissing: return "MISSING from results";
    case Verdict::kTiming: return "timing (not checked)";
  }
  return "?";
}

Baseline read_baseline(const fs::path& path) {
  const Json doc = Json::parse_file(path);
  const std::string src = path.string();
  Baseline b;
  auto str = [&](const char* key) {
    const Json* v = doc.find(key);
    return v && v->is_string() ? v->as_string() : std::string();
  };
  const Json* version = doc.find("schema_version");
  if (!version || !version->is_number() || int(version->as_number()) != kResultsSchemaVersion)
    throw InputError(src + ": not a symgrasp baseline (schema_version " + std::to_string(kResultsSchemaVersion) +
                     " expected)");
  b.name = str("name");
  b.config = str("config");
  b.revision = str("revision");
  b.reason = str("reason");
  const Json* metrics = doc.find("metrics");
  if (!metrics || !metrics->is_array()) throw InputError(src + ": 'metrics' is missing or not a list");
  for (const Json& m : metrics->as_array()) {
    const Json *g = m.find("group"), *n = m.find("metric"), *s = m.find("stat"), *v = m.find("value"),
               *t = m.find("tolerance");
    if (!g || !n || !s || !v || !t || !g->is_string() || !n->is_string() || !s->is_string() ||
        !(v->is_number() || v->is_null()) || !(t->is_number() && t->as_number() >= 0))
      throw InputError(src + ": every metric needs group, metric and stat (strings), a value (a number or null) and a "
                       "tolerance >= 0");
    BaselineEntry e;
    e.summary = {g->as_string(), n->as_string(), s->as_string(), v->as_number(), 0};
    e.tolerance = t->as_number();
    b.entries.push_back(e);
  }
  return b;
}

Json baseline_to_json(const Baseline& b) {
  Json doc = Json::object();
  doc["schema_version"] = kResultsSchemaVersion;
  doc["name"] = b.name;
  doc["config"] = b.config;
  doc["revision"] = b.revision;
  doc["reason"] = b.reason;
  Json metrics = Json::array();
  for (const auto& e : b.entries)
    metrics.push_back(Json(Json::Object{{"key", e.summary.key()}, {"group", e.summary.group},
                                        {"metric", e.summary.metric}, {"stat", e.summary.stat},
                                        {"value", e.summary.value}, {"tolerance", e.tolerance}}));
  doc["metrics"] = metrics;
  return doc;
}

Baseline make_baseline(const std::string& name, const std::string& config, const std::vector<SummaryEntry>& measured,
                       const std::string& reason) {
  Baseline b;
  b.name = name;
  b.config = config;
  b.revision = build_info().revision;
  b.reason = reason;
  for (const auto& s : measured) {
    const MetricInfo* info = find_metric(s.metric);
    b.entries.push_back({s, info ? info->default_tolerance : 0.0});
  }
  return b;
}

bool CheckReport::regressed() const {
  for (const auto& r : rows)
    if (r.verdict == Verdict::kRegressed || r.verdict == Verdict::kMissing) return true;
  return false;
}

bool CheckReport::improved() const {
  for (const auto& r : rows)
    if (r.verdict == Verdict::kImproved) return true;
  return false;
}

std::string CheckReport::table() const {
  std::size_t w = 6;
  for (const auto& r : rows) w = std::max(w, r.key.size());
  std::string out = fmt::format("{:<{}}  {:>12}  {:>12}  {:>10}  {}\n", "metric", w, "baseline", "measured", "tolerance", "verdict");
  for (const auto& r : rows)
    out += fmt::format("{:<{}}  {:>12.6g}  {:>12.6g}  {:>10.4g}  {}\n", r.key, w, r.baseline, r.measured, r.tolerance,
                       to_string(r.verdict));
  return out;
}

CheckReport check_against_baseline(const Baseline& baseline, const std::vector<SummaryEntry>& measured) {
  CheckReport report;
  for (const auto& e : baseline.entries) {
    CheckRow row;
    row.key = e.summary.key();
    row.metric = e.summary.metric;
    row.baseline = e.summary.value;
    row.tolerance = e.tolerance;
    const SummaryEntry* m = nullptr;
    for (const auto& s : measured)
      if (s.key() == row.key) { m = &s; break; }
    const MetricInfo* info = find_metric(e.summary.metric);
    if (!m) {
      row.measured = std::numeric_limits<double>::quiet_NaN();
      row.verdict = info && info->timing ? Verdict::kTiming : Verdict::kMissing;
      report.rows.push_back(row);
      continue;
    }
    row.measured = m->value;
    if (info && info->timing) {
      row.verdict = Verdict::kTiming;
    } else if (std::isnan(row.baseline) || std::isnan(row.measured)) {
      // A metric that could not be computed before and still cannot is unchanged; any other
      // change between "computed" and "not computed" is a regression to look at.
      row.verdict = std::isnan(row.baseline) && std::isnan(row.measured) ? Verdict::kPass : Verdict::kRegressed;
    } else {
      const double diff = row.measured - row.baseline;
      const Better better = info ? info->better : Better::kNeither;
      const double worse = better == Better::kHigher ? -diff : diff;  // > 0: got worse
      if (better == Better::kNeither) row.verdict = std::abs(diff) > e.tolerance ? Verdict::kRegressed : Verdict::kPass;
      else if (worse > e.tolerance) row.verdict = Verdict::kRegressed;
      else if (-worse > e.tolerance) row.verdict = Verdict::kImproved;
      else row.verdict = Verdict::kPass;
    }
    report.rows.push_back(row);
  }
  // Timings measured in this run are shown too (baselines do not hold them).
  for (const auto& s : measured) {
    const MetricInfo* info = find_metric(s.metric);
    if (!info || !info->timing) continue;
    bool listed = false;
    for (const auto& r : report.rows) listed |= r.key == s.key();
    if (!listed)
      report.rows.push_back({s.key(), s.metric, std::numeric_limits<double>::quiet_NaN(), s.value, 0.0, Verdict::kTiming});
  }
  return report;
}

}  // namespace symgrasp::results
