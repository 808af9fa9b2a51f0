// symgrasp results: trial records, the metric registry, results.json, CSV and Markdown tables,
// summaries and the regression check against committed baselines. Plain file formats, each
// written atomically (temporary name, then rename).
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/core.hpp"

namespace symgrasp::results {

/// Largest JSON document parse() reads (results, baselines, journals), bytes: 256 MiB.
inline constexpr std::size_t kMaxJsonBytes = std::size_t(256) << 20;
/// Deepest nesting parse() accepts: symgrasp's own files nest 4 levels.
inline constexpr int kMaxJsonDepth = 64;

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// A small JSON value (json.cpp): objects keep insertion order so files diff cleanly. Parsed
// through yaml-cpp (JSON is YAML 1.2).

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;  ///< null
  Json(std::nullptr_t) {}
  Json(bool b) : value_(b) {}
  Json(int v) : value_(double(v)) {}
  Json(long v) : value_(double(v)) {}
  Json(long long v) : value_(double(v)) {}
  Json(unsigned long v) : value_(double(v)) {}
  Json(unsigned long long v) : value_(double(v)) {}
  Json(double v) : value_(v) {}  ///< NaN and Inf become null when written
  Json(const char* s) : value_(std::string(s)) {}
  Json(std::string s) : value_(std::move(s)) {}
  Json(Array a) : value_(std::move(a)) {}
  Json(Object o) : value_(std::move(o)) {}
  static Json object() { return Json(Object{}); }
  static Json array() { return Json(Array{}); }

  bool is_null() const { return std::holds_alternative<std::monostate>(value_); }
  bool is_bool() const { return std::holds_alternative<bool>(value_); }
  bool is_number() const { return std::holds_alternative<double>(value_); }
  bool is_string() const { return std::holds_alternative<std::string>(value_); }
  bool is_array() const { return std::holds_alternative<Array>(value_); }
  bool is_object() const { return std::holds_alternative<Object>(value_); }

  bool as_bool() const;
  double as_number() const;  ///< NaN for null (a metric that could not be computed)
  const std::string& as_string() const;
  const Array& as_array() const;
  const Object& as_object() const;
  Array& as_array();
  Object& as_object();

  /// Object member (inserted as null when missing, on a non-const object).
  Json& operator[](const std::string& key);
  /// Object member or nullptr.
  const Json* find(const std::string& key) const;
  void push_back(Json v);  ///< array append

  /// Pretty-printed with two-space indent; numbers in the shortest form that reads back exactly.
  std::string dump(int indent = 2) const;
  /// Parses JSON text (nlohmann-json); InputError naming `source` when it is not JSON, is larger
  /// than kMaxJsonBytes or nests deeper than kMaxJsonDepth. No aliases, comments or NaN.
  static Json parse(const std::string& text, const std::string& source);
  /// parse() of a file (regular files only, size checked before reading).
  static Json parse_file(const fs::path& path);
  /// A YAML document (a config's text, already read by the config reader) as a Json value.
  static Json parse_yaml(const std::string& text, const std::string& source);

 private:
  std::variant<std::monostate, bool, double, std::string, Array, Object> value_;
  void dump_to(std::string& out, int indent, int depth) const;
};

/// Typed fields of an object read from a file (`source` names it, with a line where there is one):
/// InputError "SOURCE: field 'KEY': expected a number, found a string" (or "missing").
const Json& json_field(const Json& object, const std::string& key, const std::string& source);
double json_number(const Json& object, const std::string& key, const std::string& source);
const std::string& json_string(const Json& object, const std::string& key, const std::string& source);
const Json::Array& json_array(const Json& object, const std::string& key, const std::string& source);

// ---------------------------------------------------------------------------------------------
// Metric registry (metrics.cpp): one place that says what each number means, so tables, checks
// and plots agree.

enum class Better { kHigher, kLower, kNeither };

struct MetricInfo {
  std::string name;         ///< column and summary name, unit suffix included: "accuracy_mm"
  std::string unit;         ///< "mm", "ms", "%", "" ...
  Better better = Better::kLower;
  bool timing = false;      ///< wall-clock figures: printed by checks, never failed
  double default_tolerance = 0.0;  ///< absolute, in `unit`, for new baselines
  std::string description;
};

/// All registered metrics.
const std::vector<MetricInfo>& metric_registry();
/// The metric called `name`, or nullptr.
const MetricInfo* find_metric(const std::string& name);

// ---------------------------------------------------------------------------------------------
// Trial records and tables (tables.cpp).

