// bench_extrusion: rotational extrusion analysis (hypotheses, RANSAC axis, hill climbing,
// revolve) against the number of points (1k, 5k, 20k), and one evaluation of the grid energy
// (eq. 3) against one of the exact Parzen kernel density, the analysis with a known table, on the paper's 30 % cut of a soda can
// with Kinect-like noise. docs/BUILDING.md, pitfall 9: compare runs only.
#include <benchmark/benchmark.h>

#include "completion/extrusion/extrusion.hpp"
#include "perception/perception.hpp"
#include "sim/sim.hpp"

using namespace symgrasp;

namespace {

Mesh soda_can() {
  return make_revolved_profile({{0, 0}, {0.026, 0}, {0.033, 0.012}, {0.033, 0.105}, {0.027, 0.1215}, {0, 0.1215}}, 96);
}

/// An apple-sized sphere (37.5 mm) resting on z = 0: the table-normal start runs and wins.
Mesh apple() {
  Mesh m = make_icosphere(0.0375, 5);
  for (Vec3& v : m.vertices) v.z() += 0.0375;
  return m;
}

Cloud cut_of(const Mesh& can, std::size_t points, int normal_neighbours = 20) {
  sim::CutOptions o;
  o.output_points = points;
  o.samples = std::max<std::size_t>(60000, 4 * points);
  o.elevation_min_deg = o.elevation_max_deg = 20.0;
  sim::SensorOptions s;
  RandomStream rng(StreamKey{1, "bench", "soda_can", "-", 0, "cut"});
  const sim::CutView cut = sim::cut_view(can, o, s.noise, s, sim::KinectCamera{}, rng);
  return perception::estimate_normals(cut.cloud.points, cut.viewpoint, normal_neighbours);
}

Cloud cut_of_can(std::size_t points) { return cut_of(soda_can(), points); }

void BM_RotationalAnalysis(benchmark::State& state) {
  const Cloud cloud = cut_of_can(std::size_t(state.range(0)));
  const completion::RotationalOptions options;
  for (auto _ : state) {
    RandomStream rng(StreamKey{1, "bench", "soda_can", "-", 0, "extrusion"});
    benchmark::DoNotOptimize(completion::fit_rotational(cloud, options, rng).energy);
  }
  state.counters["points"] = double(cloud.size());
}

// With k = 120 normals (the accuracy configs' fixed k before normals were chosen from the cloud,
// which gives about 100 on these cuts) and the table known (z = 0), so the walls
// continue to it and the table-normal start runs where the RANSAC axis is not upright already
// (arg 0: the can, start skipped; arg 1: the sphere, start refined and kept).
void BM_RotationalAnalysisWithTable(benchmark::State& state) {
  const Cloud cloud = cut_of(state.range(0) == 0 ? soda_can() : apple(), 4000, 120);
  completion::RotationalOptions options;
  options.table = Plane{Vec3::UnitZ(), 0.0};
  std::string start;
  for (auto _ : state) {
    RandomStream rng(StreamKey{1, "bench", "soda_can", "-", 0, "extrusion"});
    const completion::RotationalFit fit = completion::fit_rotational(cloud, options, rng);
    start = fit.start;
    benchmark::DoNotOptimize(fit.energy);
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "can" : "sphere") + ", start " + start);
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
BENCHMARK(BM_RotationalAnalysisWithTable)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridEnergy)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KdeEnergy)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
