// Known-answer tests of the physics judge: Coulomb's friction threshold of a two-jaw lift, a hand
// that meets the table or the object on the way, and determinism. Every expected value follows
// from the physics stated beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/io.hpp"
#include "physics/physics.hpp"

using namespace symgrasp;
using namespace symgrasp::physics;

namespace {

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

const io::ObjectSpec& household(const std::string& name) {
  static const std::vector<io::ObjectSpec> all =
      io::load_household_dataset(std::filesystem::path(SYMGRASP_SOURCE_DIR) / "datasets" / "household.yaml");
  for (const auto& o : all)
    if (o.name == name) return o;
  throw std::runtime_error("no household object " + name);
}

/// The household object as the physics engine sees it, standing at `at`.
PhysicsScene household_scene(const std::string& name, const Vec3& at, bool exact = true) {
  io::ObjectSpec spec = household(name);
  const Mesh mesh = io::build_procedural_mesh(spec);
  if (!exact) spec.procedural.reset();  // as a scan: its convex hull, if that passes
  // As a scan the cup is refused; its hull is what a decomposition that closes cavities would give.
  const std::vector<ConvexPiece> pieces =
      exact ? physics_model(spec, mesh).pieces : std::vector<ConvexPiece>{ConvexPiece{mesh.vertices}};
  if (pieces.empty()) throw std::runtime_error(physics_model(spec, mesh).reason);
  double volume = 0.0;
  for (const ConvexPiece& p : pieces) volume += convex_volume(p);
  PhysicsScene s;
  s.object.pieces = pieces;
  s.object.mass = volume * 600.0;
  s.object.world_T_body.translation() = at;
  return s;
}

/// A top grasp across a wall at radius r from the axis at (x0, 0), closing radially along x.
Pose rim_grasp(const Vec3& axis_foot, double r, double z) {
  Pose T = Pose::Identity();
  T.linear().col(2) = -Vec3::UnitZ();
  T.linear().col(1) = Vec3::UnitX();
  T.linear().col(0) = Vec3::UnitX().cross(-Vec3::UnitZ());
  T.translation() = axis_foot + Vec3(r, 0.0, z);
  return T;
}

}  // namespace

// The decomposition of a solid of revolution holds the faceted mesh's volume up to the chords of
// its 24 meridians against the mesh's 96 (a ring loses 1 - sin x / x, x = 2π/n: 1.14 % at 24,
// 0.07 % at 96; a solid core the same), and the cavity of a cup lies outside it. A convex solid (the
// apple, a spheroid) is one piece.
TEST(RevolvedPieces, HoldTheMeshVolumeAndLeaveTheCavityOpen) {
  for (const std::string name : {"microwave_cup", "toilet_paper_roll", "jam_jar", "bowl", "apple", "soda_can"}) {
    const io::ObjectSpec& spec = household(name);
    const PhysicsModel model = physics_model(spec, io::build_procedural_mesh(spec));
    ASSERT_TRUE(model.reason.empty()) << name << ": " << model.reason;
    EXPECT_LT(model.volume, model.quality.mesh_volume) << name;  // chords lie inside
    EXPECT_GT(model.volume, (1.0 - 0.0114) * model.quality.mesh_volume) << name;
    std::printf("%s: %zu pieces, %.2f ml (mesh %.2f ml)\n", name.c_str(), model.pieces.size(), model.volume * 1e6,
                model.quality.mesh_volume * 1e6);
  }
  EXPECT_EQ(physics_model(household("apple"), io::build_procedural_mesh(household("apple"))).pieces.size(), 1u);
  // The quality test: every exact model passes, with its cavity probes outside.
  for (const std::string name : {"microwave_cup", "toilet_paper_roll", "bowl", "apple"}) {
    const PhysicsModel m = physics_model(household(name), io::build_procedural_mesh(household(name)));
    EXPECT_TRUE(m.quality.passes) << name;
    EXPECT_NEAR(m.quality.union_volume, m.volume, 0.01 * m.volume) << name;  // Monte Carlo, 50 000 samples
    EXPECT_LT(m.quality.boundary_p95, 0.001) << name;  // the 24-gon chords lie within 0.5 mm
    EXPECT_EQ(m.quality.probes.empty(), name == "apple") << name;
    EXPECT_TRUE(m.quality.probes_outside) << name;
  }
  // As a scan (no procedural shape), a cup's hull fills the cavity: refused.
  io::ObjectSpec scan = household("microwave_cup");
  scan.procedural.reset();
  const PhysicsModel hull = physics_model(scan, io::build_procedural_mesh(household("microwave_cup")));
  EXPECT_NE(hull.reason.find("no physics model"), std::string::npos);
  EXPECT_GT(hull.quality.volume_error, 1.0);  // the hull holds several times the cup's material
  io::ObjectSpec can = household("soup_can");
  can.procedural.reset();
  EXPECT_TRUE(physics_model(can, io::build_procedural_mesh(household("soup_can"))).reason.empty());
}

