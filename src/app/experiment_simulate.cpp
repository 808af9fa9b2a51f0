// Experiment `simulate`: each object at each location (and trial) in front of the simulated
// Kinect, or cut by the paper's `view: cut` protocol; perception turns the frame into Views. It
// reports what the sensor returned and writes the depth images and the object's cloud.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "app/experiments.hpp"
#include "app/sim_config.hpp"
#include "eval/eval.hpp"
#include "pipeline/pipeline.hpp"

namespace symgrasp::app {
namespace {

using results::TrialRecord;

const std::vector<std::string> kColumns{
    "object", "location", "trial", "view", "valid_pixels", "object_pixels", "object_points", "clusters",
    "table_angle_deg", "table_offset_mm", "noise_std_mm", "noise_model_mm", "shadowed_pixels", "edge_pixels", "grazing_pixels",
    "hole_pixels", "area_fraction", "sim_ms", "perception_ms"};

struct SimulateSettings {
  std::string view;  // kinect | cut
  sim::KinectCamera camera;
  sim::SensorOptions sensor;
  sim::CutOptions cut;
  perception::PerceptionOptions perception;
  std::vector<ClutterSpec> clutter;
  bool figures = true, clouds = true;
  /// outputs.captures: a capture folder (captures/NAME_K.pcd in the camera frame, NAME_K.txt,
  /// truth.yaml, meshes/NAME.obj) like a real sensor's capture set.
  bool captures = false;
  double cut_bottom = 0.0;    ///< m removed above the perceived table, as a segmenter does
  double capture_voxel = 0.0; ///< m, voxel grid of the capture clouds (0: none)
};

/// A trial's random stream, keyed by experiment `simulate` whichever experiment simulates (the
/// captures experiment's captures.simulate): the same frames as `bench run` of simulate draws.
RandomStream simulation_stream(const ExperimentContext& ctx, const TrialSpec& t, const std::string& stage) {
  return RandomStream(StreamKey{ctx.seed(), "simulate", ctx.objects.at(t.object).spec.full_name(), t.location, t.trial, stage});
}

/// NAME_K's K: location index × trials + trial (unique per object in one run).
int capture_index(const ExperimentContext& ctx, const TrialSpec& t) {
  const auto it = std::find(ctx.locations.begin(), ctx.locations.end(), t.location);
  return int(it - ctx.locations.begin()) * ctx.trials + t.trial;
}

/// The object's view as a real capture set stores it: camera frame, the lowest `cut_bottom` above
/// the table removed, a voxel grid, the table plane with its normal away from the sensor.
void write_capture(ExperimentContext& ctx, const SimulateSettings& s, const TrialSpec& t, const View& view) {
  const Pose camera_T_world = s.camera.world_T_camera.inverse();
  std::vector<Vec3> kept;
  for (const Vec3& p : view.cloud.points)
    if (view.table.signed_distance(p) >= s.cut_bottom) kept.push_back(p);
  Cloud out;
  for (const Vec3& p : perception::voxel_downsample(kept, s.capture_voxel)) out.points.push_back(camera_T_world * p);
  const std::string stem = fmt::format("{}_{}", ctx.objects[t.object].spec.file_stem(), capture_index(ctx, t));
  io::write_cloud_pcd(out, ctx.out_dir() / "captures" / (stem + ".pcd"));
  // n_w·x_w + d = 0 with x_w = R x_c + t: (Rᵀ n_w)·x_c + (n_w·t + d) = 0; stored facing away, as real sets do.
  const Vec3 n = camera_T_world.linear() * view.table.normal;
  const double d = view.table.offset + view.table.normal.dot(s.camera.world_T_camera.translation());
  write_file_atomic((ctx.out_dir() / "captures" / (stem + ".txt")).string(),
                    fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}\n", -n.x(), -n.y(), -n.z(), -d));
}

/// truth.yaml (one entry per view: NAME_K) and meshes/NAME.obj of a capture folder.
void write_capture_truth(ExperimentContext& ctx, const SimulateSettings& s) {
  const fs::path folder = ctx.out_dir() / "captures";
  const Pose camera_T_world = s.camera.world_T_camera.inverse();
  std::string yaml = "# Ground truth of the simulated views: the mesh in its object frame (metres), its pose in the\n"
                     "# view's frame (the camera frame), row by row, and the object's category.\n";
  for (const auto& r : ctx.records) {
    if (r.status != "ok") continue;
    for (std::size_t o = 0; o < ctx.objects.size(); ++o) {
      if (ctx.objects[o].spec.full_name() != r.text("object")) continue;
      const TrialSpec t{o, r.text("location"), int(r.number("trial")), ""};
      const TableLocation loc = table_location(t.location);
      Pose world_T_object = Pose::Identity();
      world_T_object.translation() = Vec3(loc.xy.x(), loc.xy.y(), 0.0);
      world_T_object.linear() = Eigen::AngleAxisd(loc.yaw, Vec3::UnitZ()).toRotationMatrix();
      const Eigen::Matrix4d m = (camera_T_world * world_T_object).matrix();
      const std::string name = ctx.objects[o].spec.file_stem();
      yaml += fmt::format("{}_{}:\n  mesh: meshes/{}.obj\n  world_T_object: [", name, capture_index(ctx, t), name);
      for (int i = 0; i < 16; ++i) yaml += fmt::format("{}{:.17g}", i ? ", " : "", m(i / 4, i % 4));
      yaml += "]\n";
      yaml += fmt::format("  category: {}\n", ctx.objects[o].spec.truth.category);
      if (!fs::exists(folder / "meshes" / (name + ".obj"))) io::write_obj(ctx.objects[o].mesh.mesh, folder / "meshes" / (name + ".obj"));
    }
  }
  write_file_atomic((folder / "truth.yaml").string(), yaml);
  // sizes.yaml: each object's true size measured as the captures experiment measures completions.
  std::string sizes = "# True sizes (mm): the sorted extents of the footprint's minimum-area rectangle and the height.\n";
  for (const auto& o : ctx.objects) {
    const Vec3 d = pipeline::footprint_size(o.mesh.mesh.vertices, Plane{Vec3::UnitZ(), 0.0}) * 1e3;
    sizes += fmt::format("{}: [{:.2f}, {:.2f}, {:.2f}]\n", o.spec.file_stem(), d[0], d[1], d[2]);
  }
  write_file_atomic((folder / "sizes.yaml").string(), sizes);
}

TrialRecord kinect_trial(ExperimentContext& ctx, const SimulateSettings& s, const std::vector<LoadedObject>& clutter,
                         const TrialSpec& t) {
  const LoadedObject& target = ctx.objects[t.object];
  sim::Scene scene;
  scene.add(target.spec.full_name(), target.mesh.mesh, table_location(t.location));
  for (std::size_t i = 0; i < clutter.size(); ++i)
    scene.add(clutter[i].spec.full_name(), clutter[i].mesh.mesh, s.clutter[i].location, true);
  const int target_id = 1;  // Scene::objects[0] + 1

  Stopwatch sim_clock;
  const sim::RayCaster caster(scene);
  const sim::SensorFrame frame = sim::simulate_frame(caster, s.camera, s.sensor, simulation_stream(ctx, t, "sensor"));
  const double sim_ms = sim_clock.elapsed_ms();

  Stopwatch perception_clock;
  const perception::Perception seen = perception::perceive(frame.depth, s.camera.intrinsics, s.camera.world_T_camera, s.perception);
  const double perception_ms = perception_clock.elapsed_ms();

  // Ground truth is used here only to say which cluster is the object under test.
  std::size_t object_pixels = 0;
  for (int id : frame.clean.object_id.pixels) object_pixels += id == target_id;
  const View* view = object_view(seen, frame.clean.object_id, target_id);
  // Measured noise against the model's prediction on the same pixels (incidence from the clean
  // render's normals).
  double sum2 = 0, model2 = 0;
  std::size_t n = 0;
  const Vec3 eye = s.camera.world_T_camera.translation();
  for (int v = 0; v < frame.depth.height; ++v)
    for (int u = 0; u < frame.depth.width; ++u) {
      const std::size_t i = std::size_t(v) * frame.depth.width + u;
      if (frame.clean.object_id.pixels[i] != target_id || !(frame.depth.pixels[i] > 0)) continue;
      const double z0 = frame.clean.depth.pixels[i];
      const double e = double(frame.depth.pixels[i]) - z0;
      sum2 += e * e;
      const Vec3 p = s.camera.world_T_camera * s.camera.intrinsics.back_project(u, v, z0);
      const double c = std::abs(frame.clean.normal.pixels[i].cast<double>().dot((eye - p).normalized()));
      const double sigma = sim::expected_axial_sigma(s.sensor.noise, s.camera, z0, std::acos(std::min(1.0, c)));
      model2 += sigma * sigma;
      ++n;
    }
  TrialRecord r;
  r.set("view", "kinect");
  r.set("valid_pixels", frame.valid_pixels);
  r.set("object_pixels", object_pixels);
  r.set("object_points", view ? view->cloud.size() : 0);
  r.set("clusters", seen.objects.size());
  r.set("table_angle_deg", std::acos(std::clamp(seen.table.plane.normal.z(), -1.0, 1.0)) * 180 / kPi);
  r.set("table_offset_mm", std::abs(seen.table.plane.offset) * 1e3);
  r.set("noise_std_mm", n ? std::sqrt(sum2 / double(n)) * 1e3 : std::nan(""));
  r.set("noise_model_mm", n ? std::sqrt(model2 / double(n)) * 1e3 : std::nan(""));
  r.set("shadowed_pixels", frame.shadowed);
  r.set("edge_pixels", frame.edge_pixels);
  r.set("grazing_pixels", frame.grazing_pixels);
  r.set("hole_pixels", frame.hole_pixels);
  r.set("area_fraction", std::nan(""));
  r.set("sim_ms", sim_ms);
  r.set("perception_ms", perception_ms);
  const std::string stem = trial_stem(ctx, t);
  if (s.figures) {
    io::write_depth_png(frame.depth, ctx.out_dir() / "figures" / (stem + "_depth.png"));
    io::write_depth_colormap_png(frame.depth, ctx.out_dir() / "figures" / (stem + "_depth_color.png"),
                                 s.camera.min_range, 1.5);
  }
  if (!view) {
    r.status = "failed";
    r.reason = object_pixels == 0 ? "the object is not in the camera's view" : "perception found no cluster on the object";
    return r;
  }
  if (s.clouds) io::write_cloud_ply(view->cloud, ctx.out_dir() / "clouds" / (stem + ".ply"));
  if (s.captures) write_capture(ctx, s, t, *view);
  return r;
}

TrialRecord cut_trial(ExperimentContext& ctx, const SimulateSettings& s, const TrialSpec& t) {
  const LoadedObject& target = ctx.objects[t.object];
  RandomStream rng = simulation_stream(ctx, t, "cut");
  Stopwatch sim_clock;
  const sim::CutView cut = sim::cut_view(target.mesh.mesh, s.cut, s.sensor.noise, s.sensor, s.camera, rng);
  const double sim_ms = sim_clock.elapsed_ms();
  Stopwatch perception_clock;
  const View view = perception::view_from_cloud(cut.cloud, cut.viewpoint, Vec3::UnitZ(), s.perception.normal_neighbours);
  const double perception_ms = perception_clock.elapsed_ms();
  // Noise against the noiseless surface: RMS distance of the cut's points to the mesh.
  const eval::MeshDistance distance(target.mesh.mesh);
  double sum2 = 0;
  for (double d : distance.distances(cut.cloud.points)) sum2 += d * d;
  TrialRecord r;
  r.set("view", "cut");
  r.set("object_points", view.cloud.size());
  r.set("noise_std_mm", cut.cloud.size() ? std::sqrt(sum2 / double(cut.cloud.size())) * 1e3 : std::nan(""));
  r.set("hole_pixels", cut.hole_samples);
  r.set("area_fraction", cut.area_fraction);
  r.set("sim_ms", sim_ms);
  r.set("perception_ms", perception_ms);
  if (s.clouds) io::write_cloud_ply(view.cloud, ctx.out_dir() / "clouds" / (trial_stem(ctx, t) + ".ply"));
  if (view.cloud.size() == 0) {
    r.status = "failed";
    r.reason = "the cut left no points";
  }
  return r;
}

std::string markdown(ExperimentContext& ctx, const SimulateSettings& s) {
  using results::format_number;
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : ctx.records) {
    auto num = [&](const char* c, int d) { return format_number(r.number(c), d); };
    rows.push_back({r.text("object"), r.text("location"), num("trial", 0),
                    num("valid_pixels", 0), num("object_pixels", 0), num("object_points", 0), num("noise_std_mm", 2),
                    num("noise_model_mm", 2),
                    num("table_angle_deg", 2), num("sim_ms", 1), num("perception_ms", 1), r.status});
  }
  std::string md = fmt::format("# Simulate: {}\n\nView `{}`, noise model `{}`, seed {}. Noise std: returned depth "
                               "minus the noiseless render on the object's pixels (kinect), or RMS distance of the "
                               "cut's points to the mesh (cut).\n\n",
                               ctx.name(), s.view, sim::NoiseKindToString(s.sensor.noise.model), ctx.seed());
  {
    const std::vector<std::string> header{"object", "location", "trial", "valid px", "object px", "object points",
                                 "noise std (mm)", "model σ (mm)", "table tilt (deg)", "sim (ms)", "perception (ms)", "status"};
    md += results::markdown_table(header, rows);
    ctx.add_table("Simulated frames", "One row per trial (simulate.md).", header, rows);
  }
  return md;
}

/// The capture folder's keys (`captures.cut_bottom_mm`, `captures.voxel`).
void read_capture_keys(const io::ConfigSection& config, SimulateSettings& s) {
  const io::ConfigSection cap = config.section("captures", "the capture folder simulate writes (outputs.captures)");
  s.cut_bottom = cap.number("cut_bottom_mm", 0.0, "remove the object's points this close to the perceived table, mm "
                            "(real segmented captures: 10)", 0.0, 100.0) * 1e-3;
  s.capture_voxel = cap.number("voxel", 0.0, "voxel grid of the capture clouds, m (real captures: about 0.0025)", 0.0, 0.05);
}

/// The scene, sensor and perception keys every simulation reads.
SimulateSettings read_scene_keys(const io::ConfigSection& config) {
  SimulateSettings s;
  s.camera = read_camera(config);
  s.sensor = read_sensor(config);
  s.cut = read_cut(config);
  s.perception = read_perception(config);
  s.clutter = read_clutter(config);
  return s;
}

/// Every trial, the summaries, simulate.csv and simulate.md (and the capture folder's truth).
void run_simulation(ExperimentContext& ctx, const SimulateSettings& s) {
  const std::vector<LoadedObject> clutter = load_clutter(s.clutter, *ctx.resolver, ctx.out_dir() / "meshes");
  ctx.run_trials(ctx.all_trials(), [&](const TrialSpec& t) {
    return s.view == "cut" ? cut_trial(ctx, s, t) : kinect_trial(ctx, s, clutter, t);
  });
  using results::summarize;
  for (const char* column : {"valid_pixels", "object_points", "noise_std_mm", "noise_model_mm", "table_angle_deg", "area_fraction"}) {
    const auto e = summarize(ctx.records, "all", column, "mean");
    if (e.count > 0) ctx.summaries.push_back(e);
  }
  for (const char* column : {"sim_ms", "perception_ms"}) {
    ctx.summaries.push_back(summarize(ctx.records, "all", column, "median"));
    ctx.summaries.push_back(summarize(ctx.records, "all", column, "max"));
  }
  for (const auto& r : ctx.records) {
    if (r.status != "ok") continue;
    const std::string key = r.text("object") + "@" + r.text("location") + "#" +
                            std::to_string(int(r.number("trial")));
    ctx.summaries.push_back({key, "object_points", "value", r.number("object_points"), 1});
  }
  if (s.captures) write_capture_truth(ctx, s);
  ctx.write_output("simulate.csv", results::to_csv(ctx.records, kColumns));
  ctx.write_output("simulate.md", markdown(ctx, s));
}

std::function<void(ExperimentContext&)> prepare_simulate(const io::ConfigSection& config) {
  SimulateSettings s = read_scene_keys(config);
  s.view = config.string("view", "kinect", "kinect: a simulated frame of the whole scene; cut: the paper's "
                         "30 % surface patch (§V-A)", {"kinect", "cut"});
  const io::ConfigSection out = config.section("outputs", "which files each trial writes");
  s.figures = out.boolean("figures", true, "depth PNGs (16-bit millimetres and a colour map) per trial");
  s.clouds = out.boolean("clouds", true, "the object's cloud with normals as PLY per trial");
  s.captures = out.boolean("captures", false, "a capture folder like a real sensor's (captures/NAME_K.pcd in the "
                           "camera frame, NAME_K.txt, truth.yaml, meshes/) for the captures experiment; kinect view");
  read_capture_keys(config, s);
  if (s.captures && s.view != "kinect") out.fail("captures", "needs view: kinect");
  return [s](ExperimentContext& ctx) { run_simulation(ctx, s); };
}

}  // namespace

std::function<void(ExperimentContext&)> prepare_simulated_captures(const io::ConfigSection& config) {
  SimulateSettings s = read_scene_keys(config);
  s.view = "kinect";
  s.figures = s.clouds = false;
  s.captures = true;
  read_capture_keys(config, s);
  return [s](ExperimentContext& ctx) { run_simulation(ctx, s); };
}

Experiment simulate_experiment() {
  return {"simulate", "render each object at each location with the simulated Kinect (or cut it, view: cut), "
          "perceive it, write depth PNGs and clouds", true, prepare_simulate};
}

}  // namespace symgrasp::app
