// Summary statistics over trial records.
#include <algorithm>
#include <cmath>

#include "results/results.hpp"

namespace symgrasp::results {

SummaryEntry summarize(const std::vector<TrialRecord>& records, const std::string& group,
                       const std::string& column, const std::string& stat, SummaryRows rows) {
  std::vector<double> v;
  for (const auto& r : records) {
    const bool counted = r.status == "ok" || (rows == SummaryRows::kCompleted && r.status == "suspect");
    if (!counted) continue;
    const Json* x = r.get(column);
    if (!x) continue;
    if (x->is_bool()) v.push_back(x->as_bool() ? 1.0 : 0.0);
    else if (x->is_number() && std::isfinite(x->as_number())) v.push_back(x->as_number());
  }
  SummaryEntry e{group, column, stat, std::numeric_limits<double>::quiet_NaN(), v.size()};
  if (stat == "count") { e.value = double(v.size()); return e; }
  if (v.empty()) return e;
  if (stat == "mean" || stat == "fraction") {
    double s = 0;
    for (double x : v) s += x;
    e.value = s / double(v.size());
  } else if (stat == "median") {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    e.value = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  } else if (stat == "max") {
    e.value = *std::max_element(v.begin(), v.end());
  } else if (stat == "min") {
    e.value = *std::min_element(v.begin(), v.end());
  } else {
    throw std::invalid_argument("summarize: unknown statistic '" + stat + "'");
  }
  return e;
}

}  // namespace symgrasp::results
