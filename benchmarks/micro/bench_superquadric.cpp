// bench_superquadric: superquadric fit time against the number of points (1k, 5k, 20k), on the
// observed front of a box-like shape (plain) and on the same points with their mirror images
// (mirrored: twice the points, the paper's symmetry input), plus the mirror-plane search alone on a
// simulated view. docs/BUILDING.md, pitfall 9: Debian's libbenchmark reports a DEBUG build; compare runs
// only.
#include <benchmark/benchmark.h>

#include <cmath>

#include "completion/superquadric/superquadric.hpp"
#include "core/core.hpp"

using namespace symgrasp;

namespace {

// Front-facing samples of a cereal-box superquadric (100 x 35 x 150 mm half-axes, e = 0.15) seen
// from 0.8 m at 30° elevation and 35° azimuth, with 1 mm Gaussian noise; and their mirror images
// in the box's true mid-plane.
struct Input {
  std::vector<Vec3> plain, mirrored;
  double size_max = 0;
};

Input make_input(std::size_t n) {
  completion::Superquadric sq;
  sq.size = Vec3(0.100, 0.035, 0.150);
  sq.e1 = sq.e2 = 0.15;
  sq.world_T_sq = Pose::Identity();
  sq.world_T_sq.translation() = Vec3(0.35, 0.0, 0.150);
  const double el = 30 * M_PI / 180, az = 35 * M_PI / 180;
  const Vec3 eye = sq.world_T_sq.translation() + 0.8 * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  RandomStream rng(StreamKey{1, "bench", "box", "-", 0, "noise"});
  const Cloud all = completion::sample_superquadric(sq, 3 * n);
  Input in;
  for (std::size_t i = 0; i < all.size() && in.plain.size() < n; ++i)
    if (all.normals[i].dot(eye - all.points[i]) > 0)
      in.plain.push_back(all.points[i] + 0.001 * Vec3(rng.gaussian(), rng.gaussian(), rng.gaussian()));
  // Mirror in the plane through the centre, normal along the box's y axis (the hidden depth).
  const Vec3 c = sq.world_T_sq.translation();
  in.mirrored = in.plain;
  for (const Vec3& p : in.plain) in.mirrored.push_back(Vec3(p.x(), 2 * c.y() - p.y(), p.z()));
  in.size_max = 1.5 * bounding_box(in.plain).extents().maxCoeff();
  return in;
}

void fit(benchmark::State& state, bool mirrored) {
  const Input in = make_input(std::size_t(state.range(0)));
  completion::SuperquadricOptions o;
  o.size_max = in.size_max;
  const std::vector<Vec3>& points = mirrored ? in.mirrored : in.plain;
  int iterations = 0;
  for (auto _ : state) {
    const auto f = completion::fit_superquadric(points, o);
    iterations = f.iterations;
    benchmark::DoNotOptimize(f.cost);
  }
  state.counters["points"] = double(points.size());
  state.counters["lm_iterations"] = iterations;
}

void BM_FitPlain(benchmark::State& state) { fit(state, false); }
void BM_FitMirrored(benchmark::State& state) { fit(state, true); }

}  // namespace

BENCHMARK(BM_FitPlain)->Arg(1000)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitMirrored)->Arg(1000)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
