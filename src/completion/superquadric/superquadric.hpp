// symgrasp completion/superquadric: superquadric shapes (Barr 1981), their inside-outside function,
// near-uniform surface sampling, meshing, and a bounded Levenberg–Marquardt fit to a point cloud
// (Solina & Bajcsy 1990; coarse-to-fine over voxel scales as in Duncan et al. 2013). This is step 2
// of completion pipeline A (paper §III-A, eq. 1–2): the fit runs on the
// observed cloud ("plain") or on the observed ∪ mirrored cloud of the symmetry step.
//
// Units: metres and radians throughout. Ceres stays behind this header (fit.cpp only).
//
// References
//  - A. H. Barr, "Superquadrics and angle-preserving transformations", IEEE Computer Graphics and
//    Applications 1(1), 1981: the shape family and its inside-outside function.
//  - F. Solina and R. Bajcsy, "Recovery of parametric models from range images: the case for
//    superquadrics with global deformations", IEEE TPAMI 12(2), 1990: the residual
//    √(abc)·(F^ε1 − 1) (the paper's eq. 2).
//  - K. Duncan, S. Sarkar, R. Alqasemi and R. Dubey, "Multi-scale superquadric fitting for efficient
//    shape and pose recovery of unknown objects", ICRA 2013: coarse-to-fine voxel scales from 3 cm
//    to 3 mm, then the full cloud.
//  - A. Jaklič, A. Leonardis and F. Solina, "Segmentation and Recovery of Superquadrics", Kluwer
//    2000, §2.3: the volume 2abc·ε1·ε2·B(ε1/2 + 1, ε1)·B(ε2/2, ε2/2).
//  - M. Pilu and R. B. Fisher, "Equal-distance sampling of superellipse models", BMVC 1995: why a
//    uniform (η, ω) grid is a poor sampling for small ε. We solve the same problem differently
//    (area-weighted resampling of a radially projected box grid, see sample_superquadric).
#pragma once

#include "core/core.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace symgrasp::completion {

/// \brief A superquadric (superellipsoid) in general position: 11 parameters.
///
/// In its own frame (axes x, y, z of the paper's eq. 1) the surface is F(x) = 1 with
/// F(x) = (|x/a|^(2/ε2) + |y/b|^(2/ε2))^(ε2/ε1) + |z/c|^(2/ε1) (Barr 1981). ε1 shapes the cross
/// sections through the z axis, ε2 those parallel to the x-y plane: ε → 0 gives box-like corners,
/// ε = 1 an ellipse, ε = 2 a diamond. The shape is symmetric under reflection of each of its axes.
struct Superquadric {
  Vec3 size = Vec3::Constant(0.05);  ///< half-axes a, b, c along the SQ's x, y, z (m), each > 0
  double e1 = 1.0;                   ///< ε1, shape exponent along z (dimensionless), > 0
  double e2 = 1.0;                   ///< ε2, shape exponent in the x-y plane (dimensionless), > 0
  Pose world_T_sq = Pose::Identity();  ///< SQ frame (centre, axes x, y, z of eq. 1) -> world
};

/// \brief Inside-outside function F of eq. 1 at a world point: 1 on the surface, < 1 inside,
/// > 1 outside; 0 at the centre.
///
/// Evaluated in the log domain (log-sum-exp of the terms), so exponents 2/ε up to 20 and more
/// neither overflow nor underflow before the final exp.
/// \param sq the superquadric (sizes > 0, ε > 0).
/// \param p_world point in the world frame (m).
/// \return F (dimensionless); may be +inf far outside a shape with tiny ε.
double inside_outside(const Superquadric& sq, const Vec3& p_world);

/// \brief Analytic volume of the superquadric, m³: 2abc·ε1·ε2·B(ε1/2 + 1, ε1)·B(ε2/2, ε2/2)
/// (Jaklič et al. 2000, eq. 2.60), B the beta function. 4π/3·abc for ε1 = ε2 = 1; → 8abc as ε → 0.
double superquadric_volume(const Superquadric& sq);

/// \brief Outward unit normal of the superquadric's surface at (or near) a world point: the
/// normalised gradient of F, computed in the log domain; world frame.
/// \param sq the superquadric.
/// \param p_world a point in the world frame (m), normally on the surface; not the centre.
Vec3 superquadric_normal(const Superquadric& sq, const Vec3& p_world);

