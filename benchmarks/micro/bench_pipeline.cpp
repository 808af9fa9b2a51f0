// bench_pipeline: the whole view -> completion chain as bench run and bench complete run it, on the
// five Table I stand-ins (apple, milk carton, jam jar, raisins box, creamer bottle) at P3: a
// simulated Kinect frame (ray casting and sensor effects), its perception (table, clusters,
// normals), and the completion of the object's View by each method with the pipeline's defaults
// and the perceived table. Each stage its own benchmark, so each prints its own time.
// docs/BUILDING.md, pitfall 9: compare runs only.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "io/io.hpp"
#include "perception/neighbours.hpp"
#include "perception/perception.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/sim.hpp"

using namespace symgrasp;

namespace {

const char* const kObjects[] = {"apple", "milk_carton", "jam_jar", "raisins_box", "creamer_bottle"};

/// One object's frame and its perceived View, made once.
struct Stage {
  sim::Scene scene;
  sim::SensorFrame frame;
  View view;
};

const Stage& stage(int object) {
  static std::map<int, Stage> cache;
  const auto it = cache.find(object);
  if (it != cache.end()) return it->second;
  Stage s;
  for (const io::ObjectSpec& spec :
       io::load_household_dataset(std::filesystem::path(SYMGRASP_SOURCE_DIR) / "datasets" / "household.yaml"))
    if (spec.name == kObjects[object]) s.scene.add(spec.name, io::build_procedural_mesh(spec), table_location("P3"));
  if (s.scene.objects.empty()) throw std::runtime_error(std::string("no household object ") + kObjects[object]);
  const sim::RayCaster caster(s.scene);
  const sim::KinectCamera camera;
  s.frame = sim::simulate_frame(caster, camera, sim::SensorOptions{}, RandomStream(StreamKey{1, "bench", kObjects[object], "P3", 0, "sensor"}));
  const perception::Perception seen =
      perception::perceive(s.frame.depth, camera.intrinsics, camera.world_T_camera, perception::PerceptionOptions{});
  if (seen.objects.empty()) throw std::runtime_error(std::string("perception found nothing: ") + kObjects[object]);
  s.view = seen.objects.front().view;
  return cache.emplace(object, std::move(s)).first->second;
}

void BM_Simulate(benchmark::State& state) {
  const Stage& s = stage(int(state.range(0)));
  const sim::RayCaster caster(s.scene);
  const sim::KinectCamera camera;
  for (auto _ : state) {
    const sim::SensorFrame f =
        sim::simulate_frame(caster, camera, sim::SensorOptions{}, RandomStream(StreamKey{1, "bench", "", "P3", 0, "sensor"}));
    benchmark::DoNotOptimize(f.valid_pixels);
  }
  state.SetLabel(kObjects[state.range(0)]);
}

void BM_Perceive(benchmark::State& state) {
  const Stage& s = stage(int(state.range(0)));
  const sim::KinectCamera camera;
  for (auto _ : state) {
    const perception::Perception p =
        perception::perceive(s.frame.depth, camera.intrinsics, camera.world_T_camera, perception::PerceptionOptions{});
    benchmark::DoNotOptimize(p.objects.size());
  }
  state.SetLabel(kObjects[state.range(0)]);
  state.counters["points"] = double(s.view.cloud.size());
}

// perceive's steps one by one (the same calls perceive makes), each step's time a counter (ms,
// the last iteration's): back-projection, the table's RANSAC and refit, the points above it, the
// Euclidean clusters through the image, the choice of k and the normals of the object's cluster
// (neighbours through the image).
void BM_PerceiveSteps(benchmark::State& state) {
  const Stage& s = stage(int(state.range(0)));
  const sim::KinectCamera camera;
  const perception::PerceptionOptions o;
  const Vec3 eye = camera.world_T_camera.translation();
  double ms[6] = {0, 0, 0, 0, 0, 0};
  for (auto _ : state) {
    Stopwatch clock;
    std::vector<int> pixel;
    const Cloud all = perception::back_project(s.frame.depth, camera.intrinsics, camera.world_T_camera, o.min_depth, o.max_depth, &pixel);
    ms[0] = clock.elapsed_ms();
    clock.restart();
    perception::TableFit table = perception::fit_table_plane(all.points, o);
    ms[1] = clock.elapsed_ms();
    clock.restart();
    if (table.plane.signed_distance(eye) < 0) table.plane.normal = -table.plane.normal, table.plane.offset = -table.plane.offset;
    std::vector<Vec3> above;
    std::vector<int> above_pixel;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const double h = table.plane.signed_distance(all.points[i]);
      if (h >= o.object_min_height && h <= o.object_max_height) above.push_back(all.points[i]), above_pixel.push_back(pixel[i]);
    }
    ms[2] = clock.elapsed_ms();
    clock.restart();
    const auto clusters = perception::organized_euclidean_clusters(above, above_pixel, camera.intrinsics, camera.world_T_camera,
                                                                   o.cluster_tolerance, o.cluster_min_points, o.cluster_max_points);
    ms[3] = clock.elapsed_ms();
    std::vector<Vec3> object;
    std::vector<int> object_pixel;
    if (!clusters.empty())
      for (int i : clusters.front()) object.push_back(above[std::size_t(i)]), object_pixel.push_back(above_pixel[std::size_t(i)]);
    clock.restart();
    const auto neighbours = perception::detail::pixel_neighbours(object, object_pixel, camera.intrinsics, camera.world_T_camera);
    const int k = perception::detail::choose_neighbours(object, *neighbours);
    ms[4] = clock.elapsed_ms();
    clock.restart();
    const Cloud normals = perception::detail::pca_normals(object, eye, k, *neighbours);
    ms[5] = clock.elapsed_ms();
    benchmark::DoNotOptimize(normals.normals.size());
    state.counters["above_points"] = double(above.size());
    state.counters["k"] = k;
  }
  const char* names[6] = {"back_project_ms", "table_ms", "above_ms", "clusters_ms", "choose_k_ms", "normals_ms"};
  for (int i = 0; i < 6; ++i) state.counters[names[i]] = ms[i];
  state.SetLabel(kObjects[state.range(0)]);
}

