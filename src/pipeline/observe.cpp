// Observation: a cloud or a depth frame becomes Views with their table (perception's stage, and
// the checks a user's table plane needs).
#include <fmt/format.h>

#include <cmath>

#include "pipeline/pipeline.hpp"

namespace symgrasp::pipeline {

Plane checked_table(const Eigen::Vector4d& abcd, const Vec3& viewpoint, const std::string& what) {
  if (!abcd.allFinite())
    throw InputError(fmt::format("{}: the plane {} {} {} {} is not finite (expected a b c d of a x + b y + c z + d = 0)",
                                 what, abcd[0], abcd[1], abcd[2], abcd[3]));
  const Vec3 n = abcd.head<3>();
  const double norm = n.norm();
  if (!(norm > 1e-12)) throw InputError(what + ": the plane's normal (a, b, c) is zero");
  Plane plane{n / norm, abcd[3] / norm};
  const double height = plane.signed_distance(viewpoint);
  if (!(height > 0.0))
    throw InputError(fmt::format("{}: the normal ({:.4g}, {:.4g}, {:.4g}) points away from the viewpoint ({} m on its "
                                 "far side): expected the table normal toward the sensor (negate a b c d)",
                                 what, plane.normal.x(), plane.normal.y(), plane.normal.z(), -height));
  return plane;
}

View observe_cloud(const Cloud& cloud, const Vec3& viewpoint, const std::optional<Plane>& table, const Vec3& up,
                   int normal_neighbours) {
  if (cloud.points.empty()) throw InputError("the cloud is empty");
  if (!viewpoint.allFinite()) throw InputError("the viewpoint is not finite");
  const Vec3 direction = table ? table->normal : up;
  if (!direction.allFinite() || !(direction.norm() > 1e-12)) throw InputError("the up direction must be a non-zero finite vector");
  View view;
  try {
    view = perception::view_from_cloud(cloud, viewpoint, direction, normal_neighbours);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  // The View's contract: normals toward the viewpoint (a file's normals may face either way).
  if (cloud.has_normals())
    for (std::size_t i = 0; i < view.cloud.size(); ++i)
      if (view.cloud.normals[i].dot(viewpoint - view.cloud.points[i]) < 0.0) view.cloud.normals[i] = -view.cloud.normals[i];
  if (table) view.table = *table;
  return view;
}

perception::Perception observe_frame(const Image<float>& depth, const Intrinsics& K, const Pose& world_T_camera,
                                     const perception::PerceptionOptions& options) {
  return perception::perceive(depth, K, world_T_camera, options);
}

}  // namespace symgrasp::pipeline
