// The perception module's neighbourhood steps, on any Neighbours (a kd-tree or the depth image):
// the cloud's scale, the choice of k, PCA normals. No PCL here.
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "perception/neighbours.hpp"

namespace symgrasp::perception {
namespace detail {
namespace {

/// Covariance of the points `index` names (about their mean).
Eigen::Matrix3d covariance_of(const std::vector<Vec3>& points, const std::vector<int>& index) {
  Vec3 mean = Vec3::Zero();
  for (int j : index) mean += points[std::size_t(j)];
  mean /= double(index.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int j : index) {
    const Vec3 d = points[std::size_t(j)] - mean;
    cov += d * d.transpose();
  }
  return cov / double(index.size());
}


/// Unit vector from `p` toward `viewpoint`; +z if they coincide.
Vec3 toward(const Vec3& p, const Vec3& viewpoint) {
  const Vec3 d = viewpoint - p;
  const double n = d.norm();
  return n > 0.0 ? Vec3(d / n) : Vec3::UnitZ();
}

}  // namespace

CloudScale cloud_scale(const std::vector<Vec3>& points, const Neighbours& neighbours, int k) {
  // Medians over at most this many evenly spaced points: their spread across samples is far below
  // what moves k (measured on the Kinect frames of the generalization configs' tuning half).
  constexpr std::size_t kMaxSamples = 500;
  CloudScale scale;
  if (points.size() < std::size_t(k)) return scale;
  const std::size_t stride = (points.size() + kMaxSamples - 1) / kMaxSamples;
  std::vector<double> spacing, residual;
  std::vector<int> index;
  for (std::size_t i = 0; i < points.size(); i += stride) {
    neighbours.nearest(i, k, index);
    if (int(index.size()) < k) continue;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.compute(covariance_of(points, index), Eigen::EigenvaluesOnly);  // iterative: see pca_normals
    const Vec3 lambda = eig.eigenvalues().cwiseMax(0.0);  // ascending
    residual.push_back(std::sqrt(lambda(0)));
    // k points uniform over a disc of radius r have in-plane variances r²/4 each: the disc's area
    // per point is π r² / k = 2π (λ1 + λ2) / k. Unlike the nearest-neighbour distance this does
    // not grow with the noise off the plane.
    spacing.push_back(std::sqrt(2.0 * kPi * (lambda(1) + lambda(2)) / double(index.size())));
  }
  scale.samples = residual.size();
  scale.spacing = upper_median_in_place(spacing);
  scale.noise = upper_median_in_place(residual);
  return scale;
}

int choose_neighbours(const std::vector<Vec3>& points, const Neighbours& neighbours) {
  constexpr int kFirst = 30, kRounds = 3, kMaxMeasure = 1000;
  constexpr double kMeasureRadius = 0.0075;  // m: 30 neighbours of a real capture's 2.5 mm grid
  if (points.size() < std::size_t(kFirst)) return normal_neighbours_for(CloudScale{}, points.size());
  CloudScale scale = cloud_scale(points, neighbours, kFirst);
  if (!(scale.spacing > 0.0)) return normal_neighbours_for(scale, points.size());
  // Measure the noise over at least a disc of kMeasureRadius: a denser cloud's 30 neighbours can
  // lie within one of a disparity sensor's depth steps (about 3 mm at 1 m), where they are exactly
  // coplanar and the noise reads zero.
  int measured_at = int(std::min<double>(kMaxMeasure, std::ceil(kPi * kMeasureRadius * kMeasureRadius /
                                                                  (scale.spacing * scale.spacing))));
  measured_at = std::min<int>(measured_at, int(points.size()));
  if (measured_at > kFirst) scale = cloud_scale(points, neighbours, measured_at);
  else measured_at = kFirst;
  int k = normal_neighbours_for(scale, points.size());
  for (int round = 0; round < kRounds && k > measured_at; ++round) {
    // Noise comparable to the neighbourhood's radius is under-measured there (the nearest points
    // in 3-D are those displaced alike): measure again over the neighbourhood just chosen.
    measured_at = k;
    scale = cloud_scale(points, neighbours, k);
    const int next = normal_neighbours_for(scale, points.size());
    if (next <= k) break;
    k = next;
  }
  return k;
}

Cloud pca_normals(const std::vector<Vec3>& points, const Vec3& viewpoint, int k, const Neighbours& neighbours) {
  if (k != kNeighboursFromCloud && k < 3)
    throw std::invalid_argument("estimate_normals: k must be 0 (from the cloud) or >= 3, got " + std::to_string(k));
  Cloud out;
  out.points = points;
  if (points.empty()) return out;
  if (k == kNeighboursFromCloud) k = choose_neighbours(points, neighbours);
  out.normals.resize(points.size());
  std::vector<int> index;
  for (std::size_t i = 0; i < points.size(); ++i) {
    neighbours.nearest(i, k, index);
    const Vec3 to_vp = toward(points[i], viewpoint);
    Vec3 n = to_vp;  // too few neighbours (or a degenerate neighbourhood): face the sensor
    if (index.size() >= 3) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      // Iterative, not computeDirect: the closed form's smallest eigenvector is inaccurate when the
      // two in-plane eigenvalues are close (flat faces then read as curved).
      eig.compute(covariance_of(points, index));
      const Vec3 smallest = eig.eigenvectors().col(0);
      if (smallest.allFinite() && eig.eigenvalues()(1) > 0.0) n = smallest.dot(to_vp) < 0.0 ? Vec3(-smallest) : smallest;
    }
    out.normals[i] = n.normalized();
  }
  return out;
}

}  // namespace detail

int normal_neighbours_for(const CloudScale& scale, std::size_t point_count) {
  constexpr double kTilt = 0.05;  // rad: the PCA normal's expected tilt under the noise
  constexpr int kMin = 10, kMax = 200;
  if (!(scale.spacing > 0.0) || !std::isfinite(scale.noise)) return kMin;
  const double k = 2.0 * std::sqrt(kPi) * scale.noise / (scale.spacing * kTilt);
  const double cap = std::max(double(kMin), std::min(double(kMax), double(point_count) / 3.0));
  return int(std::lround(std::clamp(k, double(kMin), cap)));
}

int choose_normal_neighbours(const std::vector<Vec3>& points) {
  // A cloud too small to measure gets the floor without a kd-tree (PCL refuses an empty one).
  if (points.size() < 30) return normal_neighbours_for(CloudScale{}, points.size());
  return detail::choose_neighbours(points, *detail::kdtree_neighbours(points));
}

CloudScale measure_cloud_scale(const std::vector<Vec3>& points, int neighbours) {
  if (neighbours < 3) throw std::invalid_argument("measure_cloud_scale: neighbours must be >= 3, got " + std::to_string(neighbours));
  if (points.size() < std::size_t(neighbours)) return CloudScale{};
  return detail::cloud_scale(points, *detail::kdtree_neighbours(points), neighbours);
}

Cloud estimate_normals(const std::vector<Vec3>& points, const Vec3& viewpoint, int k) {
  if (k != kNeighboursFromCloud && k < 3)
    throw std::invalid_argument("estimate_normals: k must be 0 (from the cloud) or >= 3, got " + std::to_string(k));
  if (points.empty()) return Cloud{};  // PCL refuses an empty kd-tree
  return detail::pca_normals(points, viewpoint, k, *detail::kdtree_neighbours(points));
}

}  // namespace symgrasp::perception
