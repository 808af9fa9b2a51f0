// Experiment `table1` (the paper's Table I): each object at the five placements P1–P5, seen by the
// simulated Kinect, fitted with a superquadric from the mirrored cloud (`symmetry`, the time
// includes the plane search, as in the paper) and from the observed cloud alone (`plain`).
// Accuracy and completeness of the fitted shape against the ground-truth mesh are reported too.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <map>
#include <mutex>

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
    "object", "paper_object", "location", "trial", "input", "points", "observed_points", "fit_ms", "symmetry_ms",
    "accuracy_mm", "completeness_mm", "chamfer_l1_mm", "fscore_5mm", "iterations", "size_a_mm", "size_b_mm",
    "size_c_mm", "e1", "e2", "delta1_px", "delta2_mm", "symmetry_found", "kind", "observed_extent_mm",
    "completed_extent_mm", "below_table_mm", "free_space", "converged", "digest"};

/// The paper's Table I (seconds), per object: P1..P5 and the printed average.
struct PaperRow {
  std::array<double, 5> symmetry, plain;
  double symmetry_avg, plain_avg;
};
const std::map<std::string, PaperRow>& paper_table1() {
  static const std::map<std::string, PaperRow> t = {
      {"apple", {{0.02, 0.13, 0.01, 0.06, 0.07}, {0.14, 0.17, 0.06, 0.06, 0.06}, 0.05, 0.098}},
      {"milk", {{0.20, 0.07, 0.03, 0.05, 0.04}, {0.42, 0.56, 0.27, 0.53, 0.06}, 0.078, 0.368}},
      {"jam", {{0.06, 0.11, 0.13, 0.08, 0.21}, {0.08, 0.29, 0.10, 0.08, 0.11}, 0.118, 0.132}},
      {"raisins", {{0.29, 0.25, 0.31, 0.14, 0.27}, {0.36, 0.40, 0.43, 0.43, 0.32}, 0.252, 0.388}},
      {"creamer", {{0.15, 0.15, 0.22, 0.13, 0.14}, {0.65, 0.09, 0.39, 0.26, 0.29}, 0.158, 0.336}},
  };
  return t;
}

struct Table1Settings {
  sim::KinectCamera camera;
  sim::SensorOptions sensor;
  perception::PerceptionOptions perception;
  pipeline::CompletionSpec completion;  // the method is set per input
  FrameOutputs frames;
  std::size_t eval_samples = 20000;
  std::vector<std::string> inputs;
  std::vector<std::string> paper_names;  // parallel to the config's objects (may be empty)
  std::size_t oracle_points = 3000;       // surface samples the oracle fits
};

/// Panels of the paper's Fig. 2 (the superquadric without and with mirroring), per object at the
/// first location's first trial, composed side by side once both inputs ran.
struct Fig2Panels {
  std::mutex mutex;
  std::map<std::string, std::map<std::string, Image<report::Rgb>>> panels;  // object -> input -> image
};

/// Surface metrics of a completion against the placed true mesh, into `r`.
void set_metrics(TrialRecord& r, const pipeline::Completion& c, const Mesh& truth, RandomStream& eval_rng,
                 std::size_t eval_samples) {
  eval::SurfaceMetricsOptions eo;
  eo.ground_truth_samples = eval_samples;
  const eval::SurfaceMetrics m = eval::compare_meshes(c.mesh, truth, eval_rng, eo);
  r.set("accuracy_mm", m.accuracy.mean * 1e3);
  r.set("completeness_mm", m.completeness.mean * 1e3);
  r.set("chamfer_l1_mm", m.chamfer_l1 * 1e3);
  r.set("fscore_5mm", m.fscore_at(0.005));
}