/// \brief Settings of fit_superquadric. Every default is the one documented here.
struct SuperquadricOptions {
  /// Lower bound of ε1 and ε2 (dimensionless), > 0. Default 0.1 (sharper shapes make F^ε1 stiff).
  double eps_min = 0.1;
  /// Upper bound of ε1 and ε2 (dimensionless), > eps_min; < 2 keeps the shape convex (required
  /// when rest_on_table is on). Default 1.9.
  double eps_max = 1.9;
  /// Lower bound of each half-axis (m), > 0. Default 0.005 (5 mm).
  double size_min = 0.005;
  /// Upper bound of each half-axis (m). REQUIRED: the default 0 makes fit_superquadric throw. Pass
  /// 1.5 × the largest extent of the UNMIRRORED (observed) cloud, and use the same value for the
  /// plain and for the mirrored input: one bound for all three axes. The √(abc) factor of the
  /// residual favours thin shapes, so a per-axis bound from the visible extent (which, seen from
  /// the front only, is just noise along the depth) hides what mirroring buys.
  double size_max = 0.0;
  /// Voxel sizes of the coarse-to-fine schedule (m), each >= 0, coarse first; 0 = the full cloud.
  /// Each scale fits the hash-grid centroids of its voxels, warm-started from the previous scale.
  /// Duncan et al. (ICRA 2013) used 4 scales from 3 cm down to 3 mm, then the full cloud; the 3 mm
  /// scale is left out here: with the point budget (max_points) it holds about as many points as
  /// the last scale and changed no completion of the generalization configs' tuning half by 0.01
  /// mm (while costing a third of the fit). A scale
  /// with fewer than 22 points (2 × the 11 parameters) is skipped, and so is a voxel scale that
  /// keeps more than 80 % of the points when a finer scale follows; the last scale is always
  /// fitted (on the full cloud if its voxels leave fewer than 11 points). Empty = {0}.
  std::vector<double> voxel_scales = {0.03, 0.01, 0.0};
  /// Levenberg–Marquardt iteration limit per scale and per initialisation, >= 1. Default 100.
  int max_iterations = 100;
  /// Try several initial orientations (default true). The initial frame comes from PCA of the
  /// points (centroid, principal axes); each start puts the centre at the middle of the points'
  /// extent along its three axes (the centroid of a partial view is biased toward what is seen),
  /// the half-axes at half those extents (clamped to the bounds) and ε1 = ε2 = 1. A partial view
  /// leaves which principal axis is which ambiguous, so each of the 3 principal axes is tried as
  /// the SQ's z axis (x, y are then
  /// interchangeable: swapping them only swaps a and b), plus, with `up` set, 3 frames with z = up
  /// or x = up and the other axes from PCA of the points projected onto the horizontal plane
  /// (frames within 5° of one already tried are dropped). false: only z = the largest principal
  /// axis (or z = up when `up` is set).
  bool try_permutations = true;
  /// The initialisations compete on every scale of at most this many points; before the first
  /// larger scale only the one with the lowest cost so far continues (the finer scales are the
  /// expensive ones; when the first scale fitted is already larger, all compete on it). 0 = all
  /// compete up to the full cloud and the lowest final cost wins. Default 300.
  std::size_t selection_points = 300;
  /// Point budget of every scale: a scale with more points is fitted to this many of them, evenly
  /// spaced in the cloud's order (which keeps the cloud's own density, as the full cloud has
  /// it); 0 = no budget. Default 1000 (EMS, CVPR 2022, fits at most 3000): 1000 and 2000 gave the
  /// same accuracy and completeness (to 0.01 mm) on the generalization configs' tuning half.
  std::size_t max_points = 1000;
  /// Optional "rests on the table" prior (default off): the superquadric's lowest point along
  /// `table.normal` should not lie below the table. Implemented as a one-sided (hinge) residual
  /// table_weight·√N·√(abc)·2·p/h, p = the depth of the lowest point below the table (m), h = the
  /// SQ's half-extent along the normal (m), N = points at that scale: the penalty of N points each
  /// lying p outside a surface at distance h from the centre (F^ε1 − 1 ≈ 2p/h). Zero when the SQ
  /// is on or above the table.
  bool rest_on_table = false;
  /// The supporting plane for rest_on_table, unit normal pointing up; default z = 0, normal +z.
  Plane table{Vec3::UnitZ(), 0.0};
  /// With rest_on_table: also penalise a gap between the lowest point and the table (the object
  /// stands on it), i.e. the residual is two-sided, table_weight·√N·√(abc)·2·g/h with g the signed
  /// height of the lowest point above the table. Default false (one-sided: only sinking below the
  /// table is penalised).
  bool table_contact = false;
  /// Weight of the table prior (dimensionless, >= 0). Default 1.
  double table_weight = 1.0;
  /// Optional "up" direction hint (unit vector, world frame); default +z. When set, extra
  /// initial frames aligned with it are tried (see try_permutations); std::nullopt = PCA only.
  std::optional<Vec3> up = Vec3::UnitZ();
};

