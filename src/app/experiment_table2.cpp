// Experiment `table2` (the paper's §V-B and Table II): objects at table locations among clutter,
// seen by the simulated Kinect, completed by the extrusion pipeline or by symmetry mirroring + a
// superquadric, grasps planned on the completion for the LWA3 arm, then executed in simulation on
// the ground truth with calibration noise. Per cell (object, location, method, scene) the scene is
// perceived, completed and planned once; each of `executions` draws a random feasible start, runs
// the eq. 4 manipulability search and executes the result with its own calibration error.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "app/experiments.hpp"
#include "app/figures.hpp"
#include "app/judges.hpp"
#include "app/sim_config.hpp"
#include "grasp/grasp.hpp"
#include "pipeline/pipeline.hpp"

namespace symgrasp::app {
namespace {

using results::TrialRecord;

const std::vector<std::string> kColumns{
    "object", "paper_object", "location", "method", "trial", "execution", "judge", "sigma_scale", "kind", "points",
    "completed_x_mm", "completed_y_mm", "completed_z_mm", "hollow", "completion_status", "completion_reason",
    "grasps", "seeds", "candidates", "rejected", "success", "failure", "width_mm", "moment_arm_mm", "mu_closure",
    "rise_mm", "approach_displacement_mm", "physics_ms", "manipulability_initial",
    "manipulability_final", "search_moves", "completion_ms", "plan_ms", "search_ms"};

/// The paper's Table II (3 trials per object and location): success % and grasp counts.
struct PaperCell {
  double extrusion_success, superquadric_success;
  int extrusion_grasps, superquadric_grasps;
};
const std::map<std::string, std::map<std::string, PaperCell>>& paper_table2() {
  static const std::map<std::string, std::map<std::string, PaperCell>> t = {
      {"creamer", {{"B4", {100, 100, 1040, 11}}, {"C3", {0, 100, 800, 7}}, {"C4", {100, 100, 1270, 10}}}},
      {"dove", {{"B4", {100, 100, 900, 11}}, {"C3", {0, 100, 400, 3}}, {"C4", {100, 100, 320, 5}}}},
      {"roll", {{"B4", {0, 0, 1200, 7}}, {"C3", {0, 66, 2200, 1}}, {"C4", {100, 0, 800, 5}}}},
      {"micro", {{"B4", {100, 100, 640, 11}}, {"C3", {0, 100, 800, 7}}, {"C4", {100, 100, 1020, 13}}}},
  };
  return t;
}

struct Table2Settings {
  sim::KinectCamera camera;
  sim::SensorOptions sensor;
  perception::PerceptionOptions perception;
  pipeline::CompletionSpec completion;  // the method is set per cell
  std::vector<ClutterSpec> clutter;
  std::vector<std::string> methods, paper_names;
  int executions = 20;
  std::vector<double> sigma_scales{1.0};
  grasp::PlannerOptions planner;
  grasp::SearchOptions search;
  grasp::ExecutionOptions execution;
  double clutter_margin = 0.005;
  /// How each execution is judged (one row per execution and judge, docs/CONFIG.md): physics (a
  /// lift on MuJoCo), geometric (the contact rules of grasp::execute_grasp), force-closure (at μ 0.5).
  std::vector<std::string> judges = judge_names();
  physics::PhysicsOptions physics;
  double closure_friction = 0.5;  ///< μ at which the force-closure judge counts a success
};

bool has(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

/// The columns every row of a cell carries: object, the paper's object, location, method, trial.
TrialRecord cell_record(const Table2Settings& s, const LoadedObject& target, const TrialSpec& t) {
  TrialRecord base;
  base.set("object", target.spec.full_name());
  base.set("paper_object", t.object < s.paper_names.size() ? s.paper_names[t.object] : "");
  base.set("location", t.location);
  base.set("method", t.variant);
  base.set("trial", t.trial);
  return base;
}

/// The cell's scene: the target at its location (Scene::objects[0]) and the clutter, less any
/// clutter standing on the target's own cell.
sim::Scene cell_scene(const Table2Settings& s, const LoadedObject& target, const TableLocation& location,
                      const std::vector<LoadedObject>& clutter) {
  sim::Scene scene;
  scene.add(target.spec.full_name(), target.mesh.mesh, location);
  for (std::size_t i = 0; i < clutter.size(); ++i) {
    if ((s.clutter[i].location.xy - location.xy).norm() < 0.05) continue;
    scene.add(clutter[i].spec.full_name(), clutter[i].mesh.mesh, s.clutter[i].location, true);
  }
  return scene;
}

/// The completion's columns: times, kind, verdict, its world-axis extents (a first look at the
/// fit's size) and whether it is hollow.
void set_completion_columns(TrialRecord& base, const pipeline::Completion& completed) {
  base.set("completion_ms", completed.times.total_ms);
  base.set("kind", pipeline::KindToString(completed.kind));
  base.set("completion_status", pipeline::StatusToString(completed.status));
  base.set("completion_reason", completed.reason);
  const Vec3 extent = bounding_box(completed.mesh.vertices).extents();
  base.set("completed_x_mm", extent.x() * 1e3);
  base.set("completed_y_mm", extent.y() * 1e3);
  base.set("completed_z_mm", extent.z() * 1e3);
  base.set("hollow", completed.hollow);
}

/// What planning sees around the target: the perceived table and each other perceived object as
/// its clutter_box (the meshes the obstacles point to are owned here).
struct PlannedObstacles {
  grasp::Obstacles obstacles;
  std::vector<std::unique_ptr<grasp::CollisionMesh>> clutter;
};

/// The obstacles planning sees: the perceived table and every perceived object but the target.
PlannedObstacles planned_obstacles(const perception::Perception& seen, const View* view, double clutter_margin) {
  PlannedObstacles p;
  p.obstacles.table_z = -view->table.offset / view->table.normal.z();
  for (const auto& o : seen.objects) {
    if (&o.view == view) continue;
    p.clutter.push_back(std::make_unique<grasp::CollisionMesh>(clutter_box(o.view.cloud, p.obstacles.table_z, clutter_margin)));
    p.obstacles.clutter.push_back(p.clutter.back().get());
  }
  return p;
}

/// The plan's columns: grasps, seeds, candidates, "verdict:count ..." of the candidates the planner
/// turned down, and the planning time.
void set_plan_columns(TrialRecord& base, const grasp::GraspPlan& plan) {
  base.set("grasps", plan.grasps.size());
  base.set("seeds", plan.seeds.size());
  base.set("candidates", plan.candidates);
  std::string rejected;
  for (std::size_t v = 1; v < plan.rejected.size(); ++v)
    if (plan.rejected[v])
      rejected += fmt::format("{}{}:{}", rejected.empty() ? "" : " ", grasp::to_string(grasp::Verdict(v)), plan.rejected[v]);
  base.set("rejected", rejected);
  base.set("plan_ms", plan.plan_ms);
}

/// What a cell's executions plan with: the planner and arm, the plan, the completion's family.
struct CellPlan {
  const grasp::GraspPlanner& planner;
  const grasp::ArmReach& arm;
  const grasp::GraspPlan& plan;
  const grasp::GraspFamily& family;
  /// Whether any grasp survived until the IK filter (else "no grasp" rather than "no IK").
  bool before_ik;
};

/// The cell's first execution (noise scale 0, execution 0) for the figures.
struct FirstExecution {
  std::optional<grasp::Grasp> grasp;              ///< as found by the search, judged by the first judge
  std::optional<physics::TrialOutcome> physics;  ///< its physics trial
  std::string outcome;                            ///< "lifted (judge)" or the failure
};

/// One execution: a random feasible start, the eq. 4 manipulability search from it, one calibration
/// error shared by every judge, and a row per judge; without a feasible start a failed row per judge.
void execute_once(const Table2Settings& s, const CellPlan& cell, const ExecutionJudge& judge,
                  const grasp::ExecutionOptions& eo, TrialRecord r, RandomStream& rng, bool first,
                  std::vector<TrialRecord>& rows, FirstExecution& first_execution) {
  Stopwatch search_clock;
  const auto start = grasp::random_start(cell.plan, cell.arm, s.planner.steps, rng);
  if (!start) {
    for (const auto& name : s.judges) {
      TrialRecord j = r;
      j.set("judge", name);
      j.set("success", 0.0);
      j.set("failure", cell.before_ik ? "no reachable grasp (no IK)" : "no grasp");
      rows.push_back(j);
    }
    return;
  }
  const grasp::Grasp& seed = cell.plan.seeds.at(std::size_t(start->grasp.family));
  const grasp::SearchResult found =
      grasp::optimize_manipulability(cell.planner, cell.family, seed, start->grasp, start->solution, s.search);
  r.set("search_ms", search_clock.elapsed_ms());
  r.set("manipulability_initial", found.manipulability_initial);
  r.set("manipulability_final", found.manipulability_final);
  r.set("search_moves", found.moves);
  const Pose error = grasp::sample_calibration_error(rng, eo, found.grasp.centre);
  for (const auto& name : s.judges) {
    TrialRecord j = r;
    j.set("judge", name);
    const Judgement x = judge.judge(name, found.grasp, error);
    if (x.width) j.set("width_mm", *x.width * 1e3);
    if (x.moment_arm) j.set("moment_arm_mm", *x.moment_arm * 1e3);
    if (x.mu_closure) j.set("mu_closure", *x.mu_closure);
    if (x.physics) {
      j.set("rise_mm", x.physics->rise * 1e3);
      j.set("approach_displacement_mm", x.physics->approach_displacement * 1e3);
      j.set("physics_ms", x.physics->wall_ms);
      if (first) first_execution.physics = x.physics;
    }
    j.set("success", x.success ? 1.0 : 0.0);  // numeric, so that summaries average it
    j.set("failure", x.failure);
    if (x.void_trial) {
      j.status = "failed";
      j.reason = x.failure;
    }
    if (first && name == s.judges.front()) {
      first_execution.grasp = found.grasp;
      first_execution.outcome = fmt::format("{} ({})", x.success ? "lifted" : x.failure, name);
    }
    rows.push_back(j);
  }
}

/// Every execution of the cell: for each calibration noise scale, `executions` draws, each from its
/// own substream of the cell's "execution" stream. Returns the rows; `first_execution` gets the first.
std::vector<TrialRecord> execute_cell(ExperimentContext& ctx, const Table2Settings& s, const TrialSpec& t,
                                      const CellPlan& cell, const ExecutionJudge& judge, const TrialRecord& base,
                                      FirstExecution& first_execution) {
  std::vector<TrialRecord> rows;
  const RandomStream executions = ctx.stream(t, "execution");
  for (std::size_t k = 0; k < s.sigma_scales.size(); ++k) {
    grasp::ExecutionOptions eo = s.execution;
    eo.sigma_translation *= s.sigma_scales[k];
    eo.sigma_rotation *= s.sigma_scales[k];
    for (int e = 0; e < s.executions; ++e) {
      TrialRecord r = base;
      r.set("execution", e);
      r.set("sigma_scale", s.sigma_scales[k]);
      RandomStream rng = executions.substream(k * std::uint64_t(s.executions) + std::uint64_t(e));
      execute_once(s, cell, judge, eo, r, rng, k == 0 && e == 0, rows, first_execution);
    }
  }
  return rows;
}

/// The figure of the first execution on the physics engine: approached, closed, lifted.
void add_physics_figure(ExperimentContext& ctx, const Table2Settings& s, const TrialSpec& t, const LoadedObject& target,
                        const sim::Scene& scene, const TableLocation& location, const Mesh& truth_mesh,
                        const physics::TrialOutcome& first_physics) {
  std::vector<Image<report::Rgb>> panels;
  for (std::size_t stage : {std::size_t(1), std::size_t(2), std::size_t(3)}) {
    const physics::TrialOutcome::Frame& fr = first_physics.frames[stage];
    SceneFigure f;
    f.focus = Vec3(location.xy.x(), location.xy.y(), 0.5 * bounding_box(truth_mesh.vertices).extents().z() + 0.04);
    f.radius = 0.5 * bounding_box(truth_mesh.vertices).extents().maxCoeff() + 0.1;
    f.width = 640;
    f.height = 480;
    for (std::size_t i = 1; i < scene.objects.size(); ++i)
      f.meshes.emplace_back(transformed(scene.objects[i].mesh, scene.objects[i].world_T_object), colours::clutter);
    f.meshes.emplace_back(transformed(target.mesh.mesh, fr.world_T_object), colours::truth);
    for (const auto& b : grasp::gripper_boxes(s.planner.gripper, fr.world_T_tcp, std::max(0.0, fr.opening)))
      f.boxes.push_back({{b.world_T_box, b.half_extents}, colours::gripper});
    panels.push_back(render_scene(f));
  }
  ctx.add_figure("Physics trials", report::side_by_side(panels),
                 fmt::format("table2_{}_{}_{}_physics.png", target.spec.file_stem(), t.location, t.variant),
                 fmt::format("{} at {}, {}: the first execution on MuJoCo, approached, closed and lifted: {}",
                             target.spec.name, t.location, t.variant,
                             first_physics.success ? "lifted" : first_physics.failure));
}

/// The figure of the scene as planned: the completion over the truth, what was seen, the grasps
/// (at most 150 closing lines), the first execution's gripper.
void add_scene_figure(ExperimentContext& ctx, const Table2Settings& s, const TrialSpec& t, const LoadedObject& target,
                      const sim::Scene& scene, const TableLocation& location, const Mesh& truth_mesh,
                      const pipeline::Completion& completed, const View& view, const grasp::GraspPlan& plan,
                      const FirstExecution& first) {
  SceneFigure f;
  f.focus = Vec3(location.xy.x(), location.xy.y(), 0.5 * bounding_box(truth_mesh.vertices).extents().z());
  f.radius = 0.5 * bounding_box(truth_mesh.vertices).extents().maxCoeff() + 0.05;
  for (std::size_t i = 1; i < scene.objects.size(); ++i)
    f.meshes.emplace_back(transformed(scene.objects[i].mesh, scene.objects[i].world_T_object), colours::clutter);
  f.meshes.emplace_back(truth_mesh, colours::truth);
  f.meshes.emplace_back(completed.mesh, colours::completion);
  f.points.emplace_back(view.cloud.points, colours::observed);
  std::vector<std::pair<Vec3, Vec3>> closing;
  const std::size_t stride = std::max<std::size_t>(1, plan.grasps.size() / 150);
  for (std::size_t i = 0; i < plan.grasps.size(); i += stride)
    closing.emplace_back(plan.grasps[i].contacts[0], plan.grasps[i].contacts[1]);
  f.lines.emplace_back(closing, colours::grasp_lines);
  if (first.grasp)
    for (const auto& b : grasp::gripper_boxes(s.planner.gripper, first.grasp->world_T_tcp(), first.grasp->opening))
      f.boxes.push_back({{b.world_T_box, b.half_extents}, colours::gripper});
  ctx.add_figure("Scenes", render_scene(f), fmt::format("table2_{}_{}_{}.png", target.spec.file_stem(), t.location, t.variant),
                 fmt::format("{} at {}, {}: completion (orange) over the truth (green), observed points (blue), "
                             "{} grasps (green lines, at most 150 drawn), the first execution's grasp (dark): {}",
                             target.spec.name, t.location, t.variant, plan.grasps.size(), first.outcome));
}

/// One cell: perceive, complete, plan once; then every execution. Returns the execution rows (or
/// one failed row).
std::vector<TrialRecord> table2_cell(ExperimentContext& ctx, const Table2Settings& s,
                                     const std::vector<LoadedObject>& clutter, const TrialSpec& t) {
  const LoadedObject& target = ctx.objects[t.object];
  const std::string& method = t.variant;
  TrialRecord base = cell_record(s, target, t);
  auto failed = [&](const std::string& reason) {
    TrialRecord r = base;
    r.status = "failed";
    r.reason = reason;
    return std::vector<TrialRecord>{r};
  };
  const TableLocation location = table_location(t.location);
  const sim::Scene scene = cell_scene(s, target, location, clutter);
  const sim::RayCaster caster(scene);
  // The stream keys have no variant: both methods see the same frame and the same calibration errors.
  const sim::SensorFrame frame = sim::simulate_frame(caster, s.camera, s.sensor, ctx.stream(t, "sensor"));
  const perception::Perception seen =
      perception::perceive(frame.depth, s.camera.intrinsics, s.camera.world_T_camera, s.perception);
  const View* view = object_view(seen, frame.clean.object_id, 1);  // Scene::objects[0]
  if (!view) return failed("perception found no cluster on the object");
  base.set("points", view->cloud.size());

  pipeline::CompletionSpec spec = s.completion;
  spec.method = method == "superquadric" ? pipeline::Method::kSuperquadricSymmetry : pipeline::Method::kExtrusion;
  const pipeline::Completion completed = pipeline::complete(*view, view->table, spec);
  if (!completed.completed_shape()) return failed("completion: " + completed.reason);
  set_completion_columns(base, completed);
  // The completion as planned on, for figures and for a look at what the planner saw.
  io::write_mesh_ply(completed.mesh, ctx.out_dir() / "completions" /
                                         fmt::format("{}_{}_{}_t{}.ply", target.spec.file_stem(), t.location, method, t.trial));

  // Planning sees the perceived table and the perceived clutter; execution the truth.
  const PlannedObstacles obstacles = planned_obstacles(seen, view, s.clutter_margin);
  const grasp::ArmReach arm;
  const grasp::GraspPlanner planner(completed.mesh, obstacles.obstacles, s.planner, &arm);
  RandomStream plan_rng = ctx.stream(t, "grasp");
  const grasp::GraspPlan plan = plan_on_completion(planner, completed, plan_rng);
  set_plan_columns(base, plan);

  const Mesh truth_mesh = transformed(target.mesh.mesh, scene.objects[0].world_T_object);  // for the figures
  const std::size_t before_ik = plan.grasps.size() + plan.rejected[std::size_t(grasp::Verdict::kNoIk)];
  std::vector<std::pair<Mesh, Pose>> true_clutter;
  for (std::size_t i = 1; i < scene.objects.size(); ++i)
    true_clutter.emplace_back(scene.objects[i].mesh, scene.objects[i].world_T_object);
  const ExecutionJudge judge(s.judges, target.spec, target.mesh.mesh, scene.objects[0].world_T_object, true_clutter,
                             s.planner.gripper, s.execution, s.physics, s.closure_friction);
  const CellPlan cell{planner, arm, plan, completed.family, before_ik != 0};
  FirstExecution first;
  first.outcome = before_ik ? "no reachable grasp (no IK)" : "no grasp";
  std::vector<TrialRecord> rows = execute_cell(ctx, s, t, cell, judge, base, first);
  if (ctx.report() && t.trial == 0 && first.physics && first.physics->frames.size() >= 4)
    add_physics_figure(ctx, s, t, target, scene, location, truth_mesh, *first.physics);
  if (ctx.report() && t.trial == 0)
    add_scene_figure(ctx, s, t, target, scene, location, truth_mesh, completed, *view, plan, first);
  return rows;
}

/// Wilson score interval of a binomial proportion (95 %: z = 1.96).
std::pair<double, double> wilson(double successes, double n, double z = 1.96) {
  if (n <= 0) return {std::nan(""), std::nan("")};
  const double p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

struct CellStats {
  int executions = 0, successes = 0, failed_rows = 0;
  double grasps = std::nan("");
};

CellStats cell_stats(const ExperimentContext& ctx, const std::string& object, const std::string& location,
                     const std::string& method, double scale, const std::string& judge) {
  CellStats c;
  double grasps = 0;
  int scenes = 0;
  for (const auto& r : ctx.records) {
    if (r.text("object") != object || r.text("location") != location || r.text("method") != method) continue;
    if (r.status != "ok") {
      ++c.failed_rows;
      continue;
    }
    if (r.text("judge") != judge) continue;
    if (std::abs(r.number("sigma_scale") - scale) > 1e-12) continue;
    ++c.executions;
    c.successes += r.number("success") == 1.0;
    if (r.number("execution") == 0) grasps += r.number("grasps"), ++scenes;
  }
  if (scenes) c.grasps = grasps / scenes;
  return c;
}

/// The table's cells, (object index, location) with each object at each location, and the header
/// naming them by the paper's object where one is given.
struct Table2Cells {
  std::vector<std::string> header{"", "method"};
  std::vector<std::pair<std::size_t, std::string>> cells;
};

/// Every object at every location, in the table's column order.
Table2Cells table2_cells(const ExperimentContext& ctx, const Table2Settings& s) {
  Table2Cells t;
  for (std::size_t o = 0; o < ctx.objects.size(); ++o)
    for (const auto& loc : ctx.locations) {
      const std::string paper = o < s.paper_names.size() ? s.paper_names[o] : "";
      t.header.push_back(fmt::format("{} {}", paper.empty() ? ctx.objects[o].spec.name : paper, loc));
      t.cells.emplace_back(o, loc);
    }
  return t;
}

/// The paper's cell for object `o` at `loc`, nullptr where the paper has none.
const PaperCell* paper_cell(const Table2Settings& s, std::size_t o, const std::string& loc) {
  if (o >= s.paper_names.size()) return nullptr;
  const auto it = paper_table2().find(s.paper_names[o]);
  if (it == paper_table2().end()) return nullptr;
  const auto jt = it->second.find(loc);
  return jt == it->second.end() ? nullptr : &jt->second;
}

/// Our row of the table for one method and judge: success % [Wilson interval] per cell, or the
/// grasps planned per scene.
std::vector<std::string> our_row(const ExperimentContext& ctx, const Table2Cells& t, const std::string& method,
                                 const std::string& judge, bool success_rows, double scale) {
  std::vector<std::string> ours{success_rows ? "Success (" + judge + ")" : "Grasps", method};
  for (const auto& [o, loc] : t.cells) {
    const CellStats c = cell_stats(ctx, ctx.objects[o].spec.full_name(), loc, method, scale, judge);
    if (success_rows) {
      if (c.executions) {
        const auto [lo, hi] = wilson(c.successes, c.executions);
        ours.push_back(fmt::format("{:.0f} % [{:.0f}–{:.0f}]", 100.0 * c.successes / c.executions, 100 * lo, 100 * hi));
      } else {
        ours.push_back(c.failed_rows ? "failed" : "–");
      }
    } else {
      ours.push_back(results::format_number(c.grasps, 0));
    }
  }
  return ours;
}

/// The paper's row for one method: its success % or grasp count per cell.
std::vector<std::string> paper_row(const Table2Settings& s, const Table2Cells& t, const std::string& method,
                                   bool success_rows) {
  std::vector<std::string> paper{"", method + " (paper)"};
  for (const auto& [o, loc] : t.cells) {
    const PaperCell* p = paper_cell(s, o, loc);
    if (success_rows)
      paper.push_back(p ? fmt::format("{:.0f} %", method == "extrusion" ? p->extrusion_success : p->superquadric_success) : "–");
    else
      paper.push_back(p ? std::to_string(method == "extrusion" ? p->extrusion_grasps : p->superquadric_grasps) : "–");
  }
  return paper;
}

/// The rows of Table II: success per method and judge, then grasps per method, each followed by the
/// paper's row where paper objects are given.
std::vector<std::vector<std::string>> table2_rows(const ExperimentContext& ctx, const Table2Settings& s,
                                                  const Table2Cells& t, double scale) {
  std::vector<std::vector<std::string>> rows;
  for (const char* what : {"success", "grasps"}) {
    for (const auto& method : s.methods) {
      const bool success_rows = what == std::string("success");
      // Success: one row per judge; grasps: planned once per scene, the same for every judge.
      const std::vector<std::string> judges = success_rows ? s.judges : std::vector<std::string>{s.judges.front()};
      for (const auto& judge : judges) rows.push_back(our_row(ctx, t, method, judge, success_rows, scale));
      if (s.paper_names.empty()) continue;
      rows.push_back(paper_row(s, t, method, success_rows));
    }
  }
  return rows;
}

/// The heading and the paragraph explaining the judges, the interval and the noise.
std::string table2_intro(const ExperimentContext& ctx, const Table2Settings& s, double scale) {
  return fmt::format(
      "# Table II: grasping household objects ({})\n\n"
      "Success per judge: physics (the true object lifted 10 cm and held 1 s on MuJoCo, hand and fingers "
      "simulated from the pre-grasp on), geometric (no contact while approaching, both jaws on the object within "
      "the friction cone, gravity's lever under 15 mm), force-closure (the two contacts where the jaws meet the true "
      "surface antipodal at μ 0.5; the approach is not judged); the same calibration error for all three. "
      "Share of executions that succeed, with the 95 % Wilson interval "
      "({} executions per cell, calibration noise σ = {:.1f} mm and {:.1f}°; each execution starts the eq. 4 search "
      "from a random feasible grasp). Grasps: grasps after collision, aperture and IK filtering, planned once per "
      "scene. The paper: 3 trials per object and location on the real robot. Seed {}.\n\n",
      ctx.name(), s.executions, 1e3 * s.execution.sigma_translation * scale,
      s.execution.sigma_rotation * scale * 180 / kPi, ctx.seed());
}

/// The page's chart: success per cell and method with intervals, grasp counts above the bars, the
/// paper's in grey.
void add_success_chart(ExperimentContext& ctx, const Table2Settings& s, const Table2Cells& t, double scale) {
  report::BarChart chart;
  chart.title = "Table II: success per object and location";
  chart.y_label = "success (%)";
  chart.y_min = 0.0;
  chart.y_max = 100.0;
  for (std::size_t c = 2; c < t.header.size(); ++c) chart.groups.push_back(t.header[c]);
  for (const auto& method : s.methods)
    for (const auto& judge : s.judges) {
      chart.series.push_back(method + ", " + judge);
      std::vector<double> v;
      std::vector<report::Interval> iv;
      std::vector<std::string> labels;
      for (const auto& [o, loc] : t.cells) {
        const CellStats c = cell_stats(ctx, ctx.objects[o].spec.full_name(), loc, method, scale, judge);
        const auto [lo, hi] = wilson(c.successes, c.executions);
        v.push_back(c.executions ? 100.0 * c.successes / c.executions : std::nan(""));
        iv.push_back({100 * lo, 100 * hi});
        labels.push_back(std::isnan(c.grasps) ? "" : results::format_number(c.grasps, 0));
      }
      chart.values.push_back(v);
      chart.intervals.push_back(iv);
      chart.labels.push_back(labels);
    }
  if (!s.paper_names.empty())
    for (const auto& method : s.methods) {
      chart.series.push_back(method + " (paper)");
      std::vector<double> v;
      for (const auto& [o, loc] : t.cells) {
        const PaperCell* p = paper_cell(s, o, loc);
        v.push_back(p ? (method == "extrusion" ? p->extrusion_success : p->superquadric_success) : std::nan(""));
      }
      chart.values.push_back(v);
      chart.intervals.push_back(std::vector<report::Interval>(v.size()));
      chart.labels.push_back(std::vector<std::string>(v.size()));
    }
  chart.width = 1400;
  ctx.add_figure("Table II", report::bar_chart(chart), "table2_success.png",
                 "Success per cell with 95 % Wilson intervals; our grasp counts above the bars; the paper's "
                 "success (3 trials per cell) beside ours.");
}

/// The section "Why executions failed": per method and judge, each failure and how often (a failed
/// trial counted once, under the first judge).
std::string failure_reasons_section(ExperimentContext& ctx, const Table2Settings& s) {
  std::string md = "\n## Why executions failed\n\n";
  std::vector<std::vector<std::string>> reasons;
  for (const auto& method : s.methods)
    for (const auto& judge : s.judges) {
      std::map<std::string, int> count;
      for (const auto& r : ctx.records)
        if (r.text("method") == method) {
          if (r.status != "ok") {
            if (judge == s.judges.front()) ++count["trial failed: " + r.reason];
          } else if (r.text("judge") == judge && !r.text("failure").empty()) {
            ++count[r.text("failure")];
          }
        }
      for (const auto& [why, n] : count) reasons.push_back({method, judge, why, std::to_string(n)});
    }
  md += results::markdown_table({"method", "judge", "failure", "executions"}, reasons);
  ctx.add_table("Table II", "Why executions failed, per judge.", {"method", "judge", "failure", "executions"}, reasons);
  return md;
}

/// The section "Success against calibration noise": per noise scale, each method and judge's
/// success over all cells together with its Wilson interval.
std::string calibration_sweep_section(ExperimentContext& ctx, const Table2Settings& s, const Table2Cells& t) {
  using results::format_number;
  std::string md = "\n## Success against calibration noise\n\n";
  std::vector<std::vector<std::string>> sweep;
  for (double k : s.sigma_scales) {
    std::vector<std::string> row{format_number(1e3 * s.execution.sigma_translation * k, 1),
                                 format_number(s.execution.sigma_rotation * k * 180 / kPi, 1)};
    for (const auto& method : s.methods)
      for (const auto& judge : s.judges) {
        int n = 0, ok = 0;
        for (const auto& [o, loc] : t.cells) {
          const CellStats c = cell_stats(ctx, ctx.objects[o].spec.full_name(), loc, method, k, judge);
          n += c.executions;
          ok += c.successes;
        }
        const auto [lo, hi] = wilson(ok, n);
        row.push_back(n ? fmt::format("{:.0f} % [{:.0f}–{:.0f}]", 100.0 * ok / n, 100 * lo, 100 * hi) : "–");
      }
    sweep.push_back(row);
  }
  std::vector<std::string> h{"σ translation (mm)", "σ rotation (deg)"};
  for (const auto& m : s.methods)
    for (const auto& judge : s.judges) h.push_back(m + ", " + judge);
  md += results::markdown_table(h, sweep);
  ctx.add_table("Calibration sweep", "Success against calibration noise, all cells together.", h, sweep);
  return md;
}

/// table2.md, and the same tables and the success chart on the page.
std::string markdown(ExperimentContext& ctx, const Table2Settings& s) {
  const double scale = s.sigma_scales.front();
  const Table2Cells t = table2_cells(ctx, s);
  const std::vector<std::vector<std::string>> rows = table2_rows(ctx, s, t, scale);
  std::string md = table2_intro(ctx, s, scale);
  md += results::markdown_table(t.header, rows);
  ctx.add_table("Table II", "Success with 95 % Wilson intervals and grasp counts, the paper's beside ours (table2.md).",
                t.header, rows);
  if (ctx.report()) add_success_chart(ctx, s, t, scale);
  md += failure_reasons_section(ctx, s);
  if (s.sigma_scales.size() > 1) md += calibration_sweep_section(ctx, s, t);
  return md;
}

/// The section `table2`: methods, the paper's objects, executions per cell, the clutter margin and
/// the judges, each checked.
void read_table2_section(const io::ConfigSection& config, Table2Settings& s) {
  const io::ConfigSection t = config.section("table2", "options of the Table II experiment");
  s.methods = t.strings("methods", {"extrusion", "superquadric"}, "completion methods: extrusion and/or superquadric");
  for (const auto& m : s.methods)
    if (m != "extrusion" && m != "superquadric") t.fail("methods", "'" + m + "' is not one of extrusion, superquadric");
  s.paper_names = t.strings("paper", {}, "the paper's object each config object stands in for, in order "
                            "(creamer, dove, roll, micro), for the paper's numbers beside ours");
  for (const auto& p : s.paper_names)
    if (!p.empty() && !paper_table2().count(p)) t.fail("paper", "'" + p + "' is not one of creamer, dove, roll, micro");
  s.executions = int(t.integer("executions", 20, "simulated executions per planned scene, each with its own "
                               "calibration error and search start", 1, 100000));
  s.clutter_margin = t.number("clutter_margin", s.clutter_margin, "perceived clutter is planned around as its box "
                              "grown by this, m", 0.0, 0.1);
  s.judges = t.strings("judges", s.judges, "how each execution is judged: physics (a MuJoCo lift), geometric (the "
                       "contact rules), force-closure (antipodal contacts at mu 0.5); one row per execution and judge");
  if (s.judges.empty()) t.fail("judges", "expected at least one of physics, geometric, force-closure");
  for (std::size_t i = 0; i < s.judges.size(); ++i) {
    if (!has(judge_names(), s.judges[i])) t.fail("judges", "'" + s.judges[i] + "' is not one of physics, geometric, force-closure");
    for (std::size_t j = 0; j < i; ++j)
      if (s.judges[j] == s.judges[i]) t.fail("judges", "'" + s.judges[i] + "' appears twice");
  }
}

/// The section `grasp`: the gripper, the planner's checks and its lattice (grasp::FamilySteps: δφ,
/// δα and the δψ of the IK filter and the eq. 4 search); execution checks friction and the
/// approach as planning does.
void read_grasp_section(const io::ConfigSection& config, Table2Settings& s) {
  const io::ConfigSection g = config.section("grasp", "the gripper and the grasp planner (docs/CONVENTIONS.md §12)");
  grasp::GripperGeometry& gr = s.planner.gripper;
  gr.max_aperture = g.number("max_aperture", gr.max_aperture, "largest jaw opening, m (Schunk: 0.07)", 0.005, 1.0);
  gr.opening_margin = g.number("opening_margin", gr.opening_margin, "the jaws open to the planned width plus this, m", 0.0, 0.2);
  gr.finger_length = g.number("finger_length", gr.finger_length, "finger length along the approach, m", 0.005, 0.5);
  gr.finger_thickness = g.number("finger_thickness", gr.finger_thickness, "finger thickness along the closing direction, m", 0.001, 0.1);
  gr.finger_width = g.number("finger_width", gr.finger_width, "finger width across, m", 0.001, 0.2);
  gr.tip_depth = g.number("tip_depth", gr.tip_depth, "fingertips past the grasp centre along the approach, m", 0.0, 0.2);
  gr.palm_depth = g.number("palm_depth", gr.palm_depth, "palm depth along the approach, m", 0.001, 0.5);
  gr.palm_width = g.number("palm_width", gr.palm_width, "palm width across, m", 0.001, 0.5);
  s.planner.check.friction = g.number("friction", s.planner.check.friction, "Coulomb friction coefficient of the contacts", 0.0, 10.0);
  s.planner.check.approach_sweep = g.number("approach_sweep", s.planner.check.approach_sweep,
                                            "the gripper approaches from this far back, m", 0.0, 1.0);
  s.planner.check.max_moment_arm = g.number("max_moment_arm", s.planner.check.max_moment_arm,
      "reject grasps whose contact axis passes farther than this from the completion's centre of mass, m "
      "(negative: no check)", -1.0, 1.0);
  s.planner.steps.delta_phi = g.number("delta_phi_deg", 5.0, "family step about a rotational axis, deg", 0.1, 90.0) * kPi / 180;
  s.planner.steps.delta_alpha = g.number("delta_alpha", s.planner.steps.delta_alpha, "family step along an axis, m", 1e-4, 0.5);
  s.planner.sites = int(g.integer("sites", s.planner.sites, "approach sites in the seed slice of the shape "
                                  "(one δφ sector, the δα slab and the caps; all of a superquadric)", 1, 1000000));
  s.planner.closing_directions = int(g.integer("closing_directions", s.planner.closing_directions,
                                               "closing directions per approach over 180°", 1, 360));
  s.planner.depths = g.numbers("depths", s.planner.depths, "grasp centre depths below the approach site, m");
  if (s.planner.depths.empty()) g.fail("depths", "expected at least one depth");
  s.planner.steps.delta_psi = g.number("delta_psi_deg", 5.0, "arm-angle step of the IK filter and the eq. 4 search, deg",
                                       0.1, 90.0) * kPi / 180;
  // The real contacts follow the planned rules; the pivot lever is the truth's own (execution.max_moment_arm).
  s.execution.contact.friction = s.planner.check.friction;
  s.execution.contact.approach_sweep = s.planner.check.approach_sweep;
}

/// The sections `execution` (calibration noise, the pivot lever, the noise sweep) and `physics`
/// (the physics judge), read in the order their keys are documented.
void read_execution_sections(const io::ConfigSection& config, Table2Settings& s) {
  const io::ConfigSection x = config.section("execution", "simulated execution on the ground truth");
  s.execution.sigma_translation = x.number("sigma_translation", s.execution.sigma_translation,
                                           "calibration error, per axis, m", 0.0, 1.0);
  s.execution.sigma_rotation = x.number("sigma_rotation_deg", 2.0, "calibration error about a random axis, deg", 0.0, 90.0) * kPi / 180;
  s.execution.contact.max_moment_arm = x.number("max_moment_arm", s.execution.contact.max_moment_arm,
                                        "gravity's lever about the contact axis before the object pivots out, m", 0.0, 1.0);
  // The physics judge's parameters are fixed from physical values and the known-answer tests
  // (physics::PhysicsOptions); these keys exist for sensitivity studies, not for tuning Table II.
  const io::ConfigSection ph = config.section("physics", "the physics judge (sensitivity studies; defaults fixed)");
  s.physics.friction = ph.number("friction", s.physics.friction, "sliding friction of every contact", 0.01, 5.0);
  s.physics.torsional_friction = ph.number("torsional_friction", s.physics.torsional_friction,
                                           "torsional friction of the pads, m", 0.0, 0.05);
  s.physics.finger_force = ph.number("finger_force", s.physics.finger_force, "force limit of each finger, N", 1.0, 1000.0);
  s.physics.timestep = ph.number("timestep", s.physics.timestep, "simulation time step, s", 1e-4, 0.01);
  s.physics.object_density = ph.number("object_density", s.physics.object_density,
                                       "density of the object where its mass is not known, kg/m^3", 10.0, 20000.0);
  s.sigma_scales = x.numbers("sigma_scales", {1.0}, "calibration noise multipliers (a sweep: one row set per value)");
  if (s.sigma_scales.empty()) x.fail("sigma_scales", "expected at least one value");
  for (double k : s.sigma_scales)
    if (!(k >= 0.0)) x.fail("sigma_scales", "expected values >= 0");
}

/// The run's summaries at the first noise scale: per method and judge the success rate; per method
/// (from the first judge's rows, one per execution) the final manipulability, the median grasps,
/// planning and completion times, and with a physics judge its median time.
void summarize_table2(ExperimentContext& ctx, const Table2Settings& s) {
  for (const auto& method : s.methods) {
    std::map<std::string, std::vector<TrialRecord>> by_judge;
    for (const auto& r : ctx.records)
      if (r.text("method") == method && std::abs(r.number("sigma_scale") - s.sigma_scales.front()) < 1e-12)
        by_judge[r.text("judge")].push_back(r);
    for (const auto& judge : s.judges) {
      auto e = results::summarize(by_judge[judge], method + "/" + judge, "success", "mean");
      if (e.count) ctx.summaries.push_back(e);
    }
    const std::vector<TrialRecord>& subset = by_judge[s.judges.front()];
    auto e = results::summarize(subset, method, "manipulability_final", "mean");
    if (e.count) ctx.summaries.push_back(e);
    for (const char* metric : {"grasps", "plan_ms", "completion_ms"}) {
      auto m = results::summarize(subset, method, metric, "median");
      if (m.count) ctx.summaries.push_back(m);
    }
    if (has(s.judges, "physics")) {
      auto p = results::summarize(by_judge["physics"], method, "physics_ms", "median");
      if (p.count) ctx.summaries.push_back(p);
    }
  }
}

/// Reads every key of Table II (sensor, perception, completion, clutter, table2, grasp, execution,
/// physics) and returns the work: the cells, the summaries, table2.csv and table2.md.
std::function<void(ExperimentContext&)> prepare_table2(const io::ConfigSection& config) {
  Table2Settings s;
  s.camera = read_camera(config);
  s.sensor = read_sensor(config);
  s.perception = read_perception(config);
  s.completion = pipeline::read_completion_spec(config);
  s.clutter = read_clutter(config);
  read_table2_section(config, s);
  read_grasp_section(config, s);
  read_execution_sections(config, s);

  return [s](ExperimentContext& ctx) {
    const std::vector<LoadedObject> clutter = load_clutter(s.clutter, *ctx.resolver, ctx.out_dir() / "meshes");
    ctx.run_trials_multi(ctx.all_trials(s.methods), [&](const TrialSpec& t) {
      try {
        return table2_cell(ctx, s, clutter, t);
      } catch (const std::exception& e) {  // keep the method so that the tables place the row
        TrialRecord r;
        r.set("method", t.variant);
        r.status = "failed";
        r.reason = e.what();
        return std::vector<TrialRecord>{r};
      }
    });
    summarize_table2(ctx, s);
    ctx.write_output("table2.csv", results::to_csv(ctx.records, kColumns));
    ctx.write_output("table2.md", markdown(ctx, s));
  };
}

}  // namespace

Experiment table2_experiment() {
  return {"table2", "the paper's Table II: grasps planned on extrusion and superquadric completions among clutter, "
          "executed in simulation with calibration noise", true, prepare_table2};
}

}  // namespace symgrasp::app