/// The `oracle` input: one superquadric fitted, through the same pipeline and defaults, to points
/// sampled from the whole true surface as placed (what one superquadric can represent of the object
/// at all, the reference for irregular objects). No sensor, no perception.
TrialRecord oracle_trial(ExperimentContext& ctx, const Table1Settings& s, const TrialSpec& t, const sim::Scene& scene) {
  const Mesh truth = transformed(ctx.objects[t.object].mesh.mesh, scene.objects[0].world_T_object);
  RandomStream samples = ctx.stream(t, "oracle");
  Cloud surface = eval::sample_surface(truth, s.oracle_points, samples);
  surface.normals.clear();  // estimated as for any cloud; a file's outward normals would be flipped to the sensor
  const Plane table{Vec3::UnitZ(), 0.0};
  const View view = pipeline::observe_cloud(surface, s.camera.world_T_camera.translation(), table);
  pipeline::CompletionSpec spec = s.completion;
  spec.method = pipeline::Method::kSuperquadric;
  const pipeline::Completion c = pipeline::complete(view, table, spec);
  TrialRecord r;
  r.set("paper_object", t.object < s.paper_names.size() ? s.paper_names[t.object] : "");
  r.set("input", t.variant);
  r.set("observed_points", view.cloud.size());
  r.set("kind", pipeline::KindToString(c.kind));
  r.set("digest", c.digest);
  // Judged by the same rules: an oracle at a bound (a concave bowl's) is no reference either.
  r.status = pipeline::StatusToString(c.status);
  r.reason = c.reason;
  if (!c.completed_shape()) return r;
  RandomStream eval_rng = ctx.stream(t, "eval");
  set_metrics(r, c, truth, eval_rng, s.eval_samples);
  r.set("points", view.cloud.size());
  r.set("fit_ms", c.times.fit_ms);
  r.set("iterations", c.superquadric->iterations);
  r.set("size_a_mm", c.superquadric->shape.size.x() * 1e3);
  r.set("size_b_mm", c.superquadric->shape.size.y() * 1e3);
  r.set("size_c_mm", c.superquadric->shape.size.z() * 1e3);
  r.set("e1", c.superquadric->shape.e1);
  r.set("e2", c.superquadric->shape.e2);
  r.set("converged", c.superquadric->converged);
  return r;
}

