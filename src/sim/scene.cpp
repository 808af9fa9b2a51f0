// The table and objects placed at table locations.
#include "sim/sim.hpp"

namespace symgrasp::sim {

Mesh Table::mesh() const {
  const std::vector<Vec2> rect{{x_min, y_min}, {x_max, y_min}, {x_max, y_max}, {x_min, y_max}};
  Mesh m = make_extruded_polygon(rect, thickness);
  for (Vec3& v : m.vertices) v.z() -= thickness;  // top face at z = 0
  return m;
}

std::size_t Scene::add(std::string name, Mesh mesh, const TableLocation& location, bool clutter) {
  SceneObject o;
  o.name = std::move(name);
  o.mesh = std::move(mesh);
  o.world_T_object = Pose::Identity();
  o.world_T_object.translation() = Vec3(location.xy.x(), location.xy.y(), 0.0);
  o.world_T_object.linear() = Eigen::AngleAxisd(location.yaw, Vec3::UnitZ()).toRotationMatrix();
  o.clutter = clutter;
  objects.push_back(std::move(o));
  return objects.size() - 1;
}

}  // namespace symgrasp::sim
