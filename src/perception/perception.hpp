// symgrasp perception (the paper §V; docs/CONVENTIONS.md §4): from a depth image of objects standing on a table to one
// `View` per object. Valid pixels are back-projected into the world frame, the table is found as
// the dominant plane by RANSAC, the points a few millimetres and more above it are split into
// objects by Euclidean clustering, and every object's cloud gets normals oriented toward the
// camera. The table normal is the "up" that completion's symmetry search needs; nothing here reads
// the simulator's ground truth. A frame's points are pixels: its clusters and normal
// neighbourhoods are found through the image (organized.cpp), exactly those a kd-tree would give,
// in a tenth of the time; clouds from elsewhere use PCL's kd-tree.
//
// Units: metres throughout; depth is metres along the optical axis (0 = no return). Frames follow
// docs/CONVENTIONS.md §2 (world: table top z = 0, +z up; camera: OpenCV x right, y down, z forward).
//
// PCL stays behind this header: it is used only in pcl_backend.cpp (its headers cost ≈ 11 s and
// 0.65 GB of compiler memory per translation unit, docs/BUILDING.md, "Build cost"). Every function is
// deterministic: PCL's SACSegmentation is constructed with random = false (its own generator
// seeded with a constant), normal estimation and clustering are single-threaded, and results are
// put in an order that never depends on PCL's internals.
#pragma once

#include "core/core.hpp"

#include <cstddef>
#include <vector>