TrialRecord table1_trial(ExperimentContext& ctx, const Table1Settings& s, const TrialSpec& t, Fig2Panels& fig2) {
  const LoadedObject& target = ctx.objects[t.object];
  const TableLocation location = table_location(t.location);
  sim::Scene scene;
  scene.add(target.spec.full_name(), target.mesh.mesh, location);
  if (t.variant == "oracle") return oracle_trial(ctx, s, t, scene);
  const sim::RayCaster caster(scene);
  // The stream key has no variant: `symmetry` and `plain` rows see the same frame.
  const sim::SensorFrame frame = sim::simulate_frame(caster, s.camera, s.sensor, ctx.stream(t, "sensor"));
  TrialRecord r;
  r.set("paper_object", t.object < s.paper_names.size() ? s.paper_names[t.object] : "");
  r.set("input", t.variant);
  perception::Perception seen;
  try {
    seen = perception::perceive(frame.depth, s.camera.intrinsics, s.camera.world_T_camera, s.perception);
  } catch (const std::exception& e) {
    r.status = "failed";
    r.reason = e.what();
    return r;
  }
  const View* view = object_view(seen, frame.clean.object_id, 1);  // Scene::objects[0]
  if (!view) {
    r.status = "failed";
    r.reason = "perception found no cluster on the object";
    return r;
  }
  if (s.frames.write && t.variant == s.inputs.front()) write_frame(ctx, trial_stem(ctx, t), frame.depth, s.camera);
  pipeline::CompletionSpec spec = s.completion;
  spec.method = t.variant == "symmetry" ? pipeline::Method::kSuperquadricSymmetry : pipeline::Method::kSuperquadric;
  const pipeline::Completion c = pipeline::complete(*view, view->table, spec);
  r.set("observed_points", view->cloud.size());
  r.set("kind", pipeline::KindToString(c.kind));
  r.set("digest", c.digest);
  r.status = pipeline::StatusToString(c.status);
  r.reason = c.reason;
  if (c.symmetry) {
    r.set("delta1_px", c.symmetry->delta1_px);
    r.set("delta2_mm", c.symmetry->delta2 * 1e3);
    r.set("symmetry_found", c.symmetry->found);
  }
  if (!c.completed_shape()) return r;
  const completion::SuperquadricFit& fit = *c.superquadric;
  const std::size_t input_points = c.kind == pipeline::Kind::kSuperquadricMirrored ? c.symmetry->completed.size()
                                                                                    : view->cloud.size();
  const Mesh truth = transformed(target.mesh.mesh, scene.objects[0].world_T_object);
  RandomStream eval_rng = ctx.stream(t, "eval");
  set_metrics(r, c, truth, eval_rng, s.eval_samples);
  r.set("points", input_points);
  r.set("fit_ms", c.times.symmetry_ms + c.times.fit_ms);  // the paper's time includes the plane search
  r.set("symmetry_ms", c.times.symmetry_ms);
  r.set("iterations", fit.iterations);
  r.set("size_a_mm", fit.shape.size.x() * 1e3);
  r.set("size_b_mm", fit.shape.size.y() * 1e3);
  r.set("size_c_mm", fit.shape.size.z() * 1e3);
  r.set("e1", fit.shape.e1);
  r.set("e2", fit.shape.e2);
  r.set("converged", fit.converged);
  r.set("observed_extent_mm", c.observed_extent * 1e3);
  r.set("completed_extent_mm", c.completed_extent * 1e3);
  r.set("below_table_mm", c.below_table * 1e3);
  r.set("free_space", c.free_space);
  const std::vector<Vec3>* mirrored = c.kind == pipeline::Kind::kSuperquadricMirrored ? &c.symmetry->mirrored.points : nullptr;
  if (ctx.report() && t.trial == 0 && t.location == ctx.locations.front()) {
    SceneFigure f;
    const Box3 box = bounding_box(truth.vertices);
    f.focus = box.center();
    f.radius = 0.5 * box.extents().maxCoeff() + 0.03;
    f.width = 800;
    f.height = 600;
    f.direction = Vec3(0.3, 1.0, 0.7);  // from the robot's left: the mirrored back half shows
    f.meshes.emplace_back(c.mesh, colours::completion);
    f.meshes.emplace_back(truth, colours::truth);
    f.points.emplace_back(view->cloud.points, colours::observed);
    if (mirrored) f.points.emplace_back(*mirrored, colours::mirrored);
    std::lock_guard<std::mutex> lock(fig2.mutex);
    fig2.panels[target.spec.file_stem()][t.variant] = render_scene(f);
  }
  return r;
}

/// The paper's five placements, Table I's time columns.
const std::vector<std::string>& placements() {
  static const std::vector<std::string> p{"P1", "P2", "P3", "P4", "P5"};
  return p;
}

