// One physics trial (MuJoCo): compile the scene, settle, approach 10 cm, close, lift 10 cm, hold
// 1 s (about 3 s of simulated time at 2 ms), on the soup can (3 frustums) and the creamer bottle.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "io/io.hpp"
#include "physics/physics.hpp"

using namespace symgrasp;

namespace {

Pose side_grasp(const Vec3& centre) {
  Pose T = Pose::Identity();
  T.linear().col(2) = Vec3::UnitX();
  T.linear().col(1) = Vec3::UnitY();
  T.linear().col(0) = Vec3::UnitY().cross(Vec3::UnitX());
  T.translation() = centre;
  return T;
}

physics::PhysicsScene household(const std::string& name) {
  for (const io::ObjectSpec& spec :
       io::load_household_dataset(std::filesystem::path(SYMGRASP_SOURCE_DIR) / "datasets" / "household.yaml"))
    if (spec.name == name) {
      const physics::PhysicsModel m = physics::physics_model(spec, io::build_procedural_mesh(spec));
      physics::PhysicsScene s;
      s.object.pieces = m.pieces;
      s.object.mass = m.volume * 600.0;
      s.object.world_T_body.translation() = Vec3(0.4, 0.0, 0.0);
      return s;
    }
  throw std::runtime_error("no household object " + name);
}

void BM_PhysicsTrial(benchmark::State& state, const std::string& name, double height, double opening) {
  const physics::PhysicsScene scene = household(name);
  const grasp::GripperGeometry gripper;
  bool lifted = false;
  for (auto _ : state) {
    const physics::TrialOutcome t = physics::simulate_grasp(scene, gripper, side_grasp(Vec3(0.4, 0.0, height)), opening);
    lifted = t.success;
    benchmark::DoNotOptimize(t.rise);
  }
  state.counters["pieces"] = double(scene.object.pieces.size());
  state.counters["lifted"] = lifted ? 1.0 : 0.0;
}

}  // namespace

BENCHMARK_CAPTURE(BM_PhysicsTrial, soup_can, std::string("soup_can"), 0.05, 0.07)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PhysicsTrial, creamer_bottle, std::string("creamer_bottle"), 0.07, 0.07)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
