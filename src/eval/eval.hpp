// symgrasp eval: how close a completed shape is to the ground truth. Distances from points to a
// triangle mesh (AABB tree) and to a point set (kd-tree), area-weighted surface sampling, and the
// surface metrics every experiment reports: accuracy, completeness, Chamfer-L1, F-score and
// Hausdorff distance. Units: metres in and out (reports convert to millimetres). CGAL stays behind
// this header (pimpl): including it costs nothing of CGAL's compile time or compiler flags.
#pragma once

#include "core/core.hpp"

#include <cstddef>
#include <memory>
#include <vector>

namespace symgrasp::eval {

// ---------------------------------------------------------------------------------------------
// Summary statistics of a set of distances (distance_stats.cpp).

/// Summary of a set of distances, in the distances' unit (metres throughout this module).
struct DistanceStats {
  double mean = 0.0;
  double median = 0.0;     ///< 50th percentile, linear interpolation (see distance_stats)
  double p95 = 0.0;        ///< 95th percentile, linear interpolation (see distance_stats)
  double max = 0.0;
  std::size_t count = 0;   ///< number of distances summarised
};

/// \brief Mean, median, 95th percentile and maximum of `d`.
///
/// Percentiles use linear interpolation between order statistics (Hyndman & Fan 1996, type 7;
/// NumPy's default): with `d` sorted ascending and h = (n − 1)·q, the q-quantile is
/// d[⌊h⌋] + (h − ⌊h⌋)·(d[⌊h⌋ + 1] − d[⌊h⌋]). So the median of an even count is the mean of the
/// two middle values, and one distance gives mean = median = p95 = max.
/// \param d distances (any unit; taken by value because it is sorted in place).
/// \throws std::invalid_argument if `d` is empty or holds a NaN.
DistanceStats distance_stats(std::vector<double> d);

// ---------------------------------------------------------------------------------------------
// Surface sampling (surface_sampling.cpp).

/// \brief `n` points drawn uniformly over the surface of `mesh` (area-weighted), each with the unit
/// normal of the face it lies on.
///
/// Per sample the stream gives three uniforms, in this order: the face (by inverting the cumulative
/// area), then r1, r2 for the point p = (1 − √r1)·a + √r1·(1 − r2)·b + √r1·r2·c, which is uniform
/// in triangle abc (Osada et al., "Shape distributions", ACM TOG 2002, eq. 1). Only
/// `rng.uniform()` is used, so the same stream key gives the same samples on every platform.
/// Faces of zero area are never drawn.
/// \param mesh triangle mesh, metres; normals follow its face orientation (right-hand rule).
/// \param n number of samples, > 0.
/// \param rng stream the draws come from; advanced by 3·n uniforms.
/// \return cloud of `n` points (metres) with one unit normal per point.
/// \throws std::invalid_argument if the mesh has no face, a face indexes a missing vertex, all
///         faces have zero area, or `n` is 0.
Cloud sample_surface(const Mesh& mesh, std::size_t n, RandomStream& rng);

// ---------------------------------------------------------------------------------------------
// Nearest-distance queries: to meshes (mesh_distance.cpp, Embree) and to point sets
// (nearest_distance.cpp, the module's only CGAL translation unit).

/// \brief Unsigned Euclidean distance from query points to a triangle mesh's surface.
///
/// Owns a copy of the mesh's triangles and an Embree BVH over them, built in the constructor;
/// Embree's point queries find the candidate faces and each candidate's closest point is computed
/// in double (Ericson 2005, §5.1.5), so the distance is exact to double rounding. Queries are
/// const and thread-safe. Faces of zero area are left out (they add nothing to the surface
/// sample_surface draws from). Movable, not copyable; a moved-from object may only be destroyed
/// or assigned to.
class MeshDistance {
 public:
  /// \param mesh triangle mesh, metres; copied, so it may be destroyed after construction.
  /// \throws std::invalid_argument if the mesh has no face, a face indexes a missing vertex, or
  ///         all faces have zero area.
  explicit MeshDistance(const Mesh& mesh);
  ~MeshDistance();
  MeshDistance(MeshDistance&&) noexcept;
  MeshDistance& operator=(MeshDistance&&) noexcept;
  MeshDistance(const MeshDistance&) = delete;
  MeshDistance& operator=(const MeshDistance&) = delete;

  /// \brief Distance from `p` (metres) to the closest point of the surface, metres.
  double distance(const Vec3& p) const;
  /// \brief distance() of every point, in order; computed in parallel (TBB), each entry
  /// independently, so the result is the same for any number of threads.
  std::vector<double> distances(const std::vector<Vec3>& points) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief Euclidean distance from query points to the nearest point of a point set.
///
/// Owns a copy of the points in a CGAL kd-tree (Search_traits_3, sliding midpoint splits) built in
/// the constructor; queries (Orthogonal_k_neighbor_search, k = 1, exact) are const and
/// thread-safe. Movable, not copyable; a moved-from object may only be destroyed or assigned to.
class PointDistance {
 public:
  /// \param points point set, metres; copied. Duplicates are allowed.
  /// \throws std::invalid_argument if `points` is empty.
  explicit PointDistance(const std::vector<Vec3>& points);
  ~PointDistance();
  PointDistance(PointDistance&&) noexcept;
  PointDistance& operator=(PointDistance&&) noexcept;
  PointDistance(const PointDistance&) = delete;
  PointDistance& operator=(const PointDistance&) = delete;

