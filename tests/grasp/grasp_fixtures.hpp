// Shapes with known geometry for the grasp tests.
#pragma once

#include "core/core.hpp"
#include "grasp/grasp.hpp"

namespace symgrasp::grasp::testing {

/// Solid upright cylinder of `radius` and `height` standing on z = 0 with its axis through (x, y).
inline Mesh cylinder(double radius, double height, double x = 0.0, double y = 0.0, int segments = 144) {
  Mesh m = make_revolved_profile({{0.0, 0.0}, {radius, 0.0}, {radius, height}, {0.0, height}}, segments);
  for (Vec3& v : m.vertices) v += Vec3(x, y, 0.0);
  return m;
}

/// Axis-aligned box [x0, x1] × [y0, y1] × [0, height].
inline Mesh box(double x0, double x1, double y0, double y1, double height) {
  return make_extruded_polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, height);
}

inline GraspFamily vertical_family(double x, double y, double height) {
  GraspFamily f;
  f.kind = GraspFamily::Kind::kRotational;
  f.axis.point = Vec3(x, y, 0.0);
  f.axis.direction = Vec3::UnitZ();
  f.alpha_min = 0.0;
  f.alpha_max = height;
  return f;
}

/// A side grasp through the axis of a vertical cylinder at (x, y): approach along −`from`
/// (horizontal unit vector from the axis toward the gripper), closing horizontal.
inline Grasp side_grasp(double x, double y, double z, const Vec3& from) {
  Grasp g;
  g.centre = Vec3(x, y, z);
  g.approach = -from.normalized();
  g.closing = Vec3::UnitZ().cross(g.approach).normalized();
  return g;
}

}  // namespace symgrasp::grasp::testing