namespace symgrasp::perception {

/// Tunable parameters of `perceive`. All lengths in metres.
struct PerceptionOptions {
  /// RANSAC plane inlier threshold for the table (m). Default 0.01: about 1 cm; wide
  /// enough for Kinect axial noise at 1 m (σ ≈ 1.5–3 mm).
  double table_inlier_threshold = 0.01;
  /// RANSAC iteration limit for the table plane. Default 1000 (PCL stops earlier once a model
  /// with 99 % confidence is found, which a table filling most of the image gives in a few draws).
  int table_max_iterations = 1000;
  /// Object points are those at least this high above the table plane (m). Default 0.003: only
  /// points within 3 mm of the table are removed; a 1 cm cut would clip the bottom of every object.
  double object_min_height = 0.003;
  /// ... and at most this high above the table plane (m). Default 0.5.
  double object_max_height = 0.5;
  /// Euclidean clustering distance (m): two object points closer than this belong to the same
  /// object. Default 0.01.
  double cluster_tolerance = 0.01;
  /// Clusters with fewer points are dropped as noise. Default 50.
  int cluster_min_points = 50;
  /// Clusters with more points are dropped. Default 1000000.
  int cluster_max_points = 1000000;
  /// k, the number of nearest neighbours whose PCA gives a point's normal; `kNeighboursFromCloud`
  /// (0, the default) chooses it per cloud from the cloud's own spacing and noise
  /// (`normal_neighbours_for`). A fixed k >= 3 is used as given.
  int normal_neighbours = 0;
  /// Voxel-grid leaf size applied to each object's cloud before its normals are estimated (m).
  /// Default 0.0: no downsampling.
  double voxel_size = 0.0;
  /// Pixels with depth below this are invalid (m). Default 0.5, the Kinect v1's near limit.
  double min_depth = 0.5;
  /// Pixels with depth above this are invalid (m). Default 4.0, the Kinect v1's far limit.
  double max_depth = 4.0;
};

/// \brief Back-projects the valid pixels of a depth image into world-frame points.
///
/// Pixel (u, v) with depth z becomes p_camera = ((u − cx)/fx·z, (v − cy)/fy·z, z)
/// (`Intrinsics::back_project`) and then world_T_camera · p_camera. A pixel is valid when its
/// depth is finite, > 0 and within [min_depth, max_depth]. Points come in row-major pixel order.
/// \param depth depth image, metres along the optical axis, 0 = no return; its size must be
///        K.width × K.height.
/// \param K pinhole intrinsics of `depth` (pixels).
/// \param world_T_camera camera pose (maps camera-frame points into the world frame).
/// \param min_depth smallest valid depth (m), inclusive.
/// \param max_depth largest valid depth (m), inclusive.
/// \param pixel_index optional output: for each returned point, the index v·width + u of the
///        pixel it came from (resized to the number of points).
/// \return cloud of world-frame points, without normals.
/// \throws std::invalid_argument if the image size differs from the intrinsics'.
Cloud back_project(const Image<float>& depth, const Intrinsics& K, const Pose& world_T_camera,
                   double min_depth, double max_depth, std::vector<int>* pixel_index = nullptr);

/// `k` of `estimate_normals` and `PerceptionOptions::normal_neighbours` that asks for the
/// neighbourhood to be chosen from the cloud itself (`measure_cloud_scale`, `normal_neighbours_for`).
inline constexpr int kNeighboursFromCloud = 0;

/// The sampling and noise of a cloud, measured from the cloud alone.
struct CloudScale {
  /// Median sampling distance (m): the square root of the area per point of each sampled point's 30
  /// nearest neighbours on their tangent plane (2π(λ₁ + λ₂)/30 for the two in-plane eigenvalues of
  /// their covariance, as for points spread evenly over a disc). The pitch of a grid; about the
  /// nearest-neighbour distance of a voxel-filtered capture, but not inflated by noise.
  double spacing = 0.0;
  /// Median local plane residual (m): for each sampled point, the square root of the smallest
  /// eigenvalue of the covariance of its 30 nearest neighbours (the spread off the local tangent
  /// plane; the statistic real capture sets are described by, about 1.1 mm for a Kinect v1 at 1 m).
  double noise = 0.0;
  /// Points the medians were taken over (every m-th point, at most 500); 0 for fewer than 30 points.
  std::size_t samples = 0;
};

/// \brief Spacing and noise of `points` (see `CloudScale`) over neighbourhoods of `neighbours`
/// points. Deterministic; O(n log n).
/// \param points points, metres.
/// \param neighbours neighbourhood size, >= 3; default 30, the statistic real captures are
///        described by.
/// \return the scale; all zero when the cloud has fewer than `neighbours` points.
/// \throws std::invalid_argument if neighbours < 3.
CloudScale measure_cloud_scale(const std::vector<Vec3>& points, int neighbours = 30);

/// \brief The number of neighbours whose PCA normal is accurate to about 3 degrees under the
/// cloud's noise.
///
/// For N points of spacing s spread over a disc of radius r, with noise σ off the plane, the
/// least-squares normal tilts by about 2σ / (r √N) (the in-plane coordinates have variance r²/4);
/// with N = π r² / s² that is 2σ s / (√π r²). Asking for a tilt of θ = 0.05 rad gives
/// k = N = 2√π σ / (s θ), clamped to [10, 200] and to a third of the cloud. A clean simulated view
/// (σ ≈ 0.6 mm, s ≈ 1.6 mm) gets k ≈ 27; a real Kinect v1 capture (σ ≈ 1.15 mm, s ≈ 2.45 mm) 33;
/// the paper's noisy 30 % cut (σ ≈ 1.4 mm along the rays at about 1 mm spacing) ≈ 100, where 20
/// neighbours of a 3 mm wall mix both sheets and the noise into random normals. The bounds keep
/// curvature bias small (200 neighbours of a 2.5 mm grid span about 2 cm).
/// \param scale from `measure_cloud_scale`.
/// \param point_count points in the cloud.
/// \return k >= 3 (10 for an unmeasurable cloud: no spacing).
int normal_neighbours_for(const CloudScale& scale, std::size_t point_count);

/// \brief The normal estimation's k for `points`: `normal_neighbours_for` their scale, measured
/// first over a disc of at least 7.5 mm radius (30 neighbours of a real capture's 2.5 mm grid; a
/// denser cloud's 30 neighbours can lie within one of a disparity sensor's depth steps, about 3 mm
/// at 1 m, where they are exactly coplanar and the noise reads zero), then, while that asks for
/// more, over the k just chosen (at most three times: noise comparable to a neighbourhood's radius
/// is under-measured within it, since the nearest points in 3-D are those the noise displaced
/// alike).
/// \param points points, metres.
/// \return k in [10, 200].
int choose_normal_neighbours(const std::vector<Vec3>& points);

/// \brief Unit normals by principal component analysis of each point's k nearest neighbours
/// (Hoppe et al., "Surface reconstruction from unorganized points", SIGGRAPH 1992), neighbours
/// from PCL's kd-tree (perceive finds the same ones through the depth image), each flipped to face
/// `viewpoint`.
///
/// A point whose neighbourhood gives no normal (fewer than 3 neighbours, or all on a line) gets
/// the unit direction toward the viewpoint. Every returned normal n has |n| = 1 and
/// n·(viewpoint − p) >= 0. Deterministic.
/// \param points points, metres (any frame; `viewpoint` in the same frame).
/// \param viewpoint where the sensor was (m): normals are oriented toward it.
/// \param k number of nearest neighbours (the point itself included), >= 3, or
///        `kNeighboursFromCloud` (0, `PerceptionOptions`' default): `choose_normal_neighbours`.
/// \return cloud with `points` unchanged and one normal per point (empty for empty input).
/// \throws std::invalid_argument if k is neither 0 nor >= 3.
Cloud estimate_normals(const std::vector<Vec3>& points, const Vec3& viewpoint, int k);

/// \brief Voxel-grid downsampling (PCL VoxelGrid): one point, the centroid, per occupied cubic
/// voxel of edge `voxel`; voxels are aligned to the frame's origin.
/// \param points points, metres.
/// \param voxel voxel edge (m); `voxel <= 0` returns `points` unchanged.
/// \return the centroids, in PCL's voxel order (deterministic for a given input).
std::vector<Vec3> voxel_downsample(const std::vector<Vec3>& points, double voxel);

/// A fitted table plane and the number of points within the inlier threshold of it.
struct TableFit {
  Plane plane;               ///< unit normal pointing up (normal.z() > 0)
  std::size_t inliers = 0;   ///< points within `table_inlier_threshold` of the RANSAC plane (the refit's points)
};

/// \brief The dominant plane of `world_points`, taken to be the table: RANSAC (Fischler & Bolles,
/// "Random sample consensus", CACM 1981) with PCL's SACSegmentation (plane model, threshold
/// `table_inlier_threshold`, at most `table_max_iterations` draws; hypotheses drawn and scored on
/// at most 20 000 evenly spaced points), then a least-squares (PCA) refit to every point within
/// the threshold of the RANSAC plane.
///
/// Deterministic: SACSegmentation is constructed with random = false (constant seed).
/// \param world_points points in the world frame, metres.
/// \param options uses `table_inlier_threshold` (m) and `table_max_iterations`.
/// \return the plane with its normal oriented to the +z side, and its inlier count.
/// \throws std::runtime_error("no table plane found: ...") when there are fewer than 3 points or
///         RANSAC finds no plane.
TableFit fit_table_plane(const std::vector<Vec3>& world_points, const PerceptionOptions& options);

/// \brief Euclidean cluster extraction (Rusu, "Semantic 3D object maps for everyday manipulation
/// in human living environments", PhD thesis, TU München 2009) with PCL's
/// EuclideanClusterExtraction: connected components of the graph joining points closer than
/// `tolerance`.
/// \param points points, metres.
/// \param tolerance linking distance (m), > 0.
/// \param min_points clusters with fewer points are dropped.
/// \param max_points clusters with more points are dropped.
/// \return indices into `points`, each cluster sorted ascending, clusters ordered by their
///         smallest index (independent of PCL's internal order).
/// \throws std::invalid_argument if tolerance <= 0.
std::vector<std::vector<int>> euclidean_clusters(const std::vector<Vec3>& points, double tolerance,
                                                 int min_points, int max_points);

/// \brief The same clusters as `euclidean_clusters` for points that came from pixels of a depth
/// image (`back_project`'s pixel_index), found through the image instead of a kd-tree: every pair
/// of points closer than `tolerance` is joined, scanning for each point the pixel window that holds
/// every point within `tolerance` of it (its half-width from the point's depth and the focal
/// length), so the components are exactly the Euclidean ones.
/// \param points points, metres, world frame.
/// \param pixel_of_point each point's pixel v·width + u in an image of K's size (distinct pixels).
/// \param K, world_T_camera the image's intrinsics and camera pose.
/// \param tolerance linking distance (m), > 0; \param min_points, max_points as euclidean_clusters.
/// \return as euclidean_clusters: indices sorted, clusters ordered by their smallest index.
/// \throws std::invalid_argument if tolerance <= 0 or a pixel is outside the image or repeated.
std::vector<std::vector<int>> organized_euclidean_clusters(const std::vector<Vec3>& points,
                                                           const std::vector<int>& pixel_of_point, const Intrinsics& K,
                                                           const Pose& world_T_camera, double tolerance, int min_points,
                                                           int max_points);

/// One object found by `perceive`.
struct PerceivedObject {
  View view;              ///< complete View: depth, mask, intrinsics, pose, cloud with normals, table
  std::size_t pixels = 0; ///< pixels (points before any downsampling) in the object's cluster
  Vec3 centroid = Vec3::Zero();  ///< mean of those points, world frame (m)
};

/// Everything `perceive` found in one depth image.
struct Perception {
  TableFit table;                        ///< the table plane, normal up
  std::vector<PerceivedObject> objects;  ///< sorted by centroid x, then y, then z
  std::size_t valid_pixels = 0;          ///< pixels that back-projected to a point
  std::size_t above_table_points = 0;    ///< points within [object_min_height, object_max_height]
};

/// \brief Objects on a table seen in one depth image (the `View`s of docs/CONVENTIONS.md §4).
///
/// Back-projects the valid pixels (`back_project`), fits the table (`fit_table_plane`), keeps the
/// points whose signed distance above the plane (along its up normal) lies in
/// [object_min_height, object_max_height], clusters them (`organized_euclidean_clusters`: the
/// Euclidean clusters, found through the image) and builds one
/// complete `View` per cluster: `depth` is the input image, `mask` is 255 on the cluster's pixels,
/// `intrinsics` and `world_T_camera` are the inputs, `table` the fitted plane with its normal turned
/// toward the camera (up in the world frame; the same in a real capture's camera frame), and `cloud` the
/// cluster's points (voxel-downsampled when voxel_size > 0) with normals (`estimate_normals`,
/// k = normal_neighbours, by default chosen per cluster from its spacing and noise; the neighbours
/// found through the image, the same as a kd-tree's) toward the camera position world_T_camera.translation().
/// \param depth depth image, metres along the optical axis, 0 = no return; size K.width × K.height.
/// \param K intrinsics of `depth`.
/// \param world_T_camera camera pose.
/// \param options thresholds (see PerceptionOptions for each default).
/// \return the table and the objects, objects sorted by centroid (x, then y, then z).
/// \throws std::invalid_argument for an image/intrinsics size mismatch or invalid options;
///         std::runtime_error("no table plane found: ...") when no plane is found.
Perception perceive(const Image<float>& depth, const Intrinsics& K, const Pose& world_T_camera,
                    const PerceptionOptions& options = {});

/// \brief A `View` without an image, for a cloud that did not come from `perceive` (a PLY file,
/// the synthetic `view: cut` protocol).
///
/// Normals: kept as given if the cloud has them, else estimated with `estimate_normals` toward
/// `viewpoint` (k neighbours). `world_T_camera` is `look_at(viewpoint, centroid)`; `table` is the
/// plane with normal `up` through the cloud's lowest point along `up`. `depth` and `mask` are
/// empty (`has_image()` is false); `intrinsics` keeps its defaults.
/// \param cloud the object's points, world frame (m), not empty.
/// \param viewpoint sensor position (m), not at the cloud's centroid.
/// \param up table normal direction (normalized here); default +z.
/// \param k neighbours for normal estimation, >= 3, or `kNeighboursFromCloud` (the default):
///        chosen from the cloud.
/// \throws std::invalid_argument for an empty cloud, a zero `up`, or a viewpoint at the centroid.
View view_from_cloud(const Cloud& cloud, const Vec3& viewpoint, const Vec3& up = Vec3::UnitZ(),
                     int k = kNeighboursFromCloud);

}  // namespace symgrasp::perception