  /// \brief Distance from `p` (metres) to the nearest point of the set, metres.
  double distance(const Vec3& p) const;
  /// \brief distance() of every point, in order; computed in parallel (TBB), each entry
  /// independently, so the result is the same for any number of threads.
  std::vector<double> distances(const std::vector<Vec3>& points) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------------------------
// Surface metrics (surface_metrics.cpp).

/// Settings of compare_to_mesh and compare_meshes.
struct SurfaceMetricsOptions {
  /// Points sampled on the ground-truth surface for completeness (and, in compare_meshes, on the
  /// completed surface for accuracy); > 0.
  std::size_t ground_truth_samples = 20000;
  /// Distance thresholds τ of precision, recall and F-score, metres, each > 0 (2 mm and 5 mm).
  std::vector<double> fscore_thresholds = {0.002, 0.005};
};

/// \brief How well a completed shape matches the ground-truth surface; every distance in metres.
///
/// Accuracy and completeness are the two directed distances of Middlebury multi-view stereo
/// (Seitz, Curless, Diebel, Scharstein & Szeliski, "A comparison and evaluation of multi-view
/// stereo reconstruction algorithms", CVPR 2006): accuracy is the paper's metric (distance of
/// completed points to the original mesh); completeness is the distance of the ground-truth
/// surface to the completion, which accuracy alone cannot see (a tiny blob at the right place is
/// accurate and incomplete). Precision, recall and F-score at a threshold τ are those of Tanks and
/// Temples (Knapitsch, Park, Zhou & Koltun, "Tanks and Temples: benchmarking large-scale scene
/// reconstruction", ACM TOG 2017): precision is the fraction of accuracy distances below τ, recall
/// the fraction of completeness distances below τ (strictly below, as there).
struct SurfaceMetrics {
  DistanceStats accuracy;      ///< completed points -> ground-truth mesh
  DistanceStats completeness;  ///< ground-truth surface samples -> completion
  /// Mean of the two directed means (L1: unsquared distances).
  double chamfer_l1 = 0.0;
  std::vector<double> thresholds;  ///< τ per entry, metres (a copy of the options' thresholds)
  std::vector<double> precision;   ///< per threshold, in [0, 1]
  std::vector<double> recall;      ///< per threshold, in [0, 1]
  std::vector<double> fscore;      ///< per threshold, F = 2PR/(P + R); 0 when P + R == 0
  double hausdorff = 0.0;          ///< max of the two directed maxima
  double hausdorff_p95 = 0.0;      ///< max of the two directed 95th percentiles

  /// \brief F-score at `threshold` (metres), which must be one of `thresholds` (compared with a
  /// relative tolerance of 1e-9).
  /// \throws std::invalid_argument listing the available thresholds if it is not.
  double fscore_at(double threshold) const;
};

/// \brief Metrics of a completion given as points against the ground-truth mesh.
///
/// Accuracy: each completed point to the ground-truth mesh. Completeness:
/// `options.ground_truth_samples` points of sample_surface(ground_truth, ·, rng) to the nearest
/// completed POINT, so it includes the sampling density of the completion: for N uniform points
/// on an area A its floor is ≈ 0.5·√(A/N) (Clark & Evans 1954).
/// \param completed_points completion, metres, in the ground truth's frame; not empty.
/// \param ground_truth ground-truth mesh, metres.
/// \param rng stream for the ground-truth samples.
/// \throws std::invalid_argument on empty inputs, an invalid mesh or invalid options.
SurfaceMetrics compare_to_mesh(const std::vector<Vec3>& completed_points, const Mesh& ground_truth,
                               RandomStream& rng, const SurfaceMetricsOptions& options = {});

/// \brief Metrics of a completion given as a mesh against the ground-truth mesh.
///
/// The ground truth is sampled first, then the completed mesh, both with
/// `options.ground_truth_samples` points from `rng` (so the ground-truth samples equal those of
/// compare_to_mesh with the same stream). Accuracy: completed samples to the ground-truth mesh.
/// Completeness: ground-truth samples to the completed MESH, so identical meshes score 0 in both
/// directions, up to rounding.
/// \param completed completed mesh, metres, in the ground truth's frame.
/// \param ground_truth ground-truth mesh, metres.
/// \param rng stream for both sets of samples.
/// \throws std::invalid_argument on empty inputs, an invalid mesh or invalid options.
SurfaceMetrics compare_meshes(const Mesh& completed, const Mesh& ground_truth, RandomStream& rng,
                              const SurfaceMetricsOptions& options = {});

}  // namespace symgrasp::eval