// The cup grasped on its rim with one finger inside lifts: its cavity is open. Its convex hull
// (what a decomposition that closes cavities gives) stops the inner finger on the "lid".
TEST(SimulateGrasp, TheCupGraspedOnItsRimWithAFingerInsideLifts) {
  const grasp::GripperGeometry gripper;
  const Vec3 at(0.4, 0.0, 0.0);
  const Pose grasp = rim_grasp(at, 0.0455, 0.06);  // the wall's middle 1 cm below the rim
  const TrialOutcome exact = simulate_grasp(household_scene("microwave_cup", at), gripper, grasp, 0.03);
  EXPECT_TRUE(exact.success) << exact.failure;
  const TrialOutcome hull = simulate_grasp(household_scene("microwave_cup", at, false), gripper, grasp, 0.03);
  EXPECT_FALSE(hull.success);
  std::printf("cup on its rim: exact pieces %s (%.0f ms); hull: %s\n", exact.success ? "lifted" : exact.failure.c_str(),
              exact.wall_ms, hull.success ? "lifted" : hull.failure.c_str());
}

// The roll grasped through its wall (one finger in the 40 mm core) lifts likewise.
TEST(SimulateGrasp, TheRollGraspedThroughItsWallLifts) {
  const grasp::GripperGeometry gripper;
  const Vec3 at(0.4, 0.0, 0.0);
  const TrialOutcome t = simulate_grasp(household_scene("toilet_paper_roll", at), gripper, rim_grasp(at, 0.038, 0.08), 0.05);
  EXPECT_TRUE(t.success) << t.failure << ", rise " << t.rise << ", width " << t.closed_width << ", pushed "
                         << t.approach_displacement;
}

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
  ASSERT_GE(t.frames.size(), 2u);
  const double tips = t.frames[1].world_T_tcp.translation().z() - gripper.tip_depth;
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
  EXPECT_GT(lid.frames[1].world_T_tcp.translation().z() - gripper.tip_depth, 0.12 - 0.003);  // stopped on the lid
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
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(a.frames[i].world_T_object.matrix(), b.frames[i].world_T_object.matrix());
    EXPECT_EQ(a.frames[i].world_T_tcp.matrix(), b.frames[i].world_T_tcp.matrix());
  }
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

// Torsion: two pads pressing with F resist a torque about their contact axis of at most 2 γ F
// (γ the torsional coefficient). A 0.3 kg, 30 cm bar grasped across its width from above with the
// contact axis d from its centre of mass feels m g d. At half the capacity it is lifted (the soft
// contacts let it sag about 11°); at twice it, it turns in the jaws, past 20°.
TEST(SimulateGrasp, ABarHeldOffItsCentreTurnsInTheJawsPastTheTorsionalCapacity) {
  const double mass = 0.3;
  PhysicsOptions o;
  const double capacity = 2.0 * o.torsional_friction * o.finger_force;
  const grasp::GripperGeometry gripper;
  TrialOutcome t[2];
  const double shares[2] = {0.5, 2.0};
  for (int k = 0; k < 2; ++k) {
    const double d = shares[k] * capacity / (mass * kG);
    const PhysicsScene scene = one_object(box(0.30, 0.03, 0.04), mass, Vec3(0.4, 0.0, 0.0));
    t[k] = simulate_grasp(scene, gripper, top_grasp(Vec3(0.4 + d, 0.0, 0.03)), 0.05, o);
    std::printf("offset %.1f mm (%.1f x capacity): %s, tilt %.1f deg, rise %.1f mm\n", d * 1e3, shares[k],
                t[k].success ? "lifted" : t[k].failure.c_str(), t[k].tilt_deg, t[k].rise * 1e3);
  }
  EXPECT_TRUE(t[0].success) << t[0].failure;
  EXPECT_GT(t[1].tilt_deg, 20.0);
  EXPECT_LT(t[0].tilt_deg, t[1].tilt_deg);
}
