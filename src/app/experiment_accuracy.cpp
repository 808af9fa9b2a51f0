// Experiment `accuracy` (the paper's §V-A): rotationally symmetric objects, partial views (the
// paper's 30 % cut with Kinect-like holes and noise, and full simulated Kinect frames), completed
// by the rotational extrusion pipeline; every configuration also reports the observed points
// alone (`visible-only`) so that the gain of completing is visible.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>

#include "app/experiments.hpp"
#include "app/figures.hpp"
#include "app/sim_config.hpp"
#include "app/split_tables.hpp"
#include "eval/eval.hpp"
#include "pipeline/pipeline.hpp"

namespace symgrasp::app {
namespace {

using results::TrialRecord;

const std::vector<std::string> kColumns{
    "object", "location", "trial", "view", "method", "kind", "points", "completed_points", "axis_angle_deg",
    "axis_offset_mm", "accuracy_mm", "accuracy_median_mm", "accuracy_p95_mm", "completeness_mm", "chamfer_l1_mm",
    "fscore_2mm", "fscore_5mm", "analysis_ms", "mesh_ms", "mesh_accuracy_mm", "mesh_completeness_mm",
    "evaluations", "axis_start", "explained_ransac_start", "explained_table_start", "rotational_score", "linear_score",
    "below_table_mm", "completed_extent_mm", "mesh_error", "digest"};

/// One configuration of the extrusion pipeline; several of them make an ablation.
struct ExtrusionVariant {
  std::string name = "extrusion";
  pipeline::CompletionSpec spec;
};

struct AccuracySettings {
  std::vector<ExtrusionVariant> variants;  // the methods other than visible-only
  sim::KinectCamera camera;
  sim::SensorOptions sensor;
  sim::CutOptions cut;
  perception::PerceptionOptions perception;
  pipeline::CompletionSpec completion;
  std::vector<std::string> views, methods;
  bool density_figures = true;
  std::size_t eval_samples = 20000;
  bool table_prior = true;
  FrameOutputs frames;
};

/// The observed View and where it is, for one trial: a cut (object frame) or a perceived frame.
struct Observation {
  View view;      // the cloud with normals, its viewpoint and table
  Mesh truth;     // ground-truth mesh in the view's frame
  std::optional<Line> true_axis;  // in the view's frame; unknown for scanned meshes
  double mid_height;  // along the true axis, for the axis offset
};

Observation observe(ExperimentContext& ctx, const AccuracySettings& s, const TrialSpec& t, const std::string& view,
                    bool write_inputs) {
  const LoadedObject& target = ctx.objects[t.object];
  const io::GroundTruth& truth = target.spec.truth;
  Observation o;
  const double height = bounding_box(target.mesh.mesh.vertices).extents().z();
  o.mid_height = 0.5 * height;
  if (view == "cut") {
    RandomStream rng = ctx.stream(t, "cut");
    const sim::CutView cut = sim::cut_view(target.mesh.mesh, s.cut, s.sensor.noise, s.sensor, s.camera, rng);
    Cloud points;
    points.points = cut.cloud.points;
    // The object frame's table, z = 0 (normal up, toward the cut's viewpoint above the object).
    o.view = pipeline::observe_cloud(points, cut.viewpoint, Plane{Vec3::UnitZ(), 0.0}, Vec3::UnitZ(),
                                     s.perception.normal_neighbours);
    o.truth = target.mesh.mesh;
    o.true_axis = truth.axis;
    if (write_inputs) write_view(ctx, trial_stem(ctx, t) + "_cut", o.view);
    return o;
  }
  const TableLocation location = table_location(t.location);
  sim::Scene scene;
  scene.add(target.spec.full_name(), target.mesh.mesh, location);
  const sim::RayCaster caster(scene);
  const sim::SensorFrame frame = sim::simulate_frame(caster, s.camera, s.sensor, ctx.stream(t, "sensor"));
  const perception::Perception seen = pipeline::observe_frame(frame.depth, s.camera.intrinsics, s.camera.world_T_camera, s.perception);
  const View* best = object_view(seen, frame.clean.object_id, 1);  // Scene::objects[0]
  if (!best) throw std::runtime_error("perception found no cluster on the object");
  o.view = *best;
  const Pose& T = scene.objects[0].world_T_object;
  o.truth = transformed(target.mesh.mesh, T);
  if (truth.axis) o.true_axis = Line{T * truth.axis->point, T.linear() * truth.axis->direction};
  if (write_inputs) {
    write_frame(ctx, trial_stem(ctx, t), frame.depth, s.camera);
    write_view(ctx, trial_stem(ctx, t) + "_kinect", o.view);
  }
  return o;
}

void set_surface_metrics(TrialRecord& r, const eval::SurfaceMetrics& m) {
  r.set("accuracy_mm", m.accuracy.mean * 1e3);
  r.set("accuracy_median_mm", m.accuracy.median * 1e3);
  r.set("accuracy_p95_mm", m.accuracy.p95 * 1e3);
  r.set("completeness_mm", m.completeness.mean * 1e3);
  r.set("chamfer_l1_mm", m.chamfer_l1 * 1e3);
  r.set("fscore_2mm", m.fscore_at(0.002));
  r.set("fscore_5mm", m.fscore_at(0.005));
}

TrialRecord accuracy_trial_body(ExperimentContext& ctx, const AccuracySettings& s, const TrialSpec& t);

/// One row; a failure anywhere keeps the row's view and method so that tables can place it.
TrialRecord accuracy_trial(ExperimentContext& ctx, const AccuracySettings& s, const TrialSpec& t) {
  try {
    return accuracy_trial_body(ctx, s, t);
  } catch (const std::exception& e) {
    const auto slash = t.variant.find('/');
    TrialRecord r;
    r.set("view", t.variant.substr(0, slash));
    r.set("method", t.variant.substr(slash + 1));
    r.status = "failed";
    r.reason = e.what();
    return r;
  }
}

/// The `visible-only` reference: the observed points alone, judged against the truth as a completion is.
TrialRecord visible_only_trial(const AccuracySettings& s, const Observation& o, const std::optional<Plane>& table,
                               TrialRecord r, RandomStream& eval_rng, const eval::SurfaceMetricsOptions& eo) {
  pipeline::CompletionSpec spec = s.completion;
  spec.method = pipeline::Method::kVisibleOnly;
  const pipeline::Completion c = pipeline::complete(o.view, table, spec);
  r.set("kind", "none");
  r.status = pipeline::StatusToString(c.status);
  r.reason = c.reason;
  if (c.completed_shape()) set_surface_metrics(r, eval::compare_to_mesh(c.completed.points, o.truth, eval_rng, eo));
  return r;
}

/// The columns of the extrusion analysis past the choice: the rotational search's evaluations, start
/// and explained fractions, the completed points, and the axis errors against the true axis
/// (angle, deg; offset at mid-height, mm, rotational only).
void set_axis_columns(TrialRecord& r, const completion::ExtrusionChoice& choice, const Observation& o) {
  const bool rotational = choice.kind == "rotational";
  const Line axis = rotational ? choice.rotational.axis
                               : Line{choice.linear.world_T_profile.translation(), choice.linear.axis};
  r.set("evaluations", rotational ? choice.rotational.evaluations : 0);
  if (rotational) r.set("axis_start", choice.rotational.start);
  if (rotational && !std::isnan(choice.rotational.table_start_explained)) {
    r.set("explained_ransac_start", choice.rotational.ransac_start_explained);
    r.set("explained_table_start", choice.rotational.table_start_explained);
  }
  r.set("completed_points", choice.completed.size());
  if (o.true_axis) {
    const double cos_angle = std::min(1.0, std::abs(axis.direction.normalized().dot(o.true_axis->direction)));
    r.set("axis_angle_deg", std::acos(cos_angle) * 180 / kPi);
    const Vec3 mid = o.true_axis->point + o.mid_height * o.true_axis->direction;
    if (rotational) r.set("axis_offset_mm", axis.distance(mid) * 1e3);
  }
}

/// The paper's Fig. 4: the (r, h) density grid about the axis at evaluations 1, 10 and 50 of the
/// rotational search's trace.
void add_density_figures(ExperimentContext& ctx, const TrialSpec& t, const std::string& view, const Observation& o,
                         const completion::ExtrusionChoice& choice, const pipeline::CompletionSpec& spec) {
  const auto& trace = choice.rotational.trace;
  const completion::EnergyGrid grid =
      completion::make_energy_grid(o.view.cloud.points, choice.rotational.initial_axis, spec.rotational.grid_cells);
  for (std::size_t it : {std::size_t(1), std::size_t(10), std::size_t(50)}) {
    const Line& axis_at = trace[std::min(it, trace.size()) - 1];
    const std::string file =
        fmt::format("{}_{}_{}_t0_density_it{}.png", ctx.objects[t.object].spec.file_stem(), view, t.location, it);
    io::write_density_png(completion::rotational_density(o.view.cloud.points, axis_at, grid), ctx.out_dir() / "figures" / file);
    ctx.add_figure_file("Fig. 4: density grids", file,
                        fmt::format("{}, {} view: the (r, h) density grid at evaluation {}", ctx.objects[t.object].spec.name,
                                    view, it));
  }
}

/// Like the paper's Fig. 5: the completed mesh (or, without one, the completed points) over the
/// truth, with what was seen.
void add_completion_figure(ExperimentContext& ctx, const TrialSpec& t, const std::string& view, const Observation& o,
                           const completion::ExtrusionChoice& choice, const std::optional<Mesh>& completed_mesh) {
  SceneFigure f;
  const Box3 box = bounding_box(o.truth.vertices);
  f.focus = box.center();
  f.radius = 0.5 * box.extents().maxCoeff() + 0.03;
  f.width = 800;
  f.height = 600;
  f.direction = Vec3(0.3, 1.0, 0.7);
  f.table = view == "kinect";
  f.meshes.emplace_back(o.truth, colours::truth);
  if (completed_mesh) f.meshes.emplace_back(*completed_mesh, colours::completion);
  else f.points.emplace_back(choice.completed.points, colours::completion);
  f.points.emplace_back(o.view.cloud.points, colours::observed);
  ctx.add_figure("Figures", render_scene(f),
                 fmt::format("accuracy_{}_{}_{}.png", ctx.objects[t.object].spec.file_stem(), view, t.location),
                 fmt::format("{}, {} view{}: {} completion (orange) over the truth (green), observed points (blue)",
                             ctx.objects[t.object].spec.name, view, view == "kinect" ? " at " + t.location : "",
                             choice.kind));
}

/// The extrusion settings `method` names (an ablation variant, or the one `extrusion`).
const ExtrusionVariant& find_variant(const AccuracySettings& s, const std::string& method) {
  const ExtrusionVariant* variant = nullptr;
  for (const auto& v : s.variants)
    if (v.name == method) variant = &v;
  if (!variant) throw std::logic_error("accuracy: unknown method " + method);
  return *variant;
}

/// One extrusion row: the completion of the observation, its analysis and axis columns, surface
/// metrics of the completed points and of the mesh, and the figures of the first trial.
TrialRecord extrusion_trial(ExperimentContext& ctx, const AccuracySettings& s, const TrialSpec& t, const std::string& view,
                            const std::string& method, const Observation& o, const std::optional<Plane>& table,
                            TrialRecord r, RandomStream& eval_rng, const eval::SurfaceMetricsOptions& eo) {
  const ExtrusionVariant* variant = &find_variant(s, method);
  // The paper's Fig. 4 for the first trial of each object and view: record the axis per evaluation.
  const bool figure = s.density_figures && t.trial == 0 && variant == &s.variants.front();
  pipeline::CompletionSpec spec = variant->spec;
  spec.method = pipeline::Method::kExtrusion;
  spec.rotational.record_trace = figure;
  // The paper's cut is a 30 % patch, not all a sensor would see: its silhouette is not the
  // object's, so the free-space rule (which reads the table around the silhouette as seen) does
  // not apply to it.
  if (view == "cut") spec.verdict.free_space_max = std::numeric_limits<double>::infinity();
  // Every variant draws the same numbers (the stream is the View's): an ablation compares settings, not luck.
  const pipeline::Completion c = pipeline::complete(o.view, table, spec);
  r.set("digest", c.digest);
  r.status = pipeline::StatusToString(c.status);
  r.reason = c.reason;
  if (!c.extrusion) return r;  // failed before the analysis (too few points)
  const completion::ExtrusionChoice& choice = *c.extrusion;
  r.set("analysis_ms", c.times.analysis_ms);
  r.set("kind", choice.kind);
  r.set("rotational_score", choice.rotational_score);
  r.set("linear_score", choice.linear_score);
  if (choice.kind == "none") return r;
  if (figure && choice.rotational.found && !choice.rotational.trace.empty()) add_density_figures(ctx, t, view, o, choice, spec);
  set_axis_columns(r, choice, o);
  if (!c.completed_shape()) {  // the profile could not be meshed
    r.set("mesh_error", c.reason);
    return r;
  }
  r.set("below_table_mm", c.below_table * 1e3);
  r.set("completed_extent_mm", c.completed_extent * 1e3);
  set_surface_metrics(r, eval::compare_to_mesh(c.completed.points, o.truth, eval_rng, eo));
  std::optional<Mesh> completed_mesh;
  if (!c.mesh.empty()) {
    r.set("mesh_ms", c.times.mesh_ms);
    completed_mesh = c.mesh;
    RandomStream mesh_rng = ctx.stream(t, "eval-mesh");
    const eval::SurfaceMetrics mm = eval::compare_meshes(c.mesh, o.truth, mesh_rng, eo);
    r.set("mesh_accuracy_mm", mm.accuracy.mean * 1e3);
    r.set("mesh_completeness_mm", mm.completeness.mean * 1e3);
  }
  if (t.trial == 0 && variant == &s.variants.front() && ctx.report()) add_completion_figure(ctx, t, view, o, choice, completed_mesh);
  return r;
}

/// One row of the trial's `view/method`: the observation, then the method on it.
TrialRecord accuracy_trial_body(ExperimentContext& ctx, const AccuracySettings& s, const TrialSpec& t) {
  const auto slash = t.variant.find('/');
  const std::string view = t.variant.substr(0, slash), method = t.variant.substr(slash + 1);
  TrialRecord r;
  r.set("view", view);
  r.set("method", method);
  // The stream key has no variant: every method of a trial sees the same observation.
  Observation o;
  try {
    o = observe(ctx, s, t, view, s.frames.write && method == s.methods.front());
  } catch (const std::exception& e) {
    r.status = "failed";
    r.reason = e.what();
    return r;
  }
  r.set("points", o.view.cloud.size());
  eval::SurfaceMetricsOptions eo;
  eo.ground_truth_samples = s.eval_samples;
  RandomStream eval_rng = ctx.stream(t, "eval");
  const std::optional<Plane> table = s.table_prior ? std::optional<Plane>(o.view.table) : std::nullopt;
  if (method == "visible-only") return visible_only_trial(s, o, table, r, eval_rng, eo);
  return extrusion_trial(ctx, s, t, view, method, o, table, r, eval_rng, eo);
}

/// The rows of the accuracy table: per view, object (then "all") and method, the row counts, the
/// means over all completed rows, the axis errors (medians) and surface metrics (means) over the ok
/// rows, the median times, and the paper's claim beside the overall rows.
std::vector<std::vector<std::string>> accuracy_rows(const ExperimentContext& ctx, const AccuracySettings& s) {
  using results::format_number;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> groups;
  for (const auto& o : ctx.objects) groups.push_back(o.spec.full_name());
  groups.push_back("all");
  for (const auto& view : s.views)
    for (const auto& group : groups)
      for (const auto& method : s.methods) {
        std::vector<TrialRecord> subset;
        std::size_t total = 0;
        for (const auto& r : ctx.records)
          if (r.text("view") == view && r.text("method") == method &&
              (group == "all" || r.text("object") == group)) {
            ++total;
            subset.push_back(r);
          }
        if (!total) continue;
        auto mean = [&](const char* c) { return results::summarize(subset, "", c, "mean").value; };
        auto median = [&](const char* c) { return results::summarize(subset, "", c, "median").value; };
        auto mean_all = [&](const char* c) {
          return results::summarize(subset, "", c, "mean", results::SummaryRows::kCompleted).value;
        };
        std::size_t ok = 0, suspect = 0, failed = 0;
        for (const auto& r : subset) ok += r.status == "ok", suspect += r.status == "suspect", failed += r.status == "failed";
        rows.push_back({group, view, method, fmt::format("{}/{}/{}", ok, suspect, failed),
                        format_number(mean_all("accuracy_mm"), 2), format_number(mean_all("completeness_mm"), 2),
                        format_number(median("axis_angle_deg"), 2),
                        format_number(median("axis_offset_mm"), 2), format_number(mean("accuracy_mm"), 2),
                        format_number(mean("completeness_mm"), 2), format_number(mean("chamfer_l1_mm"), 2),
                        format_number(mean("fscore_5mm"), 3), format_number(median("analysis_ms"), 1),
                        format_number(median("mesh_ms"), 1), group == "all" && method != "visible-only" ? "2 mm, 200 ms" : ""});
      }
  return rows;
}

/// The heading and the paragraph stating the paper's claim and what each column is over.
std::string accuracy_intro(const ExperimentContext& ctx, const AccuracySettings& s) {
  return fmt::format(
      "# Accuracy of rotational extrusions ({})\n\n"
      "The paper (§V-A): 30 % partial clouds of rotational meshes with Kinect-like holes and noise; \"an error "
      "(distance of points to mesh) of 2mm\" (our accuracy: completed points → true mesh) and \"on average 200ms\" "
      "of analysis. Rows ok / suspect / failed (suspect: flagged by the truth-free verdict rules); accuracy and "
      "completeness over all completed rows, then axis errors (medians) and surface metrics (means) over the rows "
      "with status ok; seed {}, "
      "{} mesh.\n\n",
      ctx.name(), ctx.seed(), s.variants.size() == 1 ? pipeline::ExtrusionMeshToString(s.variants[0].spec.extrusion_mesh) : "per-variant");
}

/// Per object, the `metric` of the ok rows of `view` and `method` that have it.
std::vector<std::vector<double>> ok_values_per_object(const ExperimentContext& ctx, const std::string& view,
                                                      const std::string& method, const char* metric) {
  std::vector<std::vector<double>> per_object;
  for (const auto& o : ctx.objects) {
    std::vector<double> v;
    for (const auto& r : ctx.records)
      if (r.status == "ok" && r.text("view") == view && r.text("method") == method &&
          r.text("object") == o.spec.full_name() && !std::isnan(r.number(metric)))
        v.push_back(r.number(metric));
    per_object.push_back(v);
  }
  return per_object;
}

/// The page's box plots of one view: completeness, then accuracy with the paper's 2 mm, per object
/// and method (the completion against the observed points alone).
void add_box_plots(ExperimentContext& ctx, const AccuracySettings& s, const std::string& view) {
  report::BoxPlot plot;
  plot.title = "Completeness (" + view + " views): true surface -> completion";
  plot.y_label = "distance (mm)";
  for (const auto& o : ctx.objects) plot.groups.push_back(o.spec.name);
  for (const auto& method : s.methods) {
    plot.series.push_back(method);
    plot.values.push_back(ok_values_per_object(ctx, view, method, "completeness_mm"));
  }
  plot.width = 1400;
  ctx.add_figure("Accuracy", report::box_plot(plot), "accuracy_completeness_" + view + ".png",
                 "Completeness per object (" + view + " views), each method; boxes: quartiles, whiskers: 5th-95th "
                 "percentiles.");
  report::BoxPlot acc = plot;
  acc.title = "Accuracy (" + view + " views): completed points -> true mesh (the paper's metric)";
  acc.values.clear();
  for (const auto& method : s.methods) acc.values.push_back(ok_values_per_object(ctx, view, method, "accuracy_mm"));
  acc.references = {{2.0, "paper: 2 mm"}};
  ctx.add_figure("Accuracy", report::box_plot(acc), "accuracy_accuracy_" + view + ".png",
                 "Accuracy per object (" + view + " views) with the paper's 2 mm.");
}

/// accuracy.md, and the same table and the box plots on the page.
std::string markdown(ExperimentContext& ctx, const AccuracySettings& s) {
  const std::vector<std::vector<std::string>> rows = accuracy_rows(ctx, s);
  std::string md = accuracy_intro(ctx, s);
  const std::vector<std::string> header{"object", "view", "method", "ok/suspect/failed", "accuracy all (mm)",
                                        "completeness all (mm)", "axis (deg)", "axis (mm)", "accuracy (mm)",
                                        "completeness (mm)", "Chamfer-L1 (mm)", "F@5mm", "analysis (ms)", "mesh (ms)",
                                        "paper"};
  md += results::markdown_table(header, rows);
  ctx.add_table("Accuracy", "Per object and overall (accuracy.md).", header, rows);
  if (ctx.report())
    for (const auto& view : s.views) add_box_plots(ctx, s, view);
  return md;
}

/// The list `accuracy.ablation`: named variants of the extrusion settings from `base`, each reported
/// as its own method; none given: `base` alone.
std::vector<ExtrusionVariant> read_ablation(const io::ConfigSection& a, const ExtrusionVariant& base) {
  std::vector<ExtrusionVariant> variants;
  for (const auto& item : a.list("ablation", "named variants of the extrusion pipeline: {name, energy, grid_cells, "
                                 "max_evaluations, table_start, mesh}; each replaces the method `extrusion`")) {
    if (item.scalar()) item.fail("", "expected a mapping {name, energy, grid_cells, max_evaluations, table_start, mesh}");
    ExtrusionVariant v = base;
    v.name = item.required_string("name", "the variant's name in the tables");
    if (v.name == "visible-only") item.fail("name", "'visible-only' is the name of the reference method");
    for (const auto& other : variants)
      if (other.name == v.name) item.fail("name", "'" + v.name + "' appears twice");
    completion::RotationalOptions& ro = v.spec.rotational;
    completion::StringToRotationalEnergy(item.string("energy", completion::RotationalEnergyToString(ro.energy), "grid or kde", {"grid", "kde"}), &ro.energy);
    ro.grid_cells = int(item.integer("grid_cells", ro.grid_cells, "cells a side of the density grid", 2, 1000));
    ro.hill_climbing.max_evaluations = int(item.integer("max_evaluations", ro.hill_climbing.max_evaluations,
        "hill-climbing evaluations (0: the RANSAC axis alone)", 0, 10000000));
    ro.table_start = item.boolean("table_start", ro.table_start,
        "also refine from the table normal (false with max_evaluations 0: the RANSAC axis alone)");
    const std::string mesh = item.string("mesh", pipeline::ExtrusionMeshToString(v.spec.extrusion_mesh),
                                         "lathe, poisson or none", {"lathe", "poisson", "none"});
    pipeline::StringToExtrusionMesh(mesh, &v.spec.extrusion_mesh);
    variants.push_back(v);
  }
  if (variants.empty()) variants.push_back(base);
  return variants;
}

/// The run's summaries per view and method: surface metric means (ok rows, then all completed rows),
/// the suspect count, the median axis errors and the median times.
void summarize_accuracy(ExperimentContext& ctx, const AccuracySettings& s) {
  for (const auto& view : s.views)
    for (const auto& method : s.methods) {
      std::vector<TrialRecord> subset;
      for (const auto& r : ctx.records)
        if (r.text("view") == view && r.text("method") == method) subset.push_back(r);
      const std::string group = view + "/" + method;
      for (const char* metric : {"accuracy_mm", "completeness_mm", "chamfer_l1_mm", "fscore_2mm", "fscore_5mm"}) {
        auto e = results::summarize(subset, group, metric, "mean");
        if (e.count) ctx.summaries.push_back(e);
      }
      for (const char* metric : {"accuracy_mm", "completeness_mm"}) {
        auto e = results::summarize(subset, group + "-completed", metric, "mean", results::SummaryRows::kCompleted);
        if (e.count) ctx.summaries.push_back(e);
      }
      std::size_t suspect = 0;
      for (const auto& r : subset) suspect += r.status == "suspect";
      ctx.summaries.push_back({group, "suspect_trials", "value", double(suspect), subset.size()});
      for (const char* metric : {"axis_angle_deg", "axis_offset_mm"}) {
        auto e = results::summarize(subset, group, metric, "median");
        if (e.count) ctx.summaries.push_back(e);
      }
      for (const char* metric : {"analysis_ms", "mesh_ms"}) {
        auto e = results::summarize(subset, group, metric, "median");
        if (e.count) ctx.summaries.push_back(e);
      }
    }
}

/// Reads every key of the accuracy experiment (sensor, cut, perception, accuracy with its ablation,
/// completion) and returns the work: the trials, the summaries, accuracy.csv and accuracy.md.
std::function<void(ExperimentContext&)> prepare_accuracy(const io::ConfigSection& config) {
  AccuracySettings s;
  s.camera = read_camera(config);
  s.sensor = read_sensor(config);
  s.cut = read_cut(config);
  s.perception = read_perception(config);
  const io::ConfigSection a = config.section("accuracy", "options of the accuracy experiment");
  s.views = a.strings("views", {"cut"}, "cut (the paper's protocol) and/or kinect (a simulated frame at each location)");
  for (const auto& v : s.views)
    if (v != "cut" && v != "kinect") a.fail("views", "'" + v + "' is not one of cut, kinect");
  s.methods = a.strings("methods", {"extrusion", "visible-only"}, "extrusion and/or visible-only (the observed points alone)");
  for (const auto& m : s.methods)
    if (m != "extrusion" && m != "visible-only") a.fail("methods", "'" + m + "' is not one of extrusion, visible-only");
  s.density_figures = a.boolean("density_figures", true, "write the (r, h) density grid at evaluations 1, 10 and 50 "
                                "of the first trial of each object and view (the paper's Fig. 4)");
  s.table_prior = a.boolean("table_prior", true, "the table is known, as a user with a table plane has it (z = 0 of a "
                            "cut's object frame, the perceived table of a frame); false: completed without it");
  s.eval_samples = std::size_t(a.integer("eval_samples", 20000, "ground-truth surface samples for the metrics", 100, 10000000));
  s.completion = pipeline::read_completion_spec(config);
  s.frames = read_frame_outputs(config);
  s.variants = read_ablation(a, ExtrusionVariant{"extrusion", s.completion});
  std::vector<std::string> methods;  // `extrusion` stands for every variant
  for (const auto& m : s.methods) {
    if (m != "extrusion") { methods.push_back(m); continue; }
    for (const auto& v : s.variants) methods.push_back(v.name);
  }
  s.methods = methods;
  return [s](ExperimentContext& ctx) {
    std::vector<std::string> variants;
    for (const auto& v : s.views)
      for (const auto& m : s.methods) variants.push_back(v + "/" + m);
    std::vector<TrialSpec> trials;
    for (const TrialSpec& t : ctx.all_trials(variants)) {
      // The cut protocol places nothing on the table: one location suffices.
      if (t.variant.rfind("cut/", 0) == 0 && t.location != ctx.locations.front()) continue;
      trials.push_back(t);
    }
    ctx.run_trials(trials, [&](const TrialSpec& t) { return accuracy_trial(ctx, s, t); });
    summarize_accuracy(ctx, s);
    SplitTables split;
    split.variant_of = [](const TrialRecord& r) { return r.text("view") + "/" + r.text("method"); };
    split.variants = variants;
    const std::string halves = split_tables(ctx, split);
    ctx.write_output("accuracy.csv", results::to_csv(ctx.records, split_columns(ctx, kColumns)));
    ctx.write_output("accuracy.md", markdown(ctx, s) + halves);
  };
}

}  // namespace

Experiment accuracy_experiment() {
  return {"accuracy", "the paper's accuracy experiment (§V-A): rotational extrusions on 30 % cuts and Kinect "
          "frames, with visible-only rows", true, prepare_accuracy};
}

}  // namespace symgrasp::app
