// Simulated execution: the tight-fit failure the paper saw, missed fingers, gravity's lever and
// the calibration error's statistics.
#include <gtest/gtest.h>

#include <cmath>

#include "grasp_fixtures.hpp"

namespace symgrasp::grasp {
namespace {

using testing::cylinder;
using testing::side_grasp;

TEST(Execution, CompletionThreeMillimetresSmallerCollidesWithATightMargin) {
  // The truth: R = 25 mm; the completion: R = 22 mm. The jaws open to the planned width + margin.
  const double R = 0.025, H = 0.12;
  const CollisionMesh truth(cylinder(R, H));
  const Vec3 com = centre_of_mass(cylinder(R, H));
  const CollisionMesh completion(cylinder(R - 0.003, H));
  for (const double margin : {0.001, 0.010}) {
    GripperGeometry gripper;
    gripper.opening_margin = margin;
    Grasp g = side_grasp(0, 0, 0.06, Vec3::UnitX());
    ASSERT_EQ(check_grasp(g, completion, Obstacles{}, gripper, CheckOptions{}), Verdict::kOk);
    EXPECT_NEAR(g.width, 2 * (R - 0.003), 1e-4);
    EXPECT_NEAR(g.opening, g.width + margin, 1e-12);
    const Execution e = execute_grasp(g, truth, com, Obstacles{}, gripper, ExecutionOptions{}, Pose::Identity());
    if (margin < 0.005) {
      EXPECT_FALSE(e.success);
      EXPECT_EQ(e.failure, "contact while approaching the object");
    } else {
      EXPECT_TRUE(e.success) << e.failure;
      EXPECT_NEAR(e.width, 2 * R, 1e-4);
    }
  }
}

TEST(Execution, FingerMissesWhenTheObjectIsElsewhere) {
  const double R = 0.025, H = 0.12;
  const Mesh can = cylinder(R, H);
  const CollisionMesh truth(can);
  Grasp g = side_grasp(0, 0, 0.06, Vec3::UnitX());
  ASSERT_EQ(check_grasp(g, truth, Obstacles{}, GripperGeometry{}, CheckOptions{}), Verdict::kOk);
  // Off by 8 cm upward: the jaws pass above the lid and close on air.
  Pose error = Pose::Identity();
  error.translation() = Vec3(0.0, 0.0, 0.08);
  const Execution e = execute_grasp(g, truth, centre_of_mass(can), Obstacles{}, GripperGeometry{}, ExecutionOptions{}, error);
  EXPECT_FALSE(e.success);
  EXPECT_EQ(e.failure, "a finger missed the object");
}

TEST(Execution, GravityLeverAboutTheContactAxis) {
  // A top grasp on a horizontal bar's end, closing across it: the centre of mass hangs a long
  // way off the contact axis horizontally, so the bar turns out of the jaws.
  const Mesh bar = make_extruded_polygon({{-0.01, -0.1}, {0.01, -0.1}, {0.01, 0.1}, {-0.01, 0.1}}, 0.03);
  const CollisionMesh truth(bar);
  const Vec3 com = centre_of_mass(bar);
  for (const double y : {0.0, 0.08}) {
    Grasp g;
    g.centre = Vec3(0.0, y, 0.02);
    g.approach = -Vec3::UnitZ();
    g.closing = Vec3::UnitX();
    ASSERT_EQ(check_grasp(g, truth, Obstacles{}, GripperGeometry{}, CheckOptions{}), Verdict::kOk);
    const Execution e = execute_grasp(g, truth, com, Obstacles{}, GripperGeometry{}, ExecutionOptions{}, Pose::Identity());
    EXPECT_NEAR(e.moment_arm, std::abs(y), 1e-9);
    EXPECT_EQ(e.success, y < 0.015) << e.failure;
  }
}

TEST(Execution, CalibrationErrorHasTheConfiguredSpread) {
  ExecutionOptions o;
  RandomStream rng(StreamKey{3, "test_grasp", "", "", 0, "calibration"});
  const Vec3 about(0.3, 0.1, 0.05);
  double sum_t2 = 0.0, sum_r2 = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const Pose E = sample_calibration_error(rng, o, about);
    // The centre moves by the translation alone (the rotation is about it).
    sum_t2 += (E * about - about).squaredNorm();
    sum_r2 += std::pow(Eigen::AngleAxisd(E.linear()).angle(), 2);
  }
  EXPECT_NEAR(std::sqrt(sum_t2 / n), std::sqrt(3.0) * o.sigma_translation, 0.05 * std::sqrt(3.0) * o.sigma_translation);
  EXPECT_NEAR(std::sqrt(sum_r2 / n), o.sigma_rotation, 0.05 * o.sigma_rotation);
  // The same key draws the same errors.
  RandomStream a(StreamKey{3, "test_grasp", "", "", 1, "calibration"}), b(StreamKey{3, "test_grasp", "", "", 1, "calibration"});
  EXPECT_TRUE(sample_calibration_error(a, o, about).isApprox(sample_calibration_error(b, o, about)));
}

// Force closure on a box: closing square to its faces needs no friction (the grid's 0.1); turned by
// θ about the approach axis, the closing line meets both faces θ off their normals, so the two
// contacts need μ = tan θ: 20° gives 0.364, in closure from the grid's 0.4 on.
TEST(ForceClosure, AClosingLineTurnedByThetaNeedsTanTheta) {
  const Mesh box = make_extruded_polygon({{-0.025, -0.1}, {0.025, -0.1}, {0.025, 0.1}, {-0.025, 0.1}}, 0.1);
  const CollisionMesh truth(box);
  Grasp g;
  g.centre = Vec3(0.0, 0.0, 0.05);
  g.approach = -Vec3::UnitZ();
  g.closing = Vec3::UnitX();
  g.opening = 0.07;
  const ForceClosure square = force_closure(g, truth, GripperGeometry{}, Pose::Identity());
  ASSERT_TRUE(square.contact);
  EXPECT_NEAR(square.mu_needed, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(square.mu_grid, 0.1);
  const double theta = 20.0 * M_PI / 180.0;
  g.closing = Vec3(std::cos(theta), std::sin(theta), 0.0);
  const ForceClosure turned = force_closure(g, truth, GripperGeometry{}, Pose::Identity());
  ASSERT_TRUE(turned.contact);
  EXPECT_NEAR(turned.mu_needed, std::tan(theta), 1e-9);
  EXPECT_DOUBLE_EQ(turned.mu_grid, 0.4);
  // Beyond the grid (a 60° turn needs 1.73) or beside the object: no closure.
  g.closing = Vec3(std::cos(1.05), std::sin(1.05), 0.0);
  g.opening = 0.2;
  EXPECT_TRUE(std::isnan(force_closure(g, truth, GripperGeometry{}, Pose::Identity()).mu_grid));
  Pose away = Pose::Identity();
  away.translation() = Vec3(0.0, 0.0, 0.2);
  EXPECT_FALSE(force_closure(g, truth, GripperGeometry{}, away).contact);
}

}  // namespace
}  // namespace symgrasp::grasp
