// Internal helpers shared by geometry.cpp and fit.cpp (not part of the public API).
#pragma once

#include "completion/superquadric/superquadric.hpp"
#include "core/core.hpp"

#include <optional>
#include <ostream>
#include <vector>

namespace symgrasp::completion::detail {

/// log F(x) of eq. 1 for a point x in the SQ frame (log-sum-exp; -inf at the centre).
double log_inside_outside_local(const Vec3& x, const Vec3& size, double e1, double e2);
/// Unit gradient direction of F at x (SQ frame), outward.
Vec3 gradient_direction_local(const Vec3& x, const Vec3& size, double e1, double e2);
/// The point of the surface F = 1 on the ray from the centre through q (SQ frame), q != 0.
Vec3 project_to_surface_local(const Vec3& q, const Vec3& size, double e1, double e2);

/// Eq. 2's residual √(abc)·(F^ε1(x) − 1) of world point `p` for the parameters as the fit holds
/// them (size a, b, c in m; eps ε1, ε2; centre in m; quat w, x, y, z SQ -> world, any norm), and
/// its gradient with respect to those 12 numbers when `gradient` is not null (fit.cpp).
double superquadric_residual(const double* size, const double* eps, const double* centre, const double* quat,
                             const Vec3& p, double* gradient);

/// Hash-grid centroid downsampling: one point per occupied voxel of edge `voxel` (m), the mean of
/// its points, in the order the voxels are first met in `points`. voxel <= 0 returns a copy.
std::vector<Vec3> voxel_downsample(const std::vector<Vec3>& points, double voxel);

// The steps of fit_superquadric (fit.cpp): initial frames, then each voxel scale's points, then
// the solves with the selection of the best start.

/// \brief Step 1: the start frames (columns x, y, z, SQ -> world; proper rotations), none two the
/// same superquadric family: with `up`, the frame with z up and x along the points' horizontal
/// principal axis first; without, the PCA frame (z the axis of largest variance, x the middle
/// one); `try_permutations` adds the other axis assignments. `centroid` is the points' mean.
std::vector<Eigen::Matrix3d> initial_frames(const std::vector<Vec3>& points, const Vec3& centroid,
                                            const SuperquadricOptions& o);

/// \brief Step 2: the points fitted at voxel edge `scale` (m; 0 = all): nullopt when a scale
/// before the last is skipped (fewer than 22 points, or more than 80 % of the cloud kept); the
/// full cloud where fewer than 11 remain; at most `max_points` (evenly spaced). What was done is
/// appended to `log`.
std::optional<std::vector<Vec3>> scale_points(const std::vector<Vec3>& points, double scale, bool last,
                                              const SuperquadricOptions& o, std::ostream& log);

}  // namespace symgrasp::completion::detail
