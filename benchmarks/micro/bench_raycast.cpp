// bench_raycast: rays per second of the project's ray caster (sim::RayCaster::render) against a
// plain rtcIntersect16 loop over the same scene, single- and two-threaded, and the time of a full
// simulated frame (ray cast, projector shadow, noise, edges, holes).
//   bench_raycast [--mesh PATH] [benchmark flags]     default mesh: a procedural soda can
// The object stands on the table at C3, the camera 0.8 m from it, looking down 45°.
// docs/BUILDING.md, pitfall 9: Debian's libbenchmark reports itself as a DEBUG build; compare figures
// between runs only.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <malloc.h>

#include <cstring>
#include <iostream>

#include "io/io.hpp"
#include "sim/sim.hpp"

using namespace symgrasp;

namespace {

std::string g_mesh_path;

sim::Scene make_scene() {
  Mesh object;
  if (g_mesh_path.empty()) {
    object = make_revolved_profile({{0, 0}, {0.033, 0}, {0.033, 0.12}, {0, 0.12}}, 96);
  } else {
    object = io::load_mesh(g_mesh_path, {}).mesh;
  }
  sim::Scene scene;
  scene.add("object", object, table_location("C3"));
  return scene;
}

sim::KinectCamera make_camera() {
  sim::KinectCamera cam;
  const Vec3 target(0.35, 0.0, 0.06);
  cam.world_T_camera = look_at(target + 0.8 * Vec3(-std::sqrt(0.5), 0.0, std::sqrt(0.5)), target);
  return cam;
}

// The reference: Embree alone, one coherent 4 × 4 packet per tile, nothing else per ray.
struct PlainEmbree {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene scene = rtcNewScene(device);
  explicit PlainEmbree(const sim::Scene& s) {
    auto add = [&](const Mesh& m) {
      RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, m.vertices.size()));
      auto* f = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, m.faces.size()));
      for (std::size_t i = 0; i < m.vertices.size(); ++i)
        for (int k = 0; k < 3; ++k) v[3 * i + k] = float(m.vertices[i][k]);
      for (std::size_t i = 0; i < m.faces.size(); ++i)
        for (int k = 0; k < 3; ++k) f[3 * i + k] = unsigned(m.faces[i][k]);
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene, g);
      rtcReleaseGeometry(g);
    };
    add(s.table.mesh());
    for (const auto& o : s.objects) add(transformed(o.mesh, o.world_T_object));
    rtcCommitScene(scene);
  }
  ~PlainEmbree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  std::size_t frame(const Intrinsics& K, const Pose& T) const {
    const Eigen::Matrix3f R = T.linear().cast<float>();
    const Eigen::Vector3f o = T.translation().cast<float>();
    std::atomic<std::size_t> hits{0};
    tbb::parallel_for(0, (K.height + 3) / 4, [&](int ty) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      alignas(64) RTCRayHit16 rh;
      alignas(64) int valid[16];
      std::size_t local = 0;
      for (int tx = 0; tx < (K.width + 3) / 4; ++tx) {
        for (int i = 0; i < 16; ++i) {
          const int u = tx * 4 + (i & 3), v = ty * 4 + (i >> 2);
          valid[i] = (u < K.width && v < K.height) ? -1 : 0;
          const Eigen::Vector3f d = R * Eigen::Vector3f(float((u - K.cx) / K.fx), float((v - K.cy) / K.fy), 1.0f);
          rh.ray.org_x[i] = o.x(), rh.ray.org_y[i] = o.y(), rh.ray.org_z[i] = o.z();
          rh.ray.dir_x[i] = d.x(), rh.ray.dir_y[i] = d.y(), rh.ray.dir_z[i] = d.z();
          rh.ray.tnear[i] = 0.0f, rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
          rh.ray.time[i] = 0.0f, rh.ray.mask[i] = 0xFFFFFFFFu, rh.ray.id[i] = unsigned(i), rh.ray.flags[i] = 0;
          rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene, &ctx, &rh);
        for (int i = 0; i < 16; ++i) local += valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
      }
      hits += local;
    });
    return hits;
  }
};

void BM_PlainIntersect16(benchmark::State& state) {
  const sim::Scene scene = make_scene();
  const PlainEmbree plain(scene);
  const sim::KinectCamera cam = make_camera();
  tbb::task_arena arena(int(state.range(0)));
  for (auto _ : state) arena.execute([&] { benchmark::DoNotOptimize(plain.frame(cam.intrinsics, cam.world_T_camera)); });
  state.SetItemsProcessed(state.iterations() * cam.intrinsics.width * cam.intrinsics.height);
  state.counters["threads"] = double(state.range(0));
}

void BM_RayCasterRender(benchmark::State& state) {
  const sim::Scene scene = make_scene();
  const sim::RayCaster caster(scene);
  const sim::KinectCamera cam = make_camera();
  tbb::task_arena arena(int(state.range(0)));
  for (auto _ : state) arena.execute([&] { benchmark::DoNotOptimize(caster.render(cam.intrinsics, cam.world_T_camera)); });
  state.SetItemsProcessed(state.iterations() * cam.intrinsics.width * cam.intrinsics.height);
  state.counters["threads"] = double(state.range(0));
}

void BM_SimulateFrame(benchmark::State& state) {
  const sim::Scene scene = make_scene();
  const sim::RayCaster caster(scene);
  const sim::KinectCamera cam = make_camera();
  const sim::SensorOptions options;
  const RandomStream rng(StreamKey{1, "bench", "object", "C3", 0, "sensor"});
  tbb::task_arena arena(int(state.range(0)));
  for (auto _ : state) arena.execute([&] { benchmark::DoNotOptimize(sim::simulate_frame(caster, cam, options, rng)); });
  state.counters["threads"] = double(state.range(0));
}

}  // namespace

BENCHMARK(BM_PlainIntersect16)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RayCasterRender)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateFrame)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  // As in bench: keep freed frame buffers in the heap instead of returning them to the kernel
  // (fresh pages fault on every frame; measured ~40 % of a frame's time on this VM).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  benchmark::Initialize(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--mesh") == 0 && i + 1 < argc) g_mesh_path = argv[++i];
    else if (std::strncmp(argv[i], "--mesh=", 7) == 0) g_mesh_path = argv[i] + 7;
    else {
      std::cerr << "bench_raycast: unknown argument " << argv[i] << " (use --mesh PATH)\n";
      return 2;
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
