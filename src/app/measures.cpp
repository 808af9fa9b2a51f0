// The measures of measures.hpp: what the captures experiment takes of a view and its completion,
// and the grasp family `bench grasp` plans with.
#include "app/measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace symgrasp::app {

Plane lowest_point_table(const std::vector<Vec3>& points, const Vec3& up_direction) {
  const Vec3 up = up_direction.normalized();
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vec3& p : points) lowest = std::min(lowest, up.dot(p));
  return Plane{up, -lowest};
}

bool turn_toward_viewpoint(Eigen::Vector4d& abcd, const Vec3& viewpoint) {
  const bool flip = abcd.head<3>().dot(viewpoint) + abcd[3] < 0;
  if (flip) abcd = -abcd;
  return flip;
}

SizeErrors size_errors(const Vec3& size, const Vec3& truth) {
  double worst = 0, sum = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::abs(size[k] / truth[k] - 1.0);
    worst = std::max(worst, e);
    sum += e;
  }
  return {worst, sum / 3.0};
}

Heights heights_above_table(const std::vector<Vec3>& observed, const std::vector<Vec3>& completed, const Plane& table) {
  double top = 0, completed_top = -std::numeric_limits<double>::infinity(), completed_bottom = -completed_top;
  for (const Vec3& p : observed) top = std::max(top, table.signed_distance(p));
  for (const Vec3& p : completed) completed_top = std::max(completed_top, table.signed_distance(p)),
                                  completed_bottom = std::min(completed_bottom, table.signed_distance(p));
  return {top, completed_top - completed_bottom};
}

grasp::GraspFamily family_on_mesh(grasp::GraspFamily::Kind kind, const Line& axis, const Mesh& mesh) {
  grasp::GraspFamily family;
  family.kind = kind;
  family.axis = axis;
  family.alpha_min = std::numeric_limits<double>::infinity();
  family.alpha_max = -std::numeric_limits<double>::infinity();
  for (const Vec3& v : mesh.vertices) {
    const double a = (v - family.axis.point).dot(family.axis.direction);
    family.alpha_min = std::min(family.alpha_min, a);
    family.alpha_max = std::max(family.alpha_max, a);
  }
  return family;
}

}  // namespace symgrasp::app
