// Internal to the perception module: nearest neighbours of a cloud's own points, from a kd-tree
// (any cloud; pcl_backend.cpp) or from the depth image the points came from (organized.cpp), and
// the steps built on them (normals.cpp): the cloud's scale, the choice of k, PCA normals.
#pragma once

#include <memory>
#include <vector>

#include "perception/perception.hpp"

namespace symgrasp::perception::detail {

/// The k nearest neighbours of a cloud's own points.
class Neighbours {
 public:
  virtual ~Neighbours() = default;
  /// The indices of the (at most) k points nearest to point i, i itself included, in no particular
  /// order. Not thread-safe: one query at a time.
  virtual void nearest(std::size_t i, int k, std::vector<int>& out) const = 0;
};

/// A kd-tree over `points` (PCL's, float coordinates about the points' mean). `points` must outlive it.
std::unique_ptr<Neighbours> kdtree_neighbours(const std::vector<Vec3>& points);

/// Exact 3-D nearest neighbours of points that came from pixels of a depth image, found through
/// the image: point i's k nearest lie within a pixel window whose half-width follows from the k-th
/// distance and the point's depth (a point within d of p, camera depth z, projects at most
/// f·d·(1 + |u − c|/f)/(z − d) pixels away), so the window grows until it holds them all (at most
/// 64 pixels; beyond, the nearest within it). Only the given points are neighbours (one cluster's).
/// \param pixel_of_point the pixel (v·width + u) of each point; the points must be distinct pixels.
std::unique_ptr<Neighbours> pixel_neighbours(const std::vector<Vec3>& points, const std::vector<int>& pixel_of_point,
                                             const Intrinsics& K, const Pose& world_T_camera);

/// measure_cloud_scale over `neighbours`.
CloudScale cloud_scale(const std::vector<Vec3>& points, const Neighbours& neighbours, int k);
/// choose_normal_neighbours over `neighbours`.
int choose_neighbours(const std::vector<Vec3>& points, const Neighbours& neighbours);
/// estimate_normals over `neighbours` (k >= 3, or kNeighboursFromCloud).
Cloud pca_normals(const std::vector<Vec3>& points, const Vec3& viewpoint, int k, const Neighbours& neighbours);

}  // namespace symgrasp::perception::detail
