// Internal helpers shared by geometry.cpp and fit.cpp (not part of the public API).
#pragma once

#include "core/core.hpp"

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

}  // namespace symgrasp::completion::detail