/// One object's row for one input: the mean fit time per placement (seconds, over every completed
/// row: ok and suspect, as the paper timed every fit) and their average, the paper's printed
/// average (¹ marks the apple's, which `apple_footnote` explains), the row counts, and accuracy and
/// completeness over all completed rows and over the ok rows. `avg` receives our average, s.
std::vector<std::string> input_row(const ExperimentContext& ctx, const std::string& name, const std::string& paper,
                                   const std::string& input, double& avg, bool& apple_footnote) {
  using results::format_number;
  const auto paper_row = paper_table1().find(paper);
  std::vector<std::string> row{name + (paper.empty() ? "" : " (" + paper + ")"), input};
  double sum = 0;
  int n = 0;
  std::vector<TrialRecord> rows_of_input;
  for (const auto& r : ctx.records)
    if (r.text("object") == name && r.text("input") == input) rows_of_input.push_back(r);
  for (const auto& p : placements()) {
    std::vector<TrialRecord> at;
    for (const auto& r : rows_of_input)
      if (r.text("location") == p) at.push_back(r);
    const double ms = results::summarize(at, "", "fit_ms", "mean", results::SummaryRows::kCompleted).value;
    row.push_back(format_number(ms / 1000.0, 3));
    if (!std::isnan(ms)) sum += ms, ++n;
  }
  avg = n ? sum / n / 1000.0 : std::nan("");
  row.push_back(format_number(avg, 3));
  if (paper_row != paper_table1().end()) {
    const PaperRow& pr = paper_row->second;
    const double printed = input == "symmetry" ? pr.symmetry_avg : pr.plain_avg;
    std::string cell = format_number(printed, 3);
    if (paper == "apple" && input == "symmetry") cell += "¹", apple_footnote = true;
    row.push_back(cell);
  } else {
    row.push_back("–");
  }
  int ok = 0, suspect = 0, failed = 0;
  for (const auto& r : rows_of_input) ok += r.status == "ok", suspect += r.status == "suspect", failed += r.status == "failed";
  row.push_back(fmt::format("{}/{}/{}", ok, suspect, failed));
  auto mean = [&](const char* metric, results::SummaryRows which) {
    return format_number(results::summarize(rows_of_input, "", metric, "mean", which).value, 2);
  };
  row.push_back(mean("accuracy_mm", results::SummaryRows::kCompleted));
  row.push_back(mean("completeness_mm", results::SummaryRows::kCompleted));
  row.push_back(mean("accuracy_mm", results::SummaryRows::kOk));
  row.push_back(mean("completeness_mm", results::SummaryRows::kOk));
  return row;
}

/// The row "ratio sym/plain" of an object: our time ratio, and the paper's from its five values.
std::vector<std::string> ratio_row(const std::string& name, const std::string& paper,
                                   const std::map<std::string, double>& avg_s) {
  using results::format_number;
  const auto paper_row = paper_table1().find(paper);
  std::vector<std::string> row{name + (paper.empty() ? "" : " (" + paper + ")"), "ratio sym/plain"};
  for (std::size_t k = 0; k < placements().size(); ++k) row.push_back("");
  row.push_back(format_number(avg_s.at("symmetry") / avg_s.at("plain"), 2));
  if (paper_row != paper_table1().end()) {
    double ps = 0, pp = 0;
    for (int k = 0; k < 5; ++k) ps += paper_row->second.symmetry[k], pp += paper_row->second.plain[k];
    row.push_back(format_number(ps / pp, 2));
  } else {
    row.push_back("–");
  }
  for (int k = 0; k < 5; ++k) row.push_back("");
  return row;
}

/// The rows of Table I: per object one row per input, then the ratio row where both symmetry and
/// plain ran.
std::vector<std::vector<std::string>> table1_rows(const ExperimentContext& ctx, const Table1Settings& s,
                                                  bool& apple_footnote) {
  std::vector<std::vector<std::string>> rows;
  for (std::size_t o = 0; o < ctx.objects.size(); ++o) {
    const std::string name = ctx.objects[o].spec.full_name();
    const std::string paper = o < s.paper_names.size() ? s.paper_names[o] : "";
    std::map<std::string, double> avg_s;
    for (const auto& input : s.inputs) {
      double avg = 0;
      rows.push_back(input_row(ctx, name, paper, input, avg, apple_footnote));
      avg_s[input] = avg;
    }
    if (avg_s.count("symmetry") && avg_s.count("plain")) rows.push_back(ratio_row(name, paper, avg_s));
  }
  return rows;
}

