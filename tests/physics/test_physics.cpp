// Known-answer tests of the physics judge: Coulomb's friction threshold of a two-jaw lift, a hand
// that meets the table or the object on the way, and determinism. Every expected value follows
// from the physics stated beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "physics/physics.hpp"

using namespace symgrasp;
using namespace symgrasp::physics;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;

/// A solid cylinder standing on z = 0 of its frame: one convex piece (a 48-gon prism).
ConvexPiece cylinder(double radius, double height) {
  ConvexPiece p;
  for (int k = 0; k < 48; ++k) {
    const double a = 2 * kPi * k / 48;
    for (double z : {0.0, height}) p.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
  }
  return p;
}

/// A box on z = 0 of its frame, centred on its z axis.
ConvexPiece box(double x, double y, double z) {
  ConvexPiece p;
  for (double sx : {-0.5, 0.5})
    for (double sy : {-0.5, 0.5})
      for (double h : {0.0, z}) p.vertices.emplace_back(sx * x, sy * y, h);
  return p;
}

PhysicsScene one_object(const ConvexPiece& piece, double mass, const Vec3& at) {
  PhysicsScene s;
  s.object.pieces = {piece};
  s.object.mass = mass;
  s.object.world_T_body.translation() = at;
  return s;
}

/// A side grasp: approach along +x at height h, closing along y (the TCP frame of grasp::Grasp).
Pose side_grasp(const Vec3& centre) {
  Pose T = Pose::Identity();
  T.linear().col(2) = Vec3::UnitX();  // approach
  T.linear().col(1) = Vec3::UnitY();  // closing
  T.linear().col(0) = Vec3::UnitY().cross(Vec3::UnitX());
  T.translation() = centre;
  return T;
}

/// A top grasp: approach straight down, closing along y.
Pose top_grasp(const Vec3& centre) {
  Pose T = Pose::Identity();
  T.linear().col(2) = -Vec3::UnitZ();
  T.linear().col(1) = Vec3::UnitY();
  T.linear().col(0) = Vec3::UnitY().cross(-Vec3::UnitZ());
  T.translation() = centre;
  return T;
}

}  // namespace

// Two jaws pressing with F each hold a mass m lifted at acceleration a when the friction on both
// pads, 2 μ F, exceeds m (g + a): μ* = m (g + a) / (2F). A 60 mm cylinder of 0.3 kg at the default
// 40 N and 1 m/s² has μ* = 0.0405; it lifts at 1.5 μ* and stays on the table at 0.67 μ*.
TEST(SimulateGrasp, LiftsAboveCoulombsThresholdAndNotBelow) {
  const double mass = 0.3;
  const PhysicsScene scene = one_object(cylinder(0.03, 0.12), mass, Vec3(0.4, 0.0, 0.0));
  const grasp::GripperGeometry gripper;
  PhysicsOptions o;
  const double mu_star = mass * (kG + o.lift_acceleration) / (2.0 * o.finger_force);
  const Pose grasp = side_grasp(Vec3(0.4, 0.0, 0.06));
  o.friction = 1.5 * mu_star;
  const TrialOutcome holds = simulate_grasp(scene, gripper, grasp, 0.07, o);
  EXPECT_TRUE(holds.success) << holds.failure << ", rise " << holds.rise;
  EXPECT_NEAR(holds.rise, o.lift_height, 0.01);
  EXPECT_NEAR(holds.closed_width, 0.06, 0.002);  // the pads stop at the cylinder's diameter
  EXPECT_LT(holds.approach_displacement, 0.002);  // an open hand around it does not push it
  o.friction = 0.67 * mu_star;
  const TrialOutcome slips = simulate_grasp(scene, gripper, grasp, 0.07, o);
  EXPECT_FALSE(slips.success);
  EXPECT_LT(slips.rise, 0.02) << slips.failure;
  EXPECT_EQ(slips.failure, "slipped while lifting");
  std::printf("mu* = %.4f: at 1.5 mu* rise %.1f mm (%.0f ms), at 0.67 mu* rise %.1f mm\n", mu_star, holds.rise * 1e3,
              holds.wall_ms, slips.rise * 1e3);
}

// A hand driven into the table stops on it: the position-controlled hand pushes with at most its
// force limit against stiff contacts, so the fingertips end within millimetres of z = 0.
TEST(SimulateGrasp, AHandDrivenIntoTheTableStopsThere) {
  const PhysicsScene scene = one_object(cylinder(0.03, 0.12), 0.3, Vec3(0.6, 0.3, 0.0));  // far away
  const grasp::GripperGeometry gripper;
  // The TCP 3 cm below the table top: the fingertips (tip_depth below the TCP) would reach -4 cm.
  const TrialOutcome t = simulate_grasp(scene, gripper, top_grasp(Vec3(0.3, 0.0, -0.03)), 0.07);
  EXPECT_FALSE(t.success);
  EXPECT_EQ(t.failure, "the hand hit the table");
  ASSERT_GE(t.tcp_positions.size(), 2u);
  const double tips = t.tcp_positions[1].z() - gripper.tip_depth;
  EXPECT_GT(tips, -0.003);
  EXPECT_LT(tips, 0.003);
}

