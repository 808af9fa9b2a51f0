// The perception module's only translation unit with PCL headers (≈ 11 s and 0.65 GB of compiler
// memory, docs/BUILDING.md, "Build cost"): normal estimation, voxel grid, RANSAC plane and Euclidean
// clustering. Everything else in the module works on symgrasp types.
#include "perception/perception.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace symgrasp::perception {
namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

/// PCL cloud of `points` − `origin` (floats). Shifting to a local origin keeps float precision
/// where PCL accumulates covariances.
PclCloud::Ptr to_pcl(const std::vector<Vec3>& points, const Vec3& origin = Vec3::Zero()) {
  auto cloud = pcl::make_shared<PclCloud>();
  cloud->reserve(points.size());
  for (const Vec3& p : points) {
    const Vec3 q = p - origin;
    cloud->push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                   static_cast<float>(q.z())));
  }
  cloud->width = static_cast<std::uint32_t>(cloud->size());
  cloud->height = 1;
  cloud->is_dense = true;  // callers never pass NaN/Inf (back_project filters them)
  return cloud;
}

Vec3 mean_of(const std::vector<Vec3>& points) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : points) sum += p;
  return points.empty() ? sum : Vec3(sum / static_cast<double>(points.size()));
}

/// Unit vector from `p` toward `viewpoint`; +z if they coincide.
Vec3 toward(const Vec3& p, const Vec3& viewpoint) {
  const Vec3 d = viewpoint - p;
  const double n = d.norm();
  return n > 0.0 ? Vec3(d / n) : Vec3::UnitZ();
}

}  // namespace

namespace {

/// A cloud shifted to its mean (float precision where PCL accumulates) with its kd-tree, built once
/// for every neighbourhood size measured on it.
struct IndexedCloud {
  Vec3 origin;
  pcl::search::KdTree<pcl::PointXYZ> tree;
  explicit IndexedCloud(const std::vector<Vec3>& points) : origin(mean_of(points)) { tree.setInputCloud(to_pcl(points, origin)); }
};

CloudScale scale_of(const IndexedCloud& indexed, const std::vector<Vec3>& points, int neighbours) {
  constexpr std::size_t kMaxSamples = 2000;
  CloudScale scale;
  if (points.size() < std::size_t(neighbours)) return scale;
  const std::size_t stride = (points.size() + kMaxSamples - 1) / kMaxSamples;
  std::vector<double> spacing, residual;
  std::vector<int> index;
  std::vector<float> squared;
  for (std::size_t i = 0; i < points.size(); i += stride) {
    if (indexed.tree.nearestKSearch(int(i), neighbours, index, squared) < neighbours) continue;
    Vec3 mean = Vec3::Zero();
    for (int j : index) mean += points[std::size_t(j)] - indexed.origin;
    mean /= double(index.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int j : index) {
      const Vec3 d = points[std::size_t(j)] - indexed.origin - mean;
      cov += d * d.transpose();
    }
    cov /= double(index.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
    const Vec3 lambda = eig.eigenvalues().cwiseMax(0.0);  // ascending
    residual.push_back(std::sqrt(lambda(0)));
    // k points uniform over a disc of radius r have in-plane variances r²/4 each: the disc's area
    // per point is π r² / k = 2π (λ1 + λ2) / k. Unlike the nearest-neighbour distance this does
    // not grow with the noise off the plane.
    spacing.push_back(std::sqrt(2.0 * M_PI * (lambda(1) + lambda(2)) / double(index.size())));
  }
  auto median = [](std::vector<double>& v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  scale.samples = residual.size();
  scale.spacing = median(spacing);
  scale.noise = median(residual);
  return scale;
}

}  // namespace

CloudScale measure_cloud_scale(const std::vector<Vec3>& points, int neighbours) {
  if (neighbours < 3) throw std::invalid_argument("measure_cloud_scale: neighbours must be >= 3, got " + std::to_string(neighbours));
  if (points.size() < std::size_t(neighbours)) return CloudScale{};
  return scale_of(IndexedCloud(points), points, neighbours);
}

int normal_neighbours_for(const CloudScale& scale, std::size_t point_count) {
  constexpr double kTilt = 0.05;  // rad: the PCA normal's expected tilt under the noise
  constexpr int kMin = 10, kMax = 200;
  if (!(scale.spacing > 0.0) || !std::isfinite(scale.noise)) return kMin;
  const double k = 2.0 * std::sqrt(M_PI) * scale.noise / (scale.spacing * kTilt);
  const double cap = std::max(double(kMin), std::min(double(kMax), double(point_count) / 3.0));
  return int(std::lround(std::clamp(k, double(kMin), cap)));
}

int choose_normal_neighbours(const std::vector<Vec3>& points) {
  constexpr int kFirst = 30, kRounds = 3, kMaxMeasure = 1000;
  constexpr double kMeasureRadius = 0.0075;  // m: 30 neighbours of a real capture's 2.5 mm grid
  if (points.size() < std::size_t(kFirst)) return normal_neighbours_for(CloudScale{}, points.size());
  const IndexedCloud indexed(points);
  CloudScale scale = scale_of(indexed, points, kFirst);
  if (!(scale.spacing > 0.0)) return normal_neighbours_for(scale, points.size());
  // Measure the noise over at least a disc of kMeasureRadius: a denser cloud's 30 neighbours can
  // lie within one of a disparity sensor's depth steps (about 3 mm at 1 m), where they are exactly
  // coplanar and the noise reads zero.
  int measured_at = int(std::min<double>(kMaxMeasure, std::ceil(M_PI * kMeasureRadius * kMeasureRadius /
                                                                  (scale.spacing * scale.spacing))));
  measured_at = std::min<int>(measured_at, int(points.size()));
  if (measured_at > kFirst) scale = scale_of(indexed, points, measured_at);
  else measured_at = kFirst;
  int k = normal_neighbours_for(scale, points.size());
  for (int round = 0; round < kRounds && k > measured_at; ++round) {
    // Noise comparable to the neighbourhood's radius is under-measured there (the nearest points
    // in 3-D are those displaced alike): measure again over the neighbourhood just chosen.
    measured_at = k;
    scale = scale_of(indexed, points, k);
    const int next = normal_neighbours_for(scale, points.size());
    if (next <= k) break;
    k = next;
  }
  return k;
}

Cloud estimate_normals(const std::vector<Vec3>& points, const Vec3& viewpoint, int k) {
  if (k != kNeighboursFromCloud && k < 3)
    throw std::invalid_argument("estimate_normals: k must be 0 (from the cloud) or >= 3, got " + std::to_string(k));
  Cloud out;
  out.points = points;
  if (points.empty()) return out;
  if (k == kNeighboursFromCloud) k = choose_normal_neighbours(points);

  const Vec3 origin = mean_of(points);
  const auto cloud = to_pcl(points, origin);
  const Vec3 vp = viewpoint - origin;

  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;  // single-threaded (not the OMP variant)
  ne.setInputCloud(cloud);
  ne.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setKSearch(k);
  // Pitfall 11: without this PCL orients toward sensor_origin_ = (0, 0, 0).
  ne.setViewPoint(static_cast<float>(vp.x()), static_cast<float>(vp.y()), static_cast<float>(vp.z()));
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);

  out.normals.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    Vec3 n = i < normals.size() ? normals[i].getNormalVector3fMap().cast<double>() : Vec3(Vec3::Zero());
    const Vec3 to_vp = toward(points[i], viewpoint);
    const double norm = n.norm();
    if (!n.allFinite() || norm < 0.5) {
      n = to_vp;  // too few neighbours (or a degenerate neighbourhood): face the sensor
    } else {
      n /= norm;  // renormalize in double precision
      if (n.dot(to_vp) < 0.0) n = -n;  // PCL flipped in float; re-check in double
    }
    out.normals[i] = n;
  }
  return out;
}

