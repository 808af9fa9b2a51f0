// Grasp planning speed (goals: all grasps of one object ≤ 1 s; one IK solve ≤ 20 µs, see
// bench_arm): a soda-can-sized cylinder at C3 with its rotational family, IK-filtered for the
// LWA3; the eq. 4 search from a fixed feasible start; one simulated execution.
#include <benchmark/benchmark.h>

#include "grasp/grasp.hpp"

namespace {

using namespace symgrasp;

Mesh can_at_c3() {
  Mesh m = make_revolved_profile({{0.0, 0.0}, {0.033, 0.0}, {0.033, 0.12}, {0.0, 0.12}}, 72);
  for (Vec3& v : m.vertices) v += Vec3(0.35, 0.0, 0.0);
  return m;
}

grasp::GraspFamily can_family() {
  grasp::GraspFamily f;
  f.kind = grasp::GraspFamily::Kind::kRotational;
  f.axis = Line{Vec3(0.35, 0.0, 0.0), Vec3::UnitZ()};
  f.alpha_min = 0.0;
  f.alpha_max = 0.12;
  return f;
}

void BM_PlanAllGraspsOfACan(benchmark::State& state) {
  const grasp::ArmReach arm;
  const grasp::GraspPlanner planner(can_at_c3(), grasp::Obstacles{}, grasp::PlannerOptions{}, &arm);
  std::size_t grasps = 0;
  for (auto _ : state) {
    RandomStream rng(StreamKey{1, "bench_grasp", "can", "C3", 0, "grasp"});
    grasps = planner.plan(can_family(), rng).grasps.size();
    benchmark::DoNotOptimize(grasps);
  }
  state.counters["grasps"] = double(grasps);
}
BENCHMARK(BM_PlanAllGraspsOfACan)->Unit(benchmark::kMillisecond);

void BM_ManipulabilitySearch(benchmark::State& state) {
  const grasp::ArmReach arm;
  const grasp::GraspPlanner planner(can_at_c3(), grasp::Obstacles{}, grasp::PlannerOptions{}, &arm);
  RandomStream rng(StreamKey{1, "bench_grasp", "can", "C3", 0, "grasp"});
  const grasp::GraspPlan plan = planner.plan(can_family(), rng);
  const grasp::SearchOptions options;
  RandomStream start_rng(StreamKey{1, "bench_grasp", "can", "C3", 0, "start"});
  const auto start = grasp::random_start(plan, arm, planner.options().steps, start_rng);
  if (!start) {
    state.SkipWithError("no feasible start");
    return;
  }
  const grasp::Grasp& seed = plan.seeds.at(std::size_t(start->grasp.family));
  int moves = 0;
  for (auto _ : state) {
    const auto r = grasp::optimize_manipulability(planner, can_family(), seed, start->grasp, start->solution, options);
    moves = r.moves;
    benchmark::DoNotOptimize(r.manipulability_final);
  }
  state.counters["moves"] = moves;
}
BENCHMARK(BM_ManipulabilitySearch)->Unit(benchmark::kMillisecond);

void BM_SimulatedExecution(benchmark::State& state) {
  const Mesh can = can_at_c3();
  const grasp::CollisionMesh truth(can);
  const Vec3 com = grasp::centre_of_mass(can);
  grasp::Grasp g;
  g.centre = Vec3(0.35, 0.0, 0.06);
  g.approach = Vec3::UnitX();
  g.closing = Vec3::UnitY();
  grasp::check_grasp(g, truth, grasp::Obstacles{}, grasp::GripperGeometry{}, grasp::CheckOptions{});
  RandomStream rng(StreamKey{1, "bench_grasp", "can", "C3", 0, "execution"});
  const grasp::ExecutionOptions options;
  for (auto _ : state) {
    const Pose error = grasp::sample_calibration_error(rng, options, g.centre);
    benchmark::DoNotOptimize(grasp::execute_grasp(g, truth, com, grasp::Obstacles{}, grasp::GripperGeometry{}, options, error).success);
  }
}
BENCHMARK(BM_SimulatedExecution)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
