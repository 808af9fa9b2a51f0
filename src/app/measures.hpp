// Internal: the measures the captures experiment and `bench grasp` take of a cloud, a completion
// or a mesh (used by experiment_captures.cpp and grasp_command.cpp; apart for their unit tests).
#pragma once

#include <vector>

#include "core/core.hpp"
#include "grasp/grasp.hpp"

namespace symgrasp::app {

/// \brief The table guessed for a view without a plane file (`captures.table: lowest-point`): the
/// plane with normal `up` (normalized) through the lowest of `points` along it, so that every point
/// lies on or above it. Units those of the points.
Plane lowest_point_table(const std::vector<Vec3>& points, const Vec3& up);

/// \brief Turns a stored plane a x + b y + c z + d = 0 so that `viewpoint` lies on its positive side
/// (the stored sign is arbitrary: real capture sets store it facing away from the sensor).
/// \return whether the plane was flipped.
bool turn_toward_viewpoint(Eigen::Vector4d& abcd, const Vec3& viewpoint);

/// Relative errors |size_k / truth_k − 1| of a completion's three sorted dimensions.
struct SizeErrors {
  double max = 0.0;   ///< the largest of the three
  double mean = 0.0;  ///< their mean
};
/// \brief The size errors of `size` (the completion's footprint extents and height) against the
/// true sorted dimensions `truth` (same units, each > 0).
SizeErrors size_errors(const Vec3& size, const Vec3& truth);

/// Heights above a table, along its normal.
struct Heights {
  double observed = 0.0;   ///< of the highest observed point (0 when none lies above the table)
  double completed = 0.0;  ///< top minus bottom of the completed shape
};
/// \brief The observed points' top above `table`, and the completed shape's height between its
/// lowest and highest point along the normal. Units those of the points.
Heights heights_above_table(const std::vector<Vec3>& observed, const std::vector<Vec3>& completed, const Plane& table);

/// \brief The grasp family of `kind` about `axis` (world frame, unit direction) on `mesh` (world
/// frame): its extent [alpha_min, alpha_max] along the axis, measured from axis.point, is that of
/// the mesh's vertices.
grasp::GraspFamily family_on_mesh(grasp::GraspFamily::Kind kind, const Line& axis, const Mesh& mesh);

}  // namespace symgrasp::app
