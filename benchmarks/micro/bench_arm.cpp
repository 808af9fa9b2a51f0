// Micro-benchmarks of symgrasp::arm: one closed-form IK solve (one branch and all eight), the
// Jacobian with its manipulability, and the feasible arm-angle intervals of one branch.
// docs/BUILDING.md, pitfall 9: Debian's libbenchmark reports itself as a DEBUG build; compare figures
// between runs on the same machine only.
//
//   bench_arm [--benchmark_filter=REGEX] [--benchmark_min_time=SECONDS]
#include "arm/arm.hpp"
#include "core/core.hpp"

#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

namespace {

using symgrasp::Pose;
using symgrasp::arm::Joints;
using symgrasp::arm::Lwa3;

/// Reachable queries: poses of random configurations within the limits, with their own arm angle
/// and branch (so every solve succeeds and does the full work).
struct Query {
  Joints q;
  Pose pose;
  double psi;
  int branch;
};

const std::vector<Query>& queries() {
  static const std::vector<Query> all = [] {
    const Lwa3 arm;
    symgrasp::StreamKey key;
    key.seed = 2015;
    key.experiment = "bench_arm";
    key.stage = "poses";
    symgrasp::RandomStream rng(key);
    std::vector<Query> out;
    for (int i = 0; i < 256; ++i) {
      Joints q;
      for (int j = 0; j < 7; ++j) {
        const double limit = (j % 2 == 0) ? arm.geometry().roll_limit : arm.geometry().pitch_limit;
        q[j] = rng.uniform(-limit, limit);
      }
      out.push_back({q, arm.forward(q), arm.arm_angle(q), symgrasp::arm::branch_of(q)});
    }
    return out;
  }();
  return all;
}

void BM_InverseOneBranch(benchmark::State& state) {
  const Lwa3 arm;
  const auto& qs = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = qs[i++ % qs.size()];
    benchmark::DoNotOptimize(arm.inverse(x.pose, x.psi, x.branch));
  }
}
BENCHMARK(BM_InverseOneBranch);

void BM_InverseAllBranches(benchmark::State& state) {
  const Lwa3 arm;
  const auto& qs = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = qs[i++ % qs.size()];
    benchmark::DoNotOptimize(arm.inverse(x.pose, x.psi));
  }
}
BENCHMARK(BM_InverseAllBranches);

void BM_JacobianAndManipulability(benchmark::State& state) {
  const Lwa3 arm;
  const auto& qs = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = qs[i++ % qs.size()];
    benchmark::DoNotOptimize(arm.jacobian(x.q));
    benchmark::DoNotOptimize(arm.manipulability(x.q));
  }
}
BENCHMARK(BM_JacobianAndManipulability);

void BM_FeasibleArmAngles(benchmark::State& state) {
  const Lwa3 arm;
  const auto& qs = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = qs[i++ % qs.size()];
    benchmark::DoNotOptimize(arm.feasible_arm_angles(x.pose, x.branch));
  }
}
BENCHMARK(BM_FeasibleArmAngles);

// A roll limit under 180° binds and takes the grid-and-bisection path.
void BM_FeasibleArmAnglesTightRollLimit(benchmark::State& state) {
  symgrasp::arm::Lwa3Geometry g;
  g.roll_limit = symgrasp::arm::radians(150);
  const Lwa3 arm(g);
  const auto& qs = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = qs[i++ % qs.size()];
    benchmark::DoNotOptimize(arm.feasible_arm_angles(x.pose, x.branch));
  }
}
BENCHMARK(BM_FeasibleArmAnglesTightRollLimit);

}  // namespace

BENCHMARK_MAIN();
