// Surface metrics of a completion against the ground truth: accuracy and completeness (Middlebury,
// Seitz et al. CVPR 2006), Chamfer-L1, precision/recall/F-score (Tanks and Temples, Knapitsch et al.
// 2017) and Hausdorff distances, assembled from the two directed distance sets.
#include "eval/eval.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace symgrasp::eval {
namespace {

void check_options(const SurfaceMetricsOptions& options, const char* caller) {
  if (options.ground_truth_samples == 0)
    throw std::invalid_argument(std::string(caller) +
                                ": expected options.ground_truth_samples > 0, got 0");
  for (double t : options.fscore_thresholds)
    if (!(std::isfinite(t) && t > 0.0)) {
      std::ostringstream message;
      message << caller << ": expected every options.fscore_thresholds entry to be a finite distance > 0 "
              << "(metres), got " << t;
      throw std::invalid_argument(message.str());
    }
}

// Fraction of `d` strictly below `threshold`.
double fraction_below(const std::vector<double>& d, double threshold) {
  const auto below = std::count_if(d.begin(), d.end(), [threshold](double x) { return x < threshold; });
  return static_cast<double>(below) / static_cast<double>(d.size());
}

// Everything in SurfaceMetrics follows from the two directed distance sets.
SurfaceMetrics assemble(const std::vector<double>& accuracy, const std::vector<double>& completeness,
                        const std::vector<double>& thresholds) {
  SurfaceMetrics m;
  m.accuracy = distance_stats(accuracy);
  m.completeness = distance_stats(completeness);
  m.chamfer_l1 = 0.5 * (m.accuracy.mean + m.completeness.mean);
  m.hausdorff = std::max(m.accuracy.max, m.completeness.max);
  m.hausdorff_p95 = std::max(m.accuracy.p95, m.completeness.p95);
  m.thresholds = thresholds;
  for (double t : thresholds) {
    const double p = fraction_below(accuracy, t);
    const double r = fraction_below(completeness, t);
    m.precision.push_back(p);
    m.recall.push_back(r);
    m.fscore.push_back(p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0);
  }
  return m;
}

}  // namespace

double SurfaceMetrics::fscore_at(double threshold) const {
  for (std::size_t i = 0; i < thresholds.size(); ++i)
    if (std::abs(thresholds[i] - threshold) <= 1e-9 * std::max(std::abs(thresholds[i]), std::abs(threshold)))
      return fscore[i];
  std::ostringstream message;
  message << "SurfaceMetrics::fscore_at: expected one of the evaluated thresholds {";
  for (std::size_t i = 0; i < thresholds.size(); ++i) message << (i ? ", " : "") << thresholds[i];
  message << "} (metres), got " << threshold;
  throw std::invalid_argument(message.str());
}

SurfaceMetrics compare_to_mesh(const std::vector<Vec3>& completed_points, const Mesh& ground_truth,
                               RandomStream& rng, const SurfaceMetricsOptions& options) {
  if (completed_points.empty())
    throw std::invalid_argument("compare_to_mesh: expected at least one completed point, got none");
  if (ground_truth.empty())
    throw std::invalid_argument("compare_to_mesh: expected a ground-truth mesh with faces, got an empty mesh");
  check_options(options, "compare_to_mesh");

  const MeshDistance to_ground_truth(ground_truth);
  const std::vector<Vec3> ground_truth_samples =
      sample_surface(ground_truth, options.ground_truth_samples, rng).points;
  const PointDistance to_completion(completed_points);
  return assemble(to_ground_truth.distances(completed_points), to_completion.distances(ground_truth_samples),
                  options.fscore_thresholds);
}

SurfaceMetrics compare_meshes(const Mesh& completed, const Mesh& ground_truth, RandomStream& rng,
                              const SurfaceMetricsOptions& options) {
  if (completed.empty())
    throw std::invalid_argument("compare_meshes: expected a completed mesh with faces, got an empty mesh");
  if (ground_truth.empty())
    throw std::invalid_argument("compare_meshes: expected a ground-truth mesh with faces, got an empty mesh");
  check_options(options, "compare_meshes");

  // Ground truth first: its samples are those compare_to_mesh draws from the same stream.
  const std::vector<Vec3> ground_truth_samples =
      sample_surface(ground_truth, options.ground_truth_samples, rng).points;
  const std::vector<Vec3> completed_samples = sample_surface(completed, options.ground_truth_samples, rng).points;
  const MeshDistance to_ground_truth(ground_truth);
  const MeshDistance to_completion(completed);
  return assemble(to_ground_truth.distances(completed_samples), to_completion.distances(ground_truth_samples),
                  options.fscore_thresholds);
}

}  // namespace symgrasp::eval
