// Micro-benchmarks of symgrasp::core and symgrasp::eval. docs/BUILDING.md, pitfall 9: Debian's
// libbenchmark reports itself as a DEBUG build (the library's own build type, not this code's):
// compare figures between runs on the same machine only.
//
//   bench_core_eval [--benchmark_filter=REGEX] [--benchmark_min_time=SECONDS]
#include "core/core.hpp"
#include "eval/eval.hpp"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

namespace {

using symgrasp::Mesh;
using symgrasp::RandomStream;
using symgrasp::Vec3;

constexpr double kRadius = 0.05;  // metres: an object-sized sphere

RandomStream stream(const std::string& stage) {
  symgrasp::StreamKey key;
  key.seed = 2015;
  key.experiment = "bench_core_eval";
  key.stage = stage;
  return RandomStream(key);
}

/// Subdivision level of the icosphere with `faces` = 20·4^s faces.
int subdivisions_for(std::int64_t faces) {
  int s = 0;
  for (std::int64_t f = 20; f < faces; f *= 4) ++s;
  return s;
}

/// Points near the sphere's surface (radius · (1 + 2% gaussian)), like a completion's.
std::vector<Vec3> near_surface_points(std::size_t n, const std::string& stage) {
  RandomStream rng = stream(stage);
  std::vector<Vec3> points(n);
  for (Vec3& p : points) p = kRadius * (1.0 + 0.02 * rng.gaussian()) * rng.unit_vector();
  return points;
}

const Mesh& icosphere_20480() {
  static const Mesh mesh = symgrasp::make_icosphere(kRadius, 5);
  return mesh;
}

void BM_PhiloxGaussian(benchmark::State& state) {
  const auto n = state.range(0);
  RandomStream rng = stream("gaussian");
  for (auto _ : state) {
    double sum = 0.0;
    for (std::int64_t i = 0; i < n; ++i) sum += rng.gaussian();
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_PhiloxGaussian)->Arg(1 << 10)->Arg(1 << 16);

void BM_MeshDistanceBuild(benchmark::State& state) {
  const Mesh mesh = symgrasp::make_icosphere(kRadius, subdivisions_for(state.range(0)));
  if (static_cast<std::int64_t>(mesh.faces.size()) != state.range(0)) {
    state.SkipWithError("face count is not 20*4^s");
    return;
  }
  for (auto _ : state) {
    symgrasp::eval::MeshDistance distance(mesh);
    benchmark::DoNotOptimize(distance);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));  // faces per second
}
BENCHMARK(BM_MeshDistanceBuild)
    ->ArgName("faces")
    ->Arg(1280)
    ->Arg(5120)
    ->Arg(20480)
    ->Arg(81920)
    ->Unit(benchmark::kMillisecond);

void BM_MeshDistanceQuery(benchmark::State& state) {
  const symgrasp::eval::MeshDistance distance(icosphere_20480());
  const auto points = near_surface_points(static_cast<std::size_t>(state.range(0)), "query");
  for (auto _ : state) {
    double sum = 0.0;
    for (const Vec3& p : points) sum += distance.distance(p);  // single-threaded
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_MeshDistanceQuery)
    ->ArgName("points")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);

void BM_MeshDistanceQueryParallel(benchmark::State& state) {
  const symgrasp::eval::MeshDistance distance(icosphere_20480());
  const auto points = near_surface_points(static_cast<std::size_t>(state.range(0)), "query");
  for (auto _ : state) {
    auto d = distance.distances(points);  // TBB over all cores
    benchmark::DoNotOptimize(d.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_MeshDistanceQueryParallel)
    ->ArgName("points")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();  // CPU time of the calling thread alone would flatter the parallel loop

void BM_CompareToMesh(benchmark::State& state) {
  const Mesh& truth = icosphere_20480();
  const auto completed = near_surface_points(static_cast<std::size_t>(state.range(0)), "completed");
  for (auto _ : state) {
    RandomStream rng = stream("ground_truth_samples");
    auto metrics = symgrasp::eval::compare_to_mesh(completed, truth, rng);
    benchmark::DoNotOptimize(metrics.chamfer_l1);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_CompareToMesh)
    ->ArgName("points")
    ->Arg(2000)
    ->Arg(20000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