/// The heading and the paragraph saying what the columns are and how the times were taken.
std::string table1_intro(const ExperimentContext& ctx, const Table1Settings& s) {
  return fmt::format(
      "# Table I: superquadric fitting times ({})\n\n"
      "Fit time in seconds per placement (the `symmetry` time includes the mirror-plane search, as in the "
      "paper) over every completed row, our average, the paper's average; rows ok / suspect / failed (a suspect "
      "completion is one the truth-free verdict rules flag: a half-axis at its bound, more than 5 mm below the "
      "table, or larger than twice the observed extent); the mean accuracy (fitted surface → true mesh) and "
      "completeness (true surface → fitted mesh) in mm over all completed rows and over the ok rows. Simulated "
      "Kinect, noise model `{}`, seed {}; {}.\n\n",
      ctx.name(), sim::NoiseKindToString(s.sensor.noise.model), ctx.seed(),
      ctx.threads() == 1 ? "one trial at a time" : fmt::format("{} threads: times are wall-clock while other trials run", ctx.threads()));
}

/// The page's chart: the average fit time per object and input, ours beside the paper's (the mean
/// of its five placements).
void add_fit_time_chart(ExperimentContext& ctx, const Table1Settings& s) {
  report::BarChart chart;
  chart.title = "Table I: superquadric fit time";
  chart.y_label = "fit time (s)";
  for (std::size_t o = 0; o < ctx.objects.size(); ++o) {
    const std::string paper = o < s.paper_names.size() ? s.paper_names[o] : "";
    chart.groups.push_back(paper.empty() ? ctx.objects[o].spec.name : paper);
  }
  for (const auto& input : s.inputs) {
    std::vector<double> ours, theirs;
    for (std::size_t o = 0; o < ctx.objects.size(); ++o) {
      std::vector<results::TrialRecord> subset;
      for (const auto& r : ctx.records)
        if (r.text("object") == ctx.objects[o].spec.full_name() && r.text("input") == input) subset.push_back(r);
      ours.push_back(results::summarize(subset, "", "fit_ms", "mean", results::SummaryRows::kCompleted).value / 1000.0);
      const std::string paper = o < s.paper_names.size() ? s.paper_names[o] : "";
      const auto pr = paper_table1().find(paper);
      double avg = std::nan("");
      if (pr != paper_table1().end()) {
        const auto& v = input == "symmetry" ? pr->second.symmetry : pr->second.plain;
        avg = (v[0] + v[1] + v[2] + v[3] + v[4]) / 5.0;
      }
      theirs.push_back(avg);
    }
    chart.series.push_back("ours, " + input);
    chart.values.push_back(ours);
    chart.series.push_back("paper, " + input);
    chart.values.push_back(theirs);
  }
  ctx.add_figure("Table I", report::bar_chart(chart), "table1_fit_time.png",
                 "Average fit time per object (the symmetry input includes the plane search), ours and the paper's "
                 "(mean of its five placements).");
}

/// table1.md, and the same table and the fit-time chart on the page.
std::string markdown(ExperimentContext& ctx, const Table1Settings& s) {
  bool apple_footnote = false;
  const std::vector<std::vector<std::string>> rows = table1_rows(ctx, s, apple_footnote);
  std::string md = table1_intro(ctx, s);
  const std::vector<std::string> header{"object", "input", "P1 (s)", "P2 (s)", "P3 (s)", "P4 (s)", "P5 (s)", "avg (s)",
                                        "paper avg (s)", "ok/suspect/failed", "accuracy all (mm)", "completeness all (mm)",
                                        "accuracy ok (mm)", "completeness ok (mm)"};
  md += results::markdown_table(header, rows);
  ctx.add_table("Table I", "Fit times per placement and their average beside the paper's (table1.md).", header, rows);
  if (ctx.report()) add_fit_time_chart(ctx, s);
  if (apple_footnote)
    md += "\n¹ The paper prints 0.05 s, although its five values (0.02, 0.13, 0.01, 0.06, 0.07) average 0.058 s; "
          "the paper's ratio is computed from the five values.\n";
  return md;
}