// The same with a fixed k = 20: what choosing the normals' neighbourhood from the cloud costs.
void BM_PerceiveFixedK(benchmark::State& state) {
  const Stage& s = stage(int(state.range(0)));
  const sim::KinectCamera camera;
  perception::PerceptionOptions o;
  o.normal_neighbours = 20;
  for (auto _ : state) {
    const perception::Perception p = perception::perceive(s.frame.depth, camera.intrinsics, camera.world_T_camera, o);
    benchmark::DoNotOptimize(p.objects.size());
  }
  state.SetLabel(kObjects[state.range(0)]);
}

void BM_Complete(benchmark::State& state, pipeline::Method method) {
  const Stage& s = stage(int(state.range(0)));
  pipeline::CompletionSpec spec;
  spec.method = method;
  std::string status;
  pipeline::CompletionTimes times;
  for (auto _ : state) {
    const pipeline::Completion c = pipeline::complete(s.view, s.view.table, spec);
    status = pipeline::StatusToString(c.status);
    times = c.times;
    if (std::getenv("BENCH_PIPELINE_FIT_LOG") && c.superquadric) std::fprintf(stderr, "%s\n", c.superquadric->message.c_str());
    benchmark::DoNotOptimize(c.completed.points.size());
  }
  // The last iteration's stages (ms): what the total is made of.
  state.counters["symmetry_ms"] = times.symmetry_ms;
  state.counters["fit_ms"] = times.fit_ms + times.analysis_ms;
  state.counters["mesh_ms"] = times.mesh_ms;
  state.counters["other_ms"] = times.total_ms - times.symmetry_ms - times.fit_ms - times.analysis_ms - times.mesh_ms;
  state.SetLabel(std::string(kObjects[state.range(0)]) + ", " + status);
  state.counters["points"] = double(s.view.cloud.size());
}

// A view to its completion as bench complete --scene runs it: perception of the frame, then the
// method on the object's View with the perceived table.
void BM_ViewToCompletion(benchmark::State& state, pipeline::Method method) {
  const Stage& s = stage(int(state.range(0)));
  const sim::KinectCamera camera;
  pipeline::CompletionSpec spec;
  spec.method = method;
  std::string status;
  for (auto _ : state) {
    const perception::Perception p =
        perception::perceive(s.frame.depth, camera.intrinsics, camera.world_T_camera, perception::PerceptionOptions{});
    const View& view = p.objects.front().view;
    const pipeline::Completion c = pipeline::complete(view, view.table, spec);
    status = pipeline::StatusToString(c.status);
    benchmark::DoNotOptimize(c.completed.points.size());
  }
  state.SetLabel(std::string(kObjects[state.range(0)]) + ", " + status);
}

// ---------------------------------------------------------------------------------------------
// The mirrored superquadric (symmetry search + fit) against the view's size, on the shared meshes'
// Table I stand-ins (apple, milk carton, soup can for the jam jar, pudding box for the raisins,
// bottle for the creamer; $SYMGRASP_MESHES or ../shared/meshes) at P1-P5, the perceived table
// known: each view thinned evenly to exactly N points (views with fewer are left out and
// counted). A Kinect at 2x resolution (1280 x 960, f = 1050 px) gives views of up to about 20k
// points; every iteration completes every view, and the counters carry the per-view median.
struct MeshView {
  std::string name;
  View view;
};