std::vector<Vec3> voxel_downsample(const std::vector<Vec3>& points, double voxel) {
  if (!(voxel > 0.0) || points.empty()) return points;
  const auto cloud = to_pcl(points);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(cloud);
  const float leaf = static_cast<float>(voxel);
  grid.setLeafSize(leaf, leaf, leaf);
  PclCloud filtered;
  grid.filter(filtered);
  std::vector<Vec3> out;
  out.reserve(filtered.size());
  for (const auto& p : filtered) out.push_back(p.getVector3fMap().cast<double>());
  return out;
}

TableFit fit_table_plane(const std::vector<Vec3>& world_points, const PerceptionOptions& options) {
  if (world_points.size() < 3)
    throw std::runtime_error("no table plane found: " + std::to_string(world_points.size()) +
                             " valid points (a plane needs at least 3)");
  if (!(options.table_inlier_threshold > 0.0) || options.table_max_iterations < 1)
    throw std::invalid_argument("fit_table_plane: table_inlier_threshold must be > 0 and "
                                "table_max_iterations >= 1");
  const auto cloud = to_pcl(world_points);
  // random = false (the default): PCL seeds its own generator with a constant, so the same points
  // give the same plane on every run (docs/CONVENTIONS.md §5). Never pass random = true.
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(options.table_inlier_threshold);
  seg.setMaxIterations(options.table_max_iterations);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  if (coefficients.values.size() != 4 || inliers.indices.size() < 3)
    throw std::runtime_error("no table plane found: RANSAC over " +
                             std::to_string(world_points.size()) + " points returned no plane model");
  Vec3 n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  double d = coefficients.values[3];
  const double norm = n.norm();
  if (!(norm > 0.0) || !std::isfinite(d))
    throw std::runtime_error("no table plane found: degenerate plane coefficients");
  n /= norm;
  d /= norm;
  if (n.z() < 0.0) {  // orient up
    n = -n;
    d = -d;
  }
  TableFit fit;
  fit.plane.normal = n;
  fit.plane.offset = d;
  fit.inliers = inliers.indices.size();
  return fit;
}

std::vector<std::vector<int>> euclidean_clusters(const std::vector<Vec3>& points, double tolerance,
                                                 int min_points, int max_points) {
  if (!(tolerance > 0.0))
    throw std::invalid_argument("euclidean_clusters: tolerance must be > 0");
  std::vector<std::vector<int>> clusters;
  if (points.empty()) return clusters;
  const auto cloud = to_pcl(points);
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(std::max(1, min_points));
  ec.setMaxClusterSize(std::max(1, max_points));
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  clusters.reserve(found.size());
  for (const auto& c : found) {
    std::vector<int> indices(c.indices.begin(), c.indices.end());
    std::sort(indices.begin(), indices.end());
    if (!indices.empty()) clusters.push_back(std::move(indices));
  }
  // PCL orders clusters by size with an unstable sort: order by smallest index instead.
  std::sort(clusters.begin(), clusters.end(),
            [](const std::vector<int>& a, const std::vector<int>& b) { return a.front() < b.front(); });
  return clusters;
}

}  // namespace symgrasp::perception