/// \brief Result of fit_superquadric.
struct SuperquadricFit {
  Superquadric shape;    ///< fitted superquadric (world frame)
  /// Final Ceres cost ½·Σ r², r = √(abc)·(F^ε1 − 1) per point of the last (finest) scale plus the
  /// table prior, units m³ (r is in m^(3/2)).
  double cost = 0.0;
  int iterations = 0;    ///< total LM iterations over all scales and initialisations
  bool converged = false;  ///< the last scale's solve ended by convergence (not by the limit)
  std::string message;   ///< summary: initialisations tried, per-scale points, Ceres' report
};

/// \brief Fits a superquadric to points (Solina & Bajcsy 1990; paper eq. 2).
///
/// Minimises Σ (√(abc)·(F^ε1(x; Λ) − 1))² over the 11 parameters Λ with Ceres'
/// Levenberg–Marquardt, analytic Jacobian (detail::superquadric_residual), single-threaded (docs/CONVENTIONS.md §5): half-axes bounded to
/// [size_min, size_max], ε1, ε2 to [eps_min, eps_max], the centre free and the rotation a
/// quaternion on a Ceres manifold. F^ε1 is evaluated in the log domain (log-sum-exp of
/// (2/ε2)·log|x/a| and (2/ε2)·log|y/b|, times ε2/ε1, with (2/ε1)·log|z/c|, then exp(ε1·log F)),
/// with |t| replaced by √(t² + 10⁻²⁴) so that a point on an axis stays finite. Coarse-to-fine over
/// options.voxel_scales (Duncan et al. 2013), each scale warm-started from the previous one;
/// several initial frames (see try_permutations, selection_points), at most max_points points a
/// scale. Solves on coarse scales stop at a relative cost change (or step) of 10⁻⁴ (they only bring
/// the next scale into its basin; 10⁻⁶ changed no completion of the generalization configs' tuning
/// half by 0.01 mm and cost twice the iterations), the last scale's at 10⁻¹⁰; DENSE_NORMAL_CHOLESKY,
/// no time limit (a time limit would make results depend on the machine). Deterministic: the same
/// points and options give bit-identical results; nothing random is used.
/// \param points cloud in the world frame (m), at least 11 finite points.
/// \param options see SuperquadricOptions; size_max must be set.
/// \throws std::invalid_argument for fewer than 11 points, a non-finite point, size_max <=
///         size_min or any other out-of-range option.
SuperquadricFit fit_superquadric(const std::vector<Vec3>& points, const SuperquadricOptions& options);

/// \brief `n` near-uniform samples of the superquadric's surface with outward unit normals, world
/// frame. Deterministic.
///
/// A naive (η, ω) grid bunches points at the poles and edges when ε is small (Pilu & Fisher 1995).
/// Instead: a fine grid on the faces of the box [−a, a] × [−b, b] × [−c, c] is projected radially
/// onto the surface (exactly: p = q / F(q)^(ε1/2)); each cell is weighted by its projected area;
/// cells are visited along a Hilbert curve on each box face, and n samples are placed at the
/// stratified positions (k + ½)/n of the cumulative area (systematic resampling), each at the
/// projected centre of its cell. The grid is refined until no cell holds more than half a
/// sample's share of area, so no two samples coincide and the density follows area to within a
/// cell. Normals are the normalised gradient of F.
/// \param sq the superquadric (sizes > 0, 0 < ε <= 2).
/// \param n number of samples, > 0.
/// \throws std::invalid_argument for n = 0 or invalid parameters.
Cloud sample_superquadric(const Superquadric& sq, std::size_t n);

/// \brief Closed, outward-oriented triangle mesh of the superquadric, world frame.
///
/// The faces of the box [−a, a] × [−b, b] × [−c, c] are divided into `resolution` × `resolution`
/// squares; their lattice is projected radially onto the surface (vertices lie exactly on it) and
/// each square is split into two triangles along its shorter diagonal. Vertices shared by box faces are
/// shared in the mesh, so it is watertight: 6·resolution² + 2 vertices, 12·resolution² faces,
/// Euler characteristic 2. Unlike an (η, ω) grid it keeps the flat faces of box-like shapes flat.
/// \param sq the superquadric (sizes > 0, 0 < ε <= 2).
/// \param resolution subdivisions per box edge, >= 1. Default 64.
/// \throws std::invalid_argument for resolution < 1 or invalid parameters.
Mesh mesh_superquadric(const Superquadric& sq, int resolution = 64);

}  // namespace symgrasp::completion
