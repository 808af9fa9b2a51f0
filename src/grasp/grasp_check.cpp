// The geometric checks of one grasp candidate: material at the centre, contacts, width, friction
// cones, a clear stroke, and the gripper swept along its approach against object, table, clutter.
#include <cmath>

#include "grasp/grasp.hpp"

#include <string>
#include "grasp/grasp_internal.hpp"

namespace symgrasp::grasp {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kOk: return "ok";
    case Verdict::kNoContact: return "no_contact";
    case Verdict::kCentreOutside: return "centre_outside";
    case Verdict::kTooWide: return "too_wide";
    case Verdict::kFriction: return "friction";
    case Verdict::kPivot: return "pivot";
    case Verdict::kBlockedStroke: return "blocked_stroke";
    case Verdict::kCollisionObject: return "collision_object";
    case Verdict::kCollisionTable: return "collision_table";
    case Verdict::kCollisionClutter: return "collision_clutter";
    case Verdict::kNoIk: return "no_ik";
    case Verdict::kCount: break;
  }
  return "unknown";
}

bool StringToVerdict(const std::string& name, Verdict* v) {
  for (std::size_t i = 0; i < std::size_t(Verdict::kCount); ++i)
    if (name == to_string(Verdict(i))) {
      *v = Verdict(i);
      return true;
    }
  return false;
}

bool box_below_table(const OrientedBox& box, const Obstacles& obstacles) {
  if (!obstacles.table) return false;
  // Lowest corner of the box: centre minus the support of the half extents along −z.
  const Eigen::Matrix3d& R = box.world_T_box.linear();
  const double lowest = box.world_T_box.translation().z() - (R.row(2).cwiseAbs() * box.half_extents)(0);
  return lowest < obstacles.table_z + obstacles.table_clearance;
}

Verdict swept_gripper_collision(const GripperGeometry& gripper, const Pose& world_T_tcp, double opening, double sweep,
                                const CollisionMesh* object, const Obstacles& obstacles) {
  const auto boxes = gripper_boxes(gripper, world_T_tcp, opening, sweep);
  for (const auto& b : boxes)
    if (box_below_table(b, obstacles)) return Verdict::kCollisionTable;
  if (object)
    for (const auto& b : boxes)
      if (object->intersects(b)) return Verdict::kCollisionObject;
  for (const CollisionMesh* c : obstacles.clutter)
    for (const auto& b : boxes)
      if (c->intersects(b)) return Verdict::kCollisionClutter;
  return Verdict::kOk;
}

bool within_cone(const Vec3& normal, const Vec3& axis, double friction) {
  // The contact force along ∓axis stays inside the cone of half-angle atan(μ) about the normal.
  return normal.dot(axis) >= std::cos(std::atan(friction));
}

Verdict check_grasp(Grasp& g, const CollisionMesh& object, const Obstacles& obstacles, const GripperGeometry& gripper,
                    const CheckOptions& options, const Vec3* centre_of_mass) {
  g.approach.normalize();
  g.closing = (g.closing - g.closing.dot(g.approach) * g.approach).normalized();
  const Vec3& b = g.closing;
  const Box3 bounds = object.bounds();
  const double reach = (bounds.extents().norm() + (g.centre - bounds.center()).norm()) + 0.01;
  const std::vector<LineCrossing> hits = object.crossings(g.centre, b, -reach, reach);
  // The line starts outside the object: crossings before the centre alternate entry / exit.
  std::size_t before = 0;
  while (before < hits.size() && hits[before].t < 0.0) ++before;
  if (before == 0 || before == hits.size()) return Verdict::kNoContact;
  if (before % 2 == 0) return Verdict::kCentreOutside;
  const LineCrossing& entry = hits[before - 1];
  const LineCrossing& exit = hits[before];
  if (entry.normal.dot(b) >= 0.0 || exit.normal.dot(b) <= 0.0) return Verdict::kCentreOutside;  // inconsistent mesh
  const double width = exit.t - entry.t;
  if (width > gripper.max_aperture) return Verdict::kTooWide;
  const double mid = 0.5 * (entry.t + exit.t);
  g.centre += mid * b;
  g.width = width;
  g.contacts = {g.centre - 0.5 * width * b, g.centre + 0.5 * width * b};
  g.normals = {entry.normal, exit.normal};
  if (!within_cone(entry.normal, -b, options.friction) || !within_cone(exit.normal, b, options.friction))
    return Verdict::kFriction;
  if (centre_of_mass && options.max_moment_arm >= 0.0 &&
      gravity_lever(*centre_of_mass, g.centre, b) > options.max_moment_arm)
    return Verdict::kPivot;
  g.opening = std::min(width + gripper.opening_margin, gripper.max_aperture);
  // Other material between a contact and its open jaw would be met first on closing.
  for (const LineCrossing& h : hits) {
    const double t = h.t - mid;
    const double a = std::abs(t);
    if (a > 0.5 * width + 1e-9 && a < 0.5 * g.opening) return Verdict::kBlockedStroke;
  }
  return swept_gripper_collision(gripper, g.world_T_tcp(), g.opening, options.approach_sweep, &object, obstacles);
}

double gravity_lever(const Vec3& centre_of_mass, const Vec3& contact_midpoint, const Vec3& contact_axis) {
  // Gravity's torque about the contact axis u is m g (c − p)·(ĝ × u): its lever.
  const Vec3 gravity = -Vec3::UnitZ();
  return std::abs((centre_of_mass - contact_midpoint).dot(gravity.cross(contact_axis.normalized())));
}

Vec3 centre_of_mass(const Mesh& mesh) {
  double volume = 0.0;
  Vec3 moment = Vec3::Zero();
  for (const auto& f : mesh.faces) {
    const Vec3& a = mesh.vertices[f[0]];
    const Vec3& b = mesh.vertices[f[1]];
    const Vec3& c = mesh.vertices[f[2]];
    const double v = a.dot(b.cross(c)) / 6.0;  // signed tetrahedron with the origin
    volume += v;
    moment += v * (a + b + c) / 4.0;
  }
  if (std::abs(volume) < 1e-15) throw std::invalid_argument("centre_of_mass: the mesh encloses no volume");
  return moment / volume;
}

}  // namespace symgrasp::grasp
