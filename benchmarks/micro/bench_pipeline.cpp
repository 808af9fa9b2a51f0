// bench_pipeline: the whole view -> completion chain as bench run and bench complete run it, on the
// five Table I stand-ins (apple, milk carton, jam jar, raisins box, creamer bottle) at P3: a
// simulated Kinect frame (ray casting and sensor effects), its perception (table, clusters,
// normals), and the completion of the object's View by each method with the pipeline's defaults
// and the perceived table. Each stage its own benchmark, so each prints its own time.
// docs/BUILDING.md, pitfall 9: compare runs only.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <stdexcept>

#include "io/io.hpp"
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
  for (auto _ : state) {
    const pipeline::Completion c = pipeline::complete(s.view, s.view.table, spec);
    status = pipeline::StatusToString(c.status);
    benchmark::DoNotOptimize(c.completed.points.size());
  }
  state.SetLabel(std::string(kObjects[state.range(0)]) + ", " + status);
  state.counters["points"] = double(s.view.cloud.size());
}

}  // namespace

BENCHMARK(BM_Simulate)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Perceive)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerceiveFixedK)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Complete, superquadric_symmetry, pipeline::Method::kSuperquadricSymmetry)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Complete, superquadric, pipeline::Method::kSuperquadric)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Complete, extrusion, pipeline::Method::kExtrusion)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
