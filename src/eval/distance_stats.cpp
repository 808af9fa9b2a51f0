// Summary statistics of distance sets: mean, median, 95th percentile (linear interpolation between
// order statistics, Hyndman & Fan 1996 type 7) and maximum.
#include "eval/eval.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace symgrasp::eval {
namespace {

// q-quantile of ascending, non-empty `sorted` by linear interpolation at h = (n − 1)·q.
double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

DistanceStats distance_stats(std::vector<double> d) {
  if (d.empty())
    throw std::invalid_argument("distance_stats: expected at least one distance, got none");
  if (std::any_of(d.begin(), d.end(), [](double x) { return std::isnan(x); }))
    throw std::invalid_argument("distance_stats: expected numbers, got a NaN distance");
  std::sort(d.begin(), d.end());
  // Summed in ascending order: the result depends on the values only, not on their order.
  double sum = 0.0;
  for (double x : d) sum += x;
  DistanceStats s;
  s.count = d.size();
  s.mean = sum / static_cast<double>(d.size());
  s.median = quantile_of_sorted(d, 0.5);
  s.p95 = quantile_of_sorted(d, 0.95);
  s.max = d.back();
  return s;
}

}  // namespace symgrasp::eval