const std::vector<MeshView>& mesh_views() {
  static const std::vector<MeshView> views = [] {
    std::vector<MeshView> out;
    const io::DatasetPaths paths = io::DatasetPaths::defaults();
    if (!std::filesystem::exists(paths.ycb_folder / "MANIFEST.yaml")) return out;
    sim::KinectCamera camera;
    camera.intrinsics.width = 1280, camera.intrinsics.height = 960;
    camera.intrinsics.fx = camera.intrinsics.fy = 1050, camera.intrinsics.cx = 640, camera.intrinsics.cy = 480;
    for (io::ObjectSpec spec : io::load_ycb_dataset(paths.ycb_folder)) {
      if (spec.name != "013_apple" && spec.name != "robosuite_milk" && spec.name != "005_tomato_soup_can" &&
          spec.name != "008_pudding_box" && spec.name != "robosuite_bottle")
        continue;
      const Mesh mesh = io::load_object_mesh(spec, std::filesystem::temp_directory_path() / "symgrasp_bench_meshes").mesh;
      for (const char* placement : {"P1", "P2", "P3", "P4", "P5"}) {
        sim::Scene scene;
        scene.add(spec.name, mesh, table_location(placement));
        const sim::RayCaster caster(scene);
        const sim::SensorFrame frame =
            sim::simulate_frame(caster, camera, sim::SensorOptions{}, RandomStream(StreamKey{1, "bench", spec.name, placement, 0, "sensor"}));
        const perception::Perception seen =
            perception::perceive(frame.depth, camera.intrinsics, camera.world_T_camera, perception::PerceptionOptions{});
        if (!seen.objects.empty()) out.push_back({spec.name + "@" + placement, seen.objects.front().view});
      }
    }
    return out;
  }();
  return views;
}

/// `view` thinned evenly (in its order) to `n` points.
View thinned(const View& view, std::size_t n) {
  View out = view;
  out.cloud.points.clear();
  out.cloud.normals.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = i * view.cloud.size() / n;
    out.cloud.points.push_back(view.cloud.points[k]);
    out.cloud.normals.push_back(view.cloud.normals[k]);
  }
  return out;
}

void BM_MirroredSuperquadricOnMeshes(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0));
  if (mesh_views().empty()) {
    state.SkipWithError("no shared meshes: set SYMGRASP_MESHES to the folder with MANIFEST.yaml");
    return;
  }
  std::vector<View> views;
  for (const MeshView& m : mesh_views())
    if (m.view.cloud.size() >= n) views.push_back(thinned(m.view, n));
  if (views.empty()) {
    state.SkipWithError("no view has that many points");
    return;
  }
  pipeline::CompletionSpec spec;
  spec.method = pipeline::Method::kSuperquadricSymmetry;
  std::vector<double> fit_ms, total_ms;
  for (auto _ : state) {
    for (const View& v : views) {
      const pipeline::Completion c = pipeline::complete(v, v.table, spec);
      fit_ms.push_back(c.times.symmetry_ms + c.times.fit_ms);
      total_ms.push_back(c.times.total_ms);
      benchmark::DoNotOptimize(c.completed.points.size());
    }
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  state.counters["views"] = double(views.size());
  state.counters["views_all"] = double(mesh_views().size());
  state.counters["points"] = double(n);
  state.counters["symmetry_fit_median_ms"] = median(fit_ms);
  state.counters["completion_median_ms"] = median(total_ms);
}

}  // namespace

// Each stage three times: the aggregates (mean, median, spread) are what is printed.
#define SYMGRASP_STAGE ->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Repetitions(3)->ReportAggregatesOnly(true)
BENCHMARK(BM_Simulate) SYMGRASP_STAGE;
BENCHMARK(BM_Perceive) SYMGRASP_STAGE;
BENCHMARK(BM_PerceiveSteps) SYMGRASP_STAGE;
BENCHMARK(BM_PerceiveFixedK) SYMGRASP_STAGE;
BENCHMARK_CAPTURE(BM_Complete, superquadric_symmetry, pipeline::Method::kSuperquadricSymmetry) SYMGRASP_STAGE;
BENCHMARK_CAPTURE(BM_Complete, superquadric, pipeline::Method::kSuperquadric) SYMGRASP_STAGE;
BENCHMARK_CAPTURE(BM_Complete, extrusion, pipeline::Method::kExtrusion) SYMGRASP_STAGE;
BENCHMARK_CAPTURE(BM_ViewToCompletion, superquadric_symmetry, pipeline::Method::kSuperquadricSymmetry) SYMGRASP_STAGE;
BENCHMARK_CAPTURE(BM_ViewToCompletion, extrusion, pipeline::Method::kExtrusion) SYMGRASP_STAGE;
BENCHMARK(BM_MirroredSuperquadricOnMeshes)->Arg(1000)->Arg(3000)->Arg(8000)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