// A finger that meets the can during the approach pushes it: the displacement is recorded and the
// outcome is whatever the simulation gives. The jaws are centred 3 cm beside the can's axis, so
// the +y finger's path crosses the can's side; a finger that meets the lid from above presses it
// into the table instead and moves nothing (the hand stops there, force-limited).
TEST(SimulateGrasp, AFingerMeetingTheCanOnTheWayPushesIt) {
  const PhysicsScene scene = one_object(cylinder(0.033, 0.12), 0.35, Vec3(0.4, 0.0, 0.0));
  const grasp::GripperGeometry gripper;
  const TrialOutcome side = simulate_grasp(scene, gripper, side_grasp(Vec3(0.4, -0.03, 0.06)), 0.07);
  EXPECT_NE(side.failure.rfind("simulation", 0), 0u) << side.failure;
  EXPECT_GT(side.approach_displacement, 0.005) << side.failure;
  const TrialOutcome lid = simulate_grasp(scene, gripper, top_grasp(Vec3(0.4, 0.035, 0.09)), 0.07);
  EXPECT_LT(lid.approach_displacement, 0.001) << lid.failure;
  EXPECT_GT(lid.tcp_positions[1].z() - gripper.tip_depth, 0.12 - 0.003);  // stopped on the lid
  std::printf("pushed sideways %.1f mm (%s); on the lid %.2f mm (%s)\n", side.approach_displacement * 1e3,
              side.success ? "lifted" : side.failure.c_str(), lid.approach_displacement * 1e3,
              lid.success ? "lifted" : lid.failure.c_str());
}

// Same inputs, same trajectory bit for bit (MuJoCo is deterministic single-threaded; the model is
// rebuilt from the same text).
TEST(SimulateGrasp, IsDeterministic) {
  const PhysicsScene scene = one_object(box(0.06, 0.05, 0.15), 0.25, Vec3(0.4, 0.05, 0.0));
  const grasp::GripperGeometry gripper;
  const Pose grasp = side_grasp(Vec3(0.4, 0.05, 0.08));
  const TrialOutcome a = simulate_grasp(scene, gripper, grasp, 0.07), b = simulate_grasp(scene, gripper, grasp, 0.07);
  ASSERT_EQ(a.object_positions.size(), b.object_positions.size());
  for (std::size_t i = 0; i < a.object_positions.size(); ++i) EXPECT_EQ(a.object_positions[i], b.object_positions[i]);
  EXPECT_EQ(a.failure, b.failure);
  EXPECT_TRUE(a.success) << a.failure;
}

// Bad input is an exception naming what is wrong, never a MuJoCo exit.
TEST(SimulateGrasp, RefusesBadInput) {
  const grasp::GripperGeometry gripper;
  PhysicsScene scene = one_object(cylinder(0.03, 0.1), 0.3, Vec3(0.4, 0, 0));
  const Pose grasp = side_grasp(Vec3(0.4, 0, 0.05));
  EXPECT_THROW(simulate_grasp(scene, gripper, grasp, 0.2), std::invalid_argument);  // wider than the jaws
  scene.object.mass = 0.0;
  EXPECT_THROW(simulate_grasp(scene, gripper, grasp, 0.07), std::invalid_argument);
  scene.object.mass = 0.3;
  scene.object.pieces[0].vertices.resize(3);
  EXPECT_THROW(simulate_grasp(scene, gripper, grasp, 0.07), std::invalid_argument);
  scene.object.pieces[0] = box(0.05, 0.05, 0.0);  // flat: no volume to collide with
  EXPECT_THROW(simulate_grasp(scene, gripper, grasp, 0.07), std::invalid_argument);
  // What only MuJoCo can refuse is a failed trial with its message, never an exit: a mesh far
  // too large for its contact buffer of one.
  scene.object.pieces[0] = cylinder(0.03, 0.1);
  PhysicsOptions tiny;
  tiny.max_contacts = 1;
  const TrialOutcome t = simulate_grasp(scene, gripper, grasp, 0.07, tiny);
  EXPECT_FALSE(t.success);
  EXPECT_EQ(t.failure.rfind("simulation: ", 0), 0u) << t.failure;
}
