// The tuning / held-aside tables (split_tables.hpp).
#include "app/split_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace symgrasp::app {
namespace {

using results::format_number;
using results::SummaryRows;
using results::TrialRecord;

constexpr double kGarbageMm = 15.0;  // an ok completion this far off the truth is garbage

struct Counts {
  std::size_t ok = 0, suspect = 0, failed = 0, garbage = 0, symmetry_rows = 0, symmetry_found = 0;
};

Counts count(const std::vector<TrialRecord>& rows) {
  Counts c;
  for (const auto& r : rows) {
    c.ok += r.status == "ok";
    c.suspect += r.status == "suspect";
    c.failed += r.status == "failed";
    c.garbage += r.status == "ok" && r.number("accuracy_mm") > kGarbageMm;
    if (const results::Json* found = r.get("symmetry_found"); found && found->is_bool()) {
      ++c.symmetry_rows;
      c.symmetry_found += found->as_bool();
    }
  }
  return c;
}

double mean(const std::vector<TrialRecord>& rows, const char* metric, SummaryRows which) {
  return results::summarize(rows, "", metric, "mean", which).value;
}

}  // namespace

const std::vector<std::string>& split_halves() {
  static const std::vector<std::string> halves{"tuning", "held"};
  return halves;
}

const std::vector<std::string>& split_categories() {
  static const std::vector<std::string> categories{"rotational", "linear", "rotational+linear", "irregular", "unknown"};
  return categories;
}

bool in_split_group(const std::string& category, const std::string& group) {
  return category == group || (group == "rotational+linear" && (category == "rotational" || category == "linear"));
}

namespace {

/// A run's rows sorted for the split tables.
struct SplitRows {
  /// By (half, category group, variant): a row is in every group of split_categories() its category belongs to.
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<TrialRecord>> by_group;
  std::map<std::pair<std::string, std::string>, std::vector<TrialRecord>> by_object;  ///< by (object, variant)
};

/// The rows whose variant is one of what.variants, by group and by object.
SplitRows sort_rows(const ExperimentContext& ctx, const SplitTables& what) {
  SplitRows out;
  const std::set<std::string> variants(what.variants.begin(), what.variants.end());
  for (const auto& r : ctx.records) {
    const std::string v = what.variant_of(r);
    if (!variants.count(v)) continue;
    for (const auto& group : split_categories())
      if (in_split_group(r.text("category"), group)) out.by_group[{r.text("half"), group, v}].push_back(r);
    out.by_object[{r.text("object"), v}].push_back(r);
  }
  return out;
}

/// One row of the halves table for HALF/CATEGORY/VARIANT, with its summaries pushed to the run's:
/// the metric means over the ok and over all completed rows, the garbage and failed counts, and
/// symmetry_found's fraction where rows carry it.
std::vector<std::string> group_row(ExperimentContext& ctx, const std::string& half, const std::string& category,
                                   const std::string& v, const std::vector<TrialRecord>& subset) {
  std::set<std::string> objects;
  for (const auto& r : subset) objects.insert(r.text("object"));
  const Counts c = count(subset);
  const std::string group = half + "/" + category + "/" + v;
  for (const char* metric : {"completeness_mm", "accuracy_mm", "fscore_5mm"}) {
    auto e = results::summarize(subset, group, metric, "mean");
    if (e.count) ctx.summaries.push_back(e);
  }
  for (const char* metric : {"completeness_mm", "accuracy_mm"}) {
    auto e = results::summarize(subset, group + "-completed", metric, "mean", SummaryRows::kCompleted);
    if (e.count) ctx.summaries.push_back(e);
  }
  ctx.summaries.push_back({group, "garbage_ok_trials", "value", double(c.garbage), subset.size()});
  ctx.summaries.push_back({group, "failed_trials", "value", double(c.failed), subset.size()});
  if (c.symmetry_rows)
    ctx.summaries.push_back({group, "symmetry_found", "fraction", double(c.symmetry_found) / double(c.symmetry_rows),
                             c.symmetry_rows});
  return {half, category, v, std::to_string(objects.size()), fmt::format("{}/{}/{}", c.ok, c.suspect, c.failed),
          format_number(mean(subset, "completeness_mm", SummaryRows::kCompleted), 2),
          format_number(mean(subset, "accuracy_mm", SummaryRows::kCompleted), 2),
          format_number(mean(subset, "completeness_mm", SummaryRows::kOk), 2),
          format_number(mean(subset, "accuracy_mm", SummaryRows::kOk), 2),
          format_number(mean(subset, "fscore_5mm", SummaryRows::kOk), 3),
          c.symmetry_rows ? format_number(100.0 * double(c.symmetry_found) / double(c.symmetry_rows), 0) : "–",
          std::to_string(c.garbage)};
}

/// The per-object table: each method's completeness (all completed rows) and counts, and the
/// difference of the two variants `what.difference` names. Adds it to the page; returns its markdown.
std::string object_table(ExperimentContext& ctx, const SplitTables& what, const SplitRows& sorted) {
  std::vector<std::string> object_header{"object", "half", "category"};
  for (const auto& v : what.variants) {
    object_header.push_back(v + " completeness (mm)");
    object_header.push_back(v + " ok/suspect/failed");
  }
  if (what.difference)
    object_header.push_back(fmt::format("{} − {} completeness (mm)", what.difference->first, what.difference->second));
  std::vector<std::vector<std::string>> object_rows;
  for (std::size_t o = 0; o < ctx.objects.size(); ++o) {
    const std::string name = ctx.objects[o].spec.full_name();
    std::vector<std::string> row{name, ctx.halves[o], ctx.objects[o].spec.truth.category};
    std::map<std::string, double> completeness;
    for (const auto& v : what.variants) {
      const auto it = sorted.by_object.find({name, v});
      const std::vector<TrialRecord> none;
      const std::vector<TrialRecord>& subset = it == sorted.by_object.end() ? none : it->second;
      completeness[v] = mean(subset, "completeness_mm", SummaryRows::kCompleted);
      const Counts c = count(subset);
      row.push_back(format_number(completeness[v], 2));
      row.push_back(fmt::format("{}/{}/{}", c.ok, c.suspect, c.failed));
    }
    if (what.difference)
      row.push_back(format_number(completeness[what.difference->first] - completeness[what.difference->second], 2));
    object_rows.push_back(row);
  }
  ctx.add_table("Tuning and held-aside halves", "Per object: completeness over all completed rows.", object_header,
                object_rows);
  return "\n" + results::markdown_table(object_header, object_rows);
}

}  // namespace

