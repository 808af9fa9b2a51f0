// Micro-benchmarks of symgrasp::report on OSMesa/llvmpipe: one 1024 × 768 figure (a ~50k-triangle
// mesh, 5k points, a table and gripper-like boxes, then read()), with and without 4× MSAA;
// read() + write_png of that figure; and creating a Renderer (context + shader compilation).
// Wall-clock time (UseRealTime): llvmpipe rasterises on its own threads.
// BUILD-NOTES pitfall 9: Debian's libbenchmark reports itself as a DEBUG build; compare figures
// between runs on the same machine only.
//
//   bench_report [--benchmark_filter=REGEX] [--benchmark_min_time=SECONDS]
#include "core/core.hpp"
#include "report/report.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <vector>

namespace {

using namespace symgrasp;
using report::Colour;

/// A bottle-like solid of revolution at C3: 101 profile points × 250 segments = 50,000 faces.
const Mesh& bottle() {
  static const Mesh mesh = [] {
    std::vector<Vec2> profile{{0.0, 0.0}};
    for (int i = 0; i <= 99; ++i) {
      const double z = 0.2 * i / 99.0;
      double r = 0.035 + 0.008 * std::sin(30.0 * z);
      if (z > 0.14) {  // taper to a 12 mm neck
        const double t = (z - 0.14) / 0.06;
        r = (1.0 - t) * r + t * 0.012;
      }
      profile.emplace_back(r, z);
    }
    profile.emplace_back(0.0, 0.2);
    Pose T = Pose::Identity();
    T.translation() = Vec3(0.35, 0.0, 0.0);
    return transformed(make_revolved_profile(profile, 250), T);
  }();
  return mesh;
}

/// 5000 points on a sphere of 6 cm around B4, with outward normals (a "completed" cloud).
const Cloud& cloud() {
  static const Cloud c = [] {
    StreamKey key;
    key.seed = 2015;
    key.experiment = "bench_report";
    key.stage = "points";
    RandomStream rng(key);
    Cloud out;
    for (int i = 0; i < 5000; ++i) {
      const Vec3 n = rng.unit_vector();
      out.points.push_back(Vec3(0.25, -0.10, 0.06) + 0.06 * n);
      out.normals.push_back(n);
    }
    return out;
  }();
  return c;
}

void draw_figure(report::Renderer& r) {
  r.clear();
  r.draw_table(0.0, 0.6, -0.35, 0.35, Colour{0.85f, 0.8f, 0.72f});
  r.draw_mesh(bottle(), Colour{0.3f, 0.5f, 0.85f});
  r.draw_points(cloud(), {Colour{0.9f, 0.3f, 0.2f}}, 3.0f);
  // A parallel-jaw gripper glyph above C4: palm and two fingers.
  Pose palm = Pose::Identity();
  palm.translation() = Vec3(0.35, -0.10, 0.20);
  r.draw_box(palm, Vec3(0.01, 0.05, 0.01), Colour{0.3f, 0.3f, 0.3f});
  for (double y : {-0.04, 0.04}) {
    Pose finger = Pose::Identity();
    finger.translation() = Vec3(0.35, -0.10 + y, 0.16);
    r.draw_box(finger, Vec3(0.008, 0.005, 0.03), Colour{0.3f, 0.3f, 0.3f});
  }
  r.draw_lines({{Vec3(0.35, -0.10, 0.3), Vec3(0.35, -0.10, 0.21)}}, Colour{0.1f, 0.6f, 0.1f}, 3.0f);
}

report::RenderCamera figure_camera() {
  return report::RenderCamera::looking_at(Vec3(-0.15, 0.0, 0.75), Vec3(0.32, -0.05, 0.05), 1024, 768, 40.0);
}

void BM_Figure1024x768(benchmark::State& state) {
  report::Renderer r(1024, 768, int(state.range(0)));
  r.set_camera(figure_camera());
  for (auto _ : state) {
    draw_figure(r);
    benchmark::DoNotOptimize(r.read());
  }
  state.counters["faces"] = double(bottle().faces.size());
  state.counters["points"] = double(cloud().size());
}
BENCHMARK(BM_Figure1024x768)->ArgName("samples")->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadAndWritePng(benchmark::State& state) {
  report::Renderer r(1024, 768);
  r.set_camera(figure_camera());
  draw_figure(r);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "symgrasp_bench_report.png";
  for (auto _ : state) report::write_png(r.read(), path);
  std::filesystem::remove(path);
}
BENCHMARK(BM_ReadAndWritePng)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CreateRenderer(benchmark::State& state) {
  for (auto _ : state) {
    report::Renderer r(1024, 768);
    benchmark::DoNotOptimize(r.width());
  }
}
BENCHMARK(BM_CreateRenderer)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
