// The world's fixed layout: table grid, Table I placements, camera and arm base poses.
// docs/CONVENTIONS.md states the same numbers; a test keeps them reachable by the LWA3 arm.
#include "core/core.hpp"

#include <cmath>

namespace symgrasp {
namespace {

constexpr double kDeg = kPi / 180.0;

std::vector<TableLocation> make_locations() {
  std::vector<TableLocation> all;
  for (int row = 0; row < TableGrid::kRows; ++row)
    for (int col = 1; col <= TableGrid::kColumns; ++col) {
      TableLocation loc;
      loc.name = std::string(1, char('A' + row)) + std::to_string(col);
      loc.xy = {TableGrid::kRowA_x + row * TableGrid::kPitch,
                TableGrid::kColumn3_y - (col - 3) * TableGrid::kPitch};
      all.push_back(loc);
    }
  // Table I placements: five cells spread over the camera's view, each with its own yaw, so
  // that the object is seen from five different perspectives (the paper's P1..P5).
  const struct { const char* name; const char* cell; double yaw_deg; } placements[] = {
      {"P1", "C3", 0.0}, {"P2", "B2", 30.0}, {"P3", "B4", 60.0}, {"P4", "D2", 90.0}, {"P5", "D4", 120.0}};
  for (const auto& p : placements) {
    TableLocation loc;
    for (const auto& c : all)
      if (c.name == p.cell) loc = c;
    loc.name = p.name;
    loc.yaw = p.yaw_deg * kDeg;
    all.push_back(loc);
  }
  return all;
}

}  // namespace

const std::vector<TableLocation>& table_locations() {
  static const std::vector<TableLocation> locations = make_locations();
  return locations;
}

TableLocation table_location(const std::string& name) {
  std::string valid;
  for (const auto& loc : table_locations()) {
    if (loc.name == name) return loc;
    valid += (valid.empty() ? "" : ", ") + loc.name;
  }
  throw InputError("unknown table location '" + name + "' (expected one of " + valid + ")");
}

Pose look_at(const Vec3& eye, const Vec3& target) {
  const Vec3 z = (target - eye).normalized();  // optical axis
  Vec3 x = z.cross(Vec3::UnitZ());               // image right
  if (x.norm() < 1e-9) x = Vec3::UnitY().cross(z);  // looking straight up or down
  x.normalize();
  const Vec3 y = z.cross(x);                     // image down
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

Pose default_world_T_camera() {
  // Kinect on the robot's head: 0.15 m behind the table edge, 0.75 m above the table top,
  // looking at the centre of cell C3 (0.35, 0, 0), i.e. 56° below the horizon, 0.90 m away.
  return look_at(Vec3(-0.15, 0.0, 0.75), Vec3(0.35, 0.0, 0.0));
}

Pose default_world_T_arm_base() {
  // Right arm of the robot: shoulder centre 0.10 m behind the table edge, 0.20 m to the robot's
  // right, 0.45 m above the table top; base axes parallel to the world's.
  Pose T = Pose::Identity();
  T.translation() = Vec3(-0.10, -0.20, 0.45);
  return T;
}

}  // namespace symgrasp