std::string split_tables(ExperimentContext& ctx, const SplitTables& what) {
  if (ctx.halves.empty()) return "";
  const SplitRows sorted = sort_rows(ctx, what);
  std::vector<std::vector<std::string>> rows;
  for (const auto& half : split_halves())
    for (const auto& category : split_categories())
      for (const auto& v : what.variants) {
        const auto it = sorted.by_group.find({half, category, v});
        if (it != sorted.by_group.end()) rows.push_back(group_row(ctx, half, category, v, it->second));
      }
  const std::vector<std::string> header{"half", "category", "method", "objects", "ok/suspect/failed",
                                        "completeness all (mm)", "accuracy all (mm)", "completeness ok (mm)",
                                        "accuracy ok (mm)", "F@5mm ok", "symmetry found (%)", "ok rows > 15 mm"};
  const std::string caption =
      "Objects sorted by name: the first half (rounded up) is the tuning half, on which parameters are chosen; "
      "the second is held aside and reported beside it. Means over all completed rows (ok and suspect) and over "
      "the ok rows; the last column counts ok rows whose accuracy exceeds 15 mm (garbage the verdict rules let "
      "through).";
  std::string md = "\n## Tuning and held-aside halves\n\n" + caption + "\n\n" + results::markdown_table(header, rows);
  ctx.add_table("Tuning and held-aside halves", caption, header, rows);
  md += object_table(ctx, what, sorted);
  return md;
}

std::vector<std::string> split_columns(const ExperimentContext& ctx, std::vector<std::string> columns) {
  if (ctx.halves.empty()) return columns;
  auto at = std::find(columns.begin(), columns.end(), "trial");
  at = at == columns.end() ? columns.begin() : at + 1;
  columns.insert(at, {"half", "category"});
  return columns;
}

}  // namespace symgrasp::app
