// The table, the robot and the camera: the world's fixed layout (conventions.cpp, documented in
// docs/CONVENTIONS.md). World: origin on the table top at the middle of its near (robot-side)
// edge, +x away from the robot, +y to the robot's left, +z up; table top z = 0.
#pragma once

#include "core/geometry.hpp"

#include <array>
#include <string>
#include <vector>

namespace symgrasp {

/// A named place on the table: grid cell "A1".."D5", or a Table I placement "P1".."P5".
struct TableLocation {
  std::string name;
  Vec2 xy;             ///< object centre on the table, metres (world)
  double yaw = 0.0;    ///< object rotation about +z, radians
};

struct TableGrid {
  static constexpr int kRows = 4;           ///< A..D, A nearest the robot
  static constexpr int kColumns = 5;        ///< 1..5, 1 on the robot's left (+y)
  static constexpr double kPitch = 0.10;    ///< metres between cell centres
  static constexpr double kRowA_x = 0.15;   ///< x of row A's centres
  static constexpr double kColumn3_y = 0.0; ///< y of column 3's centres
};

/// Every named location: A1..D5 then P1..P5.
const std::vector<TableLocation>& table_locations();
/// The location called `name` (case-sensitive); throws InputError listing the valid names.
TableLocation table_location(const std::string& name);

/// Default pose of the Kinect on the robot's head, looking down at grid cell C3.
Pose default_world_T_camera();
/// Pose of the arm's base frame (shoulder centre, axes parallel to the world's).
Pose default_world_T_arm_base();
/// A camera pose at `eye` looking at `target` with the image's "up" as close to +z as possible.
Pose look_at(const Vec3& eye, const Vec3& target);

}  // namespace symgrasp
