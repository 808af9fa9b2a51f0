// The perception module's only translation unit with PCL headers (≈ 11 s and 0.65 GB of compiler
// memory, docs/BUILDING.md, "Build cost"): the kd-tree, voxel grid, RANSAC plane and Euclidean
// clustering. Everything else in the module works on symgrasp types.
#include "perception/perception.hpp"
#include "perception/neighbours.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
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

}  // namespace

namespace detail {
namespace {

/// PCL's kd-tree over a cloud shifted to its mean (float precision where FLANN measures distances).
class KdTreeNeighbours final : public Neighbours {
 public:
  explicit KdTreeNeighbours(const std::vector<Vec3>& points) { tree_.setInputCloud(to_pcl(points, mean_of(points))); }
  void nearest(std::size_t i, int k, std::vector<int>& out) const override {
    const int found = tree_.nearestKSearch(int(i), k, out, squared_);
    out.resize(std::size_t(std::max(found, 0)));
  }

 private:
  pcl::search::KdTree<pcl::PointXYZ> tree_;
  mutable std::vector<float> squared_;
};

}  // namespace

std::unique_ptr<Neighbours> kdtree_neighbours(const std::vector<Vec3>& points) {
  return std::make_unique<KdTreeNeighbours>(points);
}

}  // namespace detail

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
  // RANSAC draws and scores its hypotheses on at most kRansacPoints evenly spaced points (a frame
  // has 300 000: scoring every one of them was most of perception's time); the plane is then
  // refitted to every point within the threshold.
  constexpr std::size_t kRansacPoints = 20000;
  const std::vector<Vec3> subset = evenly_spaced(world_points, kRansacPoints);
  const Vec3 origin = mean_of(subset);
  const auto cloud = to_pcl(subset, origin);
  // random = false (the default): PCL seeds its own generator with a constant, so the same points
  // give the same plane on every run (docs/CONVENTIONS.md §5). Never pass random = true.
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(false);  // refitted below, to all points, in double precision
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
  Vec3 n0(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  double d0 = coefficients.values[3];
  const double norm = n0.norm();
  if (!(norm > 0.0) || !std::isfinite(d0))
    throw std::runtime_error("no table plane found: degenerate plane coefficients");
  n0 /= norm;
  d0 = d0 / norm - n0.dot(origin);  // back from the shifted frame
  // Least-squares refit (PCA) to every point within the threshold of the RANSAC plane, in one pass:
  // first and second moments about `origin` (a point of the table's region: no cancellation).
  const double t = options.table_inlier_threshold;
  Vec3 sum = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  std::size_t count = 0;
  for (const Vec3& p : world_points) {
    if (std::abs(n0.dot(p) + d0) > t) continue;
    const Vec3 q = p - origin;
    sum += q;
    second.noalias() += q * q.transpose();
    ++count;
  }
  const Vec3 mean_q = sum / double(std::max<std::size_t>(count, 1));
  const Eigen::Matrix3d cov = second / double(std::max<std::size_t>(count, 1)) - mean_q * mean_q.transpose();
  Vec3 normal = n0;
  if (count >= 3) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    if (eig.eigenvectors().col(0).allFinite()) normal = eig.eigenvectors().col(0).normalized();
  }
  if (normal.z() < 0.0) normal = -normal;  // orient up
  TableFit fit;
  fit.plane.normal = normal;
  fit.plane.offset = -normal.dot(mean_q + origin);
  fit.inliers = count;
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
