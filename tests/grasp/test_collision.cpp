// CollisionMesh and gripper boxes against shapes whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "grasp_fixtures.hpp"

namespace symgrasp::grasp {
namespace {

using testing::box;
using testing::cylinder;

OrientedBox axis_box(const Vec3& centre, const Vec3& half, double yaw = 0.0) {
  OrientedBox b;
  b.world_T_box = Pose::Identity();
  b.world_T_box.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  b.world_T_box.translation() = centre;
  b.half_extents = half;
  return b;
}

TEST(CollisionMesh, BoxOverlapMatchesSeparation) {
  const CollisionMesh cube(box(0.0, 0.1, 0.0, 0.1, 0.1));
  // Overlapping a face, clear of it by 1 mm, and (rotated 45°) reaching past a corner.
  EXPECT_TRUE(cube.intersects(axis_box(Vec3(0.12, 0.05, 0.05), Vec3(0.03, 0.01, 0.01))));
  EXPECT_FALSE(cube.intersects(axis_box(Vec3(0.131, 0.05, 0.05), Vec3(0.03, 0.01, 0.01))));
  // Boxes out along the diagonal from the cube's vertical edge at (0.1, 0.1): axis-aligned, the
  // box's own edge meets it at a centre distance of h·√2; turned 45°, the box's face at h.
  const double h = 0.01;
  const Vec3 diag = Vec3(1, 1, 0).normalized(), edge(0.1, 0.1, 0.05);
  EXPECT_TRUE(cube.intersects(axis_box(edge + (h * std::sqrt(2.0) - 0.001) * diag, Vec3(h, h, h))));
  EXPECT_FALSE(cube.intersects(axis_box(edge + (h * std::sqrt(2.0) + 0.001) * diag, Vec3(h, h, h))));
  EXPECT_TRUE(cube.intersects(axis_box(edge + (h - 0.001) * diag, Vec3(h, h, h), M_PI / 4)));
  EXPECT_FALSE(cube.intersects(axis_box(edge + (h + 0.001) * diag, Vec3(h, h, h), M_PI / 4)));
  // A box wholly inside touches no triangle; `contains` reports its centre inside.
  EXPECT_FALSE(cube.intersects(axis_box(Vec3(0.05, 0.05, 0.05), Vec3(0.01, 0.01, 0.01))));
  EXPECT_TRUE(cube.contains(Vec3(0.05, 0.05, 0.05)));
  EXPECT_FALSE(cube.contains(Vec3(0.15, 0.05, 0.05)));
}

TEST(CollisionMesh, LineCrossingsOfACylinder) {
  const double R = 0.03;
  const CollisionMesh can(cylinder(R, 0.1, 0.0, 0.0, 720));
  // Through the axis: entry and exit at ±R (the 720-gon's flat sides lie at R cos(π/720)).
  const auto hits = can.crossings(Vec3(-0.2, 0.0, 0.05), Vec3::UnitX(), 0.0, 0.4);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].t, 0.2 - R, 1e-5);
  EXPECT_NEAR(hits[1].t, 0.2 + R, 1e-5);
  EXPECT_LT(hits[0].normal.dot(Vec3::UnitX()), -0.999);
  EXPECT_GT(hits[1].normal.dot(Vec3::UnitX()), 0.999);
  // A chord at offset s is 2·sqrt(R² − s²) long.
  const double s = 0.02;
  const auto chord = can.crossings(Vec3(-0.2, s, 0.05), Vec3::UnitX(), 0.0, 0.4);
  ASSERT_EQ(chord.size(), 2u);
  EXPECT_NEAR(chord[1].t - chord[0].t, 2.0 * std::sqrt(R * R - s * s), 1e-4);
  EXPECT_TRUE(can.crossings(Vec3(-0.2, 0.05, 0.05), Vec3::UnitX(), 0.0, 0.4).empty());
}

TEST(Gripper, BoxesFrameTheOpening) {
  GripperGeometry g;
  Grasp grasp;
  grasp.centre = Vec3(0.3, 0.0, 0.1);
  grasp.approach = Vec3::UnitX();
  grasp.closing = Vec3::UnitY();
  const auto boxes = gripper_boxes(g, grasp.world_T_tcp(), 0.05);
  // Finger inner faces at |y| = 0.025, outer at 0.035; tips 10 mm past the centre along x.
  EXPECT_NEAR(boxes[0].world_T_box.translation().y() + boxes[0].half_extents.y(), -0.025, 1e-12);
  EXPECT_NEAR(boxes[1].world_T_box.translation().y() - boxes[1].half_extents.y(), 0.025, 1e-12);
  EXPECT_NEAR(boxes[1].world_T_box.translation().x() + boxes[1].half_extents.z(), 0.3 + g.tip_depth, 1e-12);
  // The palm begins where the fingers end.
  EXPECT_NEAR(boxes[2].world_T_box.translation().x() + boxes[2].half_extents.z(),
              0.3 + g.tip_depth - g.finger_length, 1e-12);
  // The TCP frame is right-handed with z = approach, y = closing.
  const Pose T = grasp.world_T_tcp();
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE(T.linear().col(2).isApprox(Vec3::UnitX()));
  EXPECT_TRUE(T.linear().col(1).isApprox(Vec3::UnitY()));
}

TEST(Gripper, CentreOfMassOfACylinderIsHalfWayUp) {
  const Vec3 c = centre_of_mass(cylinder(0.03, 0.12, 0.2, -0.1));
  EXPECT_NEAR(c.x(), 0.2, 1e-9);
  EXPECT_NEAR(c.y(), -0.1, 1e-9);
  EXPECT_NEAR(c.z(), 0.06, 1e-9);
}


// Every verdict's name (as results tables print it) parses back to the verdict; kCount sizes the
// planner's rejection counts.
TEST(GraspVerdict, EveryValueParsesBackFromItsString) {
  for (std::size_t i = 0; i < std::size_t(Verdict::kCount); ++i) {
    Verdict parsed = Verdict::kCount;
    ASSERT_TRUE(StringToVerdict(to_string(Verdict(i)), &parsed)) << to_string(Verdict(i));
    EXPECT_EQ(parsed, Verdict(i));
  }
  Verdict untouched = Verdict::kPivot;
  EXPECT_FALSE(StringToVerdict("unknown", &untouched));
  EXPECT_EQ(untouched, Verdict::kPivot);
  EXPECT_EQ(GraspPlan{}.rejected.size(), std::size_t(Verdict::kCount));
}

}  // namespace
}  // namespace symgrasp::grasp
