// bench_extrusion: rotational extrusion analysis (hypotheses, RANSAC axis, hill climbing,
// revolve) against the number of points (1k, 5k, 20k), and one evaluation of the grid energy
// (eq. 3) against one of the exact Parzen kernel density, on the paper's 30 % cut of a soda can
// with Kinect-like noise. BUILD-NOTES pitfall 9: compare runs only.
#include <benchmark/benchmark.h>

#include "completion/extrusion/extrusion.hpp"
#include "perception/perception.hpp"
#include "sim/sim.hpp"

using namespace symgrasp;

namespace {

Cloud cut_of_can(std::size_t points) {
  const Mesh can = make_revolved_profile({{0, 0}, {0.026, 0}, {0.033, 0.012}, {0.033, 0.105}, {0.027, 0.1215}, {0, 0.1215}}, 96);
  sim::CutOptions o;
  o.output_points = points;
  o.samples = std::max<std::size_t>(60000, 4 * points);
  o.elevation_min_deg = o.elevation_max_deg = 20.0;
  sim::SensorOptions s;
  RandomStream rng(StreamKey{1, "bench", "soda_can", "-", 0, "cut"});
  const sim::CutView cut = sim::cut_view(can, o, s.noise, s, sim::KinectCamera{}, rng);
  return perception::estimate_normals(cut.cloud.points, cut.viewpoint, 20);
}

void BM_RotationalAnalysis(benchmark::State& state) {
  const Cloud cloud = cut_of_can(std::size_t(state.range(0)));
  const completion::RotationalOptions options;
  for (auto _ : state) {
    RandomStream rng(StreamKey{1, "bench", "soda_can", "-", 0, "extrusion"});
    benchmark::DoNotOptimize(completion::fit_rotational(cloud, options, rng).energy);
  }
  state.counters["points"] = double(cloud.size());
}

void BM_GridEnergy(benchmark::State& state) {
  const Cloud cloud = cut_of_can(4000);
  const Line axis{Vec3::Zero(), Vec3::UnitZ()};
  const completion::EnergyGrid grid = completion::make_energy_grid(cloud.points, axis, 30);
  for (auto _ : state) benchmark::DoNotOptimize(completion::rotational_energy(cloud.points, axis, grid));
}

void BM_KdeEnergy(benchmark::State& state) {
  const Cloud cloud = cut_of_can(4000);
  const Line axis{Vec3::Zero(), Vec3::UnitZ()};
  for (auto _ : state) benchmark::DoNotOptimize(completion::rotational_kde_energy(cloud.points, axis, 0.002));
}

}  // namespace

BENCHMARK(BM_RotationalAnalysis)->Arg(1000)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridEnergy)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KdeEnergy)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