std::function<void(ExperimentContext&)> prepare_table1(const io::ConfigSection& config) {
  Table1Settings s;
  s.camera = read_camera(config);
  s.sensor = read_sensor(config);
  s.perception = read_perception(config);
  s.completion = pipeline::read_completion_spec(config);
  s.frames = read_frame_outputs(config);
  const io::ConfigSection t = config.section("table1", "options of the Table I experiment");
  s.inputs = t.strings("inputs", {"symmetry", "plain"},
                       "inputs to the fit: symmetry (mirrored cloud), plain, and/or oracle (one superquadric "
                       "fitted to samples of the whole true surface: what a superquadric can represent at all)");
  for (const auto& i : s.inputs)
    if (i != "symmetry" && i != "plain" && i != "oracle")
      t.fail("inputs", "'" + i + "' is not one of symmetry, plain, oracle");
  s.oracle_points = std::size_t(t.integer("oracle_points", 3000, "surface samples the oracle input fits", 100, 1000000));
  s.paper_names = t.strings("paper", {}, "the paper's object each config object stands in for, in order "
                            "(apple, milk, jam, raisins, creamer), for the paper's numbers beside ours");
  for (const auto& p : s.paper_names)
    if (!p.empty() && !paper_table1().count(p)) t.fail("paper", "'" + p + "' is not one of apple, milk, jam, raisins, creamer");
  s.eval_samples = std::size_t(t.integer("eval_samples", 20000, "ground-truth surface samples for the metrics", 100, 10000000));
  return [s](ExperimentContext& ctx) {
    Fig2Panels fig2;
    ctx.run_trials(ctx.all_trials(s.inputs), [&](const TrialSpec& trial) { return table1_trial(ctx, s, trial, fig2); });
    for (const auto& [object, by_input] : fig2.panels) {
      std::vector<Image<report::Rgb>> panels;
      std::vector<std::string> names;
      for (const char* input : {"plain", "symmetry"})
        if (by_input.count(input)) panels.push_back(by_input.at(input)), names.push_back(input);
      ctx.add_figure("Figures", report::side_by_side(panels), fmt::format("table1_{}_{}.png", object, ctx.locations.front()),
                     fmt::format("{} at {} (like the paper's Fig. 2): the superquadric (orange) over the truth (green) "
                                 "fitted to the observed points (blue){}; panels: {}",
                                 object, ctx.locations.front(),
                                 by_input.count("symmetry") ? " and, right, with the mirrored points (magenta)" : "",
                                 fmt::join(names, ", ")));
    }
    using results::summarize;
    for (const auto& input : s.inputs) {
      std::vector<TrialRecord> subset;
      for (const auto& r : ctx.records)
        if (r.text("input") == input) subset.push_back(r);
      for (const char* metric : {"accuracy_mm", "completeness_mm", "chamfer_l1_mm", "fscore_5mm"}) {
        auto e = summarize(subset, input, metric, "mean");
        if (e.count) ctx.summaries.push_back(e);
        auto all = summarize(subset, input + "-completed", metric, "mean", results::SummaryRows::kCompleted);
        if (all.count) ctx.summaries.push_back(all);
      }
      std::size_t suspect = 0;
      for (const auto& r : subset) suspect += r.status == "suspect";
      ctx.summaries.push_back({input, "suspect_trials", "value", double(suspect), subset.size()});
      auto e = summarize(subset, input, "fit_ms", "median");
      if (e.count) ctx.summaries.push_back(e);
    }
    SplitTables split;
    split.variant_of = [](const TrialRecord& r) { return r.text("input"); };
    split.variants = s.inputs;
    if (std::count(s.inputs.begin(), s.inputs.end(), "symmetry") && std::count(s.inputs.begin(), s.inputs.end(), "plain"))
      split.difference = std::make_pair(std::string("symmetry"), std::string("plain"));
    const std::string halves = split_tables(ctx, split);
    ctx.write_output("table1.csv", results::to_csv(ctx.records, split_columns(ctx, kColumns)));
    ctx.write_output("table1.md", markdown(ctx, s) + halves);
  };
}

}  // namespace

Experiment table1_experiment() {
  return {"table1", "the paper's Table I: superquadric fit time with and without symmetry mirroring at P1-P5, "
          "with accuracy and completeness", true, prepare_table1};
}

}  // namespace symgrasp::app
