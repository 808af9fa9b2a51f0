// results.json: the machine-readable record of a run (schema in docs/RESULTS.md).
#include <fmt/format.h>

#include "results/results.hpp"

namespace symgrasp::results {

Json make_results_json(const RunInfo& run, const std::vector<TrialRecord>& records,
                       const std::vector<SummaryEntry>& summaries) {
  const BuildInfo& build = build_info();
  Json doc = Json::object();
  doc["schema_version"] = kResultsSchemaVersion;
  doc["tool"] = Json(Json::Object{{"name", "symgrasp"}, {"version", build.version}, {"revision", build.revision}});
  Json libs = Json::object();
  for (const auto& [name, version] : build.libraries) libs[name] = version;
  doc["libraries"] = libs;
  doc["run"] = Json(Json::Object{{"name", run.name}, {"experiment", run.experiment}, {"config", run.config_path},
                                 {"seed", static_cast<double>(run.seed)}, {"threads", run.threads},
                                 {"wall_ms", run.wall_ms}});
  doc["config"] = run.config_text.empty() ? Json() : Json::parse_yaml(run.config_text, run.config_path);
  std::size_t ok = 0, suspect = 0, failed = 0, skipped = 0;
  for (const auto& r : records) {
    if (r.status == "ok") ++ok;
    else if (r.status == "suspect") ++suspect;
    else if (r.status == "failed") ++failed;
    else ++skipped;
  }
  doc["counts"] = Json(Json::Object{{"trials", records.size()}, {"ok", ok}, {"suspect", suspect}, {"failed", failed},
                                    {"skipped", skipped}});
  Json sums = Json::array();
  for (const auto& s : summaries)
    sums.push_back(Json(Json::Object{{"key", s.key()}, {"group", s.group}, {"metric", s.metric}, {"stat", s.stat},
                                     {"value", s.value}, {"count", s.count}}));
  doc["summaries"] = sums;
  Json recs = Json::array();
  for (const auto& r : records) {
    Json::Object o = r.values;
    o.emplace_back("status", r.status);
    o.emplace_back("reason", r.reason);
    recs.push_back(Json(std::move(o)));
  }
  doc["records"] = recs;
  return doc;
}

std::vector<SummaryEntry> read_summaries(const Json& results, const std::string& source) {
  const Json* version = results.find("schema_version");
  if (!version || !version->is_number())
    throw InputError(source + ": not a symgrasp results.json (no schema_version)");
  if (int(version->as_number()) != kResultsSchemaVersion)
    throw InputError(fmt::format("{}: results schema_version {} is not the supported {}", source,
                                 version->as_number(), kResultsSchemaVersion));
  const Json* sums = results.find("summaries");
  if (!sums || !sums->is_array()) throw InputError(source + ": 'summaries' is missing or not a list");
  std::vector<SummaryEntry> out;
  for (const Json& s : sums->as_array()) {
    const Json *g = s.find("group"), *m = s.find("metric"), *st = s.find("stat"), *v = s.find("value");
    if (!g || !m || !st || !v || !g->is_string() || !m->is_string() || !st->is_string() ||
        !(v->is_number() || v->is_null()))
      throw InputError(source + ": a summary needs group, metric and stat (strings) and a value (a number or null)");
    const Json* c = s.find("count");
    out.push_back({g->as_string(), m->as_string(), st->as_string(), v->as_number(),
                   c && c->is_number() ? std::size_t(c->as_number()) : 0});
  }
  return out;
}

}  // namespace symgrasp::results