/// One trial's row: ordered named values plus status and reason (failures are data).
struct TrialRecord {
  Json::Object values;             ///< column -> value (number, string, bool or null)
  /// "ok" | "suspect" (a completion a verdict rule flags, docs/CONVENTIONS.md §9) | "failed" | "skipped"
  std::string status = "ok";
  std::string reason;              ///< why it failed or was skipped; "" when ok
  void set(const std::string& column, Json value);
  const Json* get(const std::string& column) const;
  double number(const std::string& column) const;  ///< NaN when absent or not a number
  std::string text(const std::string& column) const;  ///< "" when absent or not a string
};

/// CSV (RFC 4180 quoting) of `records` with the given columns in order; status and reason are
/// appended as the last two columns. Missing and NaN values are empty cells.
std::string to_csv(const std::vector<TrialRecord>& records, const std::vector<std::string>& columns);

/// A Markdown table: header row, alignment row, body rows; cells escaped for '|'.
std::string markdown_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

/// Number as text for tables: `digits` after the point; "–" for NaN.
std::string format_number(double value, int digits);

// ---------------------------------------------------------------------------------------------
// Summaries (summary.cpp).

/// One summary number: statistic `stat` of `metric` over the records of `group`.
struct SummaryEntry {
  std::string group;   ///< "all", or an object / method name
  std::string metric;  ///< registered metric name
  std::string stat;    ///< "mean" | "median" | "max" | "min" | "fraction" | "count" | "value"
  double value = 0.0;
  std::size_t count = 0;  ///< number of records that contributed
  std::string key() const { return group + "/" + metric + "/" + stat; }
};

/// Which records a summary reads: those with status ok (the default), or every record with a
/// result (ok and suspect: the mean over all completed rows).
enum class SummaryRows { kOk, kCompleted };
/// mean / median / max / min of the finite values of `column` over the `rows` of `records`.
SummaryEntry summarize(const std::vector<TrialRecord>& records, const std::string& group,
                       const std::string& column, const std::string& stat, SummaryRows rows = SummaryRows::kOk);

// ---------------------------------------------------------------------------------------------
// results.json (results_file.cpp).

constexpr int kResultsSchemaVersion = 1;

struct RunInfo {
  std::string name;         ///< config name (default: the file's stem)
  std::string experiment;
  std::string config_path;
  std::string config_text;  ///< the config file's YAML, echoed into results.json as JSON
  std::uint64_t seed = 0;
  int threads = 1;
  double wall_ms = 0.0;
};

/// Builds the results.json document: schema_version, tool and library versions, git revision,
/// run info, one record per trial, summaries and a failure count.
Json make_results_json(const RunInfo& run, const std::vector<TrialRecord>& records,
                       const std::vector<SummaryEntry>& summaries);
/// Summaries back from a results.json document (InputError naming `source` when malformed).
std::vector<SummaryEntry> read_summaries(const Json& results, const std::string& source);

// ---------------------------------------------------------------------------------------------
// Baselines and the regression check (baseline.cpp).

struct BaselineEntry {
  SummaryEntry summary;   ///< the reference value
  double tolerance = 0.0; ///< absolute, in the metric's unit
};

struct Baseline {
  std::string name;        ///< e.g. "ci-dataset"
  std::string config;      ///< config that produced it
  std::string revision;    ///< git revision that produced it
  std::string reason;      ///< why the numbers are what they are (the commit's message says more)
  std::vector<BaselineEntry> entries;
};

Baseline read_baseline(const fs::path& path);  ///< InputError naming the file on bad content
Json baseline_to_json(const Baseline& b);
/// A baseline from measured summaries, with each metric's registry default tolerance.
Baseline make_baseline(const std::string& name, const std::string& config,
                       const std::vector<SummaryEntry>& measured, const std::string& reason);

enum class Verdict { kPass, kImproved, kRegressed, kMissing, kTiming };
std::string to_string(Verdict v);

struct CheckRow {
  std::string key, metric;
  double baseline = 0, measured = 0, tolerance = 0;
  Verdict verdict = Verdict::kPass;
};

struct CheckReport {
  std::vector<CheckRow> rows;
  bool regressed() const;   ///< any kRegressed or kMissing
  bool improved() const;    ///< any kImproved
  std::string table() const;  ///< aligned text table for the terminal
};

/// Compares measured summaries with the baseline: a change beyond tolerance in the metric's
/// worse direction is a regression (both directions for Better::kNeither), in its better
/// direction "improved: update the baseline"; timings are listed, never failed; a baseline key
/// missing from the results is a regression.
CheckReport check_against_baseline(const Baseline& baseline, const std::vector<SummaryEntry>& measured);

}  // namespace symgrasp::results
