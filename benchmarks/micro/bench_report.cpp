// Micro-benchmarks of symgrasp::report on OSMesa/llvmpipe: one 1024 × 768 figure (a ~50k-triangle
// mesh, 5k points, a table and gripper-like boxes, then read()), with and without 4× MSAA;
// read() + write_png of that figure; creating a Renderer (context + shader compilation); and the
// OpenCV charts at their default 1024 × 576: a grouped bar chart (14 groups × 3 series with
// error bars and labels) and a box plot (14 groups × 2 series of 50 samples, reference line).
// Wall-clock time (UseRealTime): llvmpipe rasterises on its own threads.
// docs/BUILDING.md, pitfall 9: Debian's libbenchmark reports itself as a DEBUG build; compare figures
// between runs on the same machine only.
//
//   bench_report [--benchmark_filter=REGEX] [--benchmark_min_time=SECONDS]
#include "core/core.hpp"
#include "report/report.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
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

/// A Table II-like chart: 14 object × location groups, ours/plain/paper, Wilson-like intervals
/// and grasp-count labels on the first two series.
report::BarChart success_chart() {
  report::BarChart c;
  c.title = "Grasp success per object and location";
  c.y_label = "success rate (%)";
  c.series = {"ours symmetry", "ours plain", "paper symmetry"};
  c.values.resize(3);
  c.intervals.resize(3);
  c.labels.resize(3);
  for (int g = 0; g < 14; ++g) {
    c.groups.push_back("object_" + std::to_string(g) + " C3");
    for (int i = 0; i < 3; ++i) {
      const double v = 50.0 + 40.0 * std::sin(1.3 * i + g);
      c.values[i].push_back(v);
      c.intervals[i].push_back(i < 2 ? report::Interval{v - 12.0, std::min(100.0, v + 10.0)} : report::Interval{});
      c.labels[i].push_back(i < 2 ? std::to_string(int(v / 5.0)) + "/20" : "");
    }
  }
  c.y_min = 0.0;
  c.y_max = 100.0;
  return c;
}

/// Errors in mm: 14 objects × 2 methods × 50 samples, and the paper's 2 mm.
report::BoxPlot error_plot() {
  StreamKey key;
  key.seed = 2015;
  key.experiment = "bench_report";
  key.stage = "box";
  RandomStream rng(key);
  report::BoxPlot b;
  b.title = "Completion error per object";
  b.y_label = "error (mm)";
  b.series = {"symmetry", "plain"};
  b.values.resize(2);
  for (int g = 0; g < 14; ++g) {
    b.groups.push_back("object_" + std::to_string(g));
    for (int i = 0; i < 2; ++i) {
      std::vector<double> v;
      for (int k = 0; k < 50; ++k) v.push_back(std::abs(1.0 + 0.5 * i + 0.6 * rng.gaussian()));
      b.values[i].push_back(v);
    }
  }
  b.references = {{2.0, "paper: 2 mm"}};
  return b;
}

void BM_BarChart1024x576(benchmark::State& state) {
  const report::BarChart chart = success_chart();
  for (auto _ : state) benchmark::DoNotOptimize(report::bar_chart(chart));
  state.counters["bars"] = 14 * 3;
}
BENCHMARK(BM_BarChart1024x576)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BoxPlot1024x576(benchmark::State& state) {
  const report::BoxPlot plot = error_plot();
  for (auto _ : state) benchmark::DoNotOptimize(report::box_plot(plot));
  state.counters["boxes"] = 14 * 2;
}
BENCHMARK(BM_BoxPlot1024x576)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
