#include <gtest/gtest.h>

#include <cmath>

#include "core/core.hpp"

using namespace symgrasp;

TEST(Conventions, GridRowsGoAwayFromTheRobotAndColumnsAcross) {
  const auto a1 = table_location("A1"), d1 = table_location("D1"), a5 = table_location("A5");
  EXPECT_NEAR(d1.xy.x() - a1.xy.x(), 3 * TableGrid::kPitch, 1e-12);  // +x away from the robot
  EXPECT_NEAR(a1.xy.y() - a5.xy.y(), 4 * TableGrid::kPitch, 1e-12);  // column 1 on the left (+y)
  EXPECT_NEAR(table_location("C3").xy.x(), 0.35, 1e-12);
  EXPECT_NEAR(table_location("C3").xy.y(), 0.0, 1e-12);
  EXPECT_EQ(table_locations().size(), 25u);
  EXPECT_THROW(table_location("E9"), InputError);
}

TEST(Conventions, TableTwoCellsAreWithinTheLwa3Reach) {
  // LWA3: shoulder–wrist at most 0.328 + 0.2765 = 0.6045 m; the wrist centre lies 0.2 m (wrist–
  // flange) plus the gripper's 0.10 m flange–tool-point behind the grasp point. Keep 10 % of the
  // reach in reserve so that the arm is not stretched (manipulability falls to 0 there).
  const Vec3 shoulder = default_world_T_arm_base().translation();
  const double reach = 0.9 * 0.6045, wrist_to_tool = 0.30;
  for (const char* cell : {"B4", "C3", "C4"}) {
    const TableLocation loc = table_location(cell);
    for (double z : {0.03, 0.08, 0.15}) {        // grasp heights on 6–20 cm objects
      const Vec3 tool(loc.xy.x(), loc.xy.y(), z);
      // Side approach along +x from the robot, and top-down approach.
      const Vec3 side_wrist = tool - wrist_to_tool * Vec3::UnitX();
      const Vec3 top_wrist = tool + wrist_to_tool * Vec3::UnitZ();
      EXPECT_LT((side_wrist - shoulder).norm(), reach) << cell << " side z=" << z;
      EXPECT_LT((top_wrist - shoulder).norm(), reach) << cell << " top z=" << z;
    }
  }
}

TEST(Conventions, DefaultCameraSeesEveryCellWithinKinectRange) {
  const Pose world_T_camera = default_world_T_camera();
  const Pose camera_T_world = world_T_camera.inverse();
  const Intrinsics K;
  for (const auto& loc : table_locations())
    for (double z : {0.0, 0.2}) {
      const Vec3 p = camera_T_world * Vec3(loc.xy.x(), loc.xy.y(), z);
      ASSERT_GT(p.z(), 0.5) << loc.name;  // Kinect v1 minimum range
      ASSERT_LT(p.z(), 4.0) << loc.name;
      const Vec2 px = K.project(p);
      EXPECT_TRUE(px.x() > 0 && px.x() < K.width && px.y() > 0 && px.y() < K.height) << loc.name;
    }
  // Camera frame: OpenCV (x right, y down, z forward); image "down" points mostly to world -z.
  EXPECT_LT(world_T_camera.linear().col(1).z(), 0.0);
}
