// `bench grasp`: grasps for a given mesh, standing at a table location, as JSON. The mesh is
// imported and normalized like any dataset mesh (docs/CONVENTIONS.md §6), placed at the location,
// and planned on as if it were a completion: with a rotational or linear family about a given
// axis, or without one. With the arm, each grasp is IK-filtered and the eq. 4 search runs from a
// random feasible start.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include "app/app.hpp"
#include "app/exit_codes.hpp"
#include "app/measures.hpp"
#include "grasp/grasp.hpp"
#include "app/judges.hpp"

namespace symgrasp::app {
namespace {

using results::Json;

Json vec_json(const Vec3& v) { return Json(Json::Array{v.x(), v.y(), v.z()}); }

Json grasp_json(const grasp::Grasp& g) {
  Json j = Json::object();
  j["centre_m"] = vec_json(g.centre);
  j["approach"] = vec_json(g.approach);
  j["closing"] = vec_json(g.closing);
  j["width_m"] = g.width;
  j["opening_m"] = g.opening;
  j["contacts_m"] = Json(Json::Array{vec_json(g.contacts[0]), vec_json(g.contacts[1])});
  j["normals"] = Json(Json::Array{vec_json(g.normals[0]), vec_json(g.normals[1])});
  j["phi_rad"] = g.phi;
  j["alpha_m"] = g.alpha;
  j["family"] = g.family;
  return j;
}

/// The first `executions` grasps of the plan executed on the mesh itself (no calibration error),
/// each judged as Table II judges: one JSON object and one log line per execution and judge.
Json judge_grasps(const GraspOptions& options, const io::NormalizedMesh& loaded, const Pose& world_T_object,
                  const grasp::GraspPlan& plan, const grasp::PlannerOptions& planner) {
  io::ObjectSpec spec;  // a mesh from a file: its convex hull, where that passes the quality test
  spec.dataset = "file";
  spec.name = options.mesh.filename().string();
  const ExecutionJudge judge(options.judge == "all" ? judge_names() : std::vector<std::string>{options.judge}, spec,
                             loaded.mesh, world_T_object, {}, planner.gripper, grasp::ExecutionOptions{},
                             physics::PhysicsOptions{});
  Json all = Json::array();
  const std::size_t n = std::min<std::size_t>(std::size_t(options.executions), plan.grasps.size());
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& name : judge.judges()) {
      const Judgement x = judge.judge(name, plan.grasps[i], Pose::Identity());
      Json j = Json::object();
      j["grasp"] = i;
      j["judge"] = name;
      if (x.mu_closure) j["mu_closure"] = *x.mu_closure;
      if (x.physics) {
        j["rise_m"] = x.physics->rise;
        j["approach_displacement_m"] = x.physics->approach_displacement;
        j["physics_ms"] = x.physics->wall_ms;
      }
      j["success"] = x.success;
      j["failure"] = x.failure;
      spdlog::info("grasp {} ({}): {}", i, name, x.success ? "lifted" : x.failure);
      all.push_back(j);
    }
  return all;
}

/// The mesh of --mesh imported and normalized, standing at --location.
struct PlacedMesh {
  io::NormalizedMesh loaded;  ///< object frame
  Pose world_T_object;
  Mesh mesh;                  ///< world frame
};

/// Checks the options, imports the mesh and stands it at its location. InputError for a bad option,
/// a mesh that cannot be read, or one that encloses no volume (the planner needs its centre of mass).
PlacedMesh place_mesh(const GraspOptions& options) {
  if (options.family != "rotational" && options.family != "linear" && options.family != "none")
    throw InputError("--family '" + options.family + "' is not one of rotational, linear, none");
  if (options.axis_direction.norm() < 1e-9) throw InputError("--axis-direction must not be the zero vector");
  const TableLocation location = table_location(options.location);
  io::MeshImportOptions import;
  import.units = io::parse_length_unit(options.units);
  PlacedMesh p;
  p.loaded = io::load_mesh(options.mesh, import);
  for (const auto& w : p.loaded.warnings) spdlog::warn("{}: {}", options.mesh.string(), w);
  p.world_T_object = Pose::Identity();
  p.world_T_object.linear() = Eigen::AngleAxisd(location.yaw, Vec3::UnitZ()).toRotationMatrix();
  p.world_T_object.translation() = Vec3(location.xy.x(), location.xy.y(), 0.0);
  p.mesh = transformed(p.loaded.mesh, p.world_T_object);
  // An open sheet or a single triangle is not a solid.
  if (!(std::abs(signed_volume(p.mesh)) > 1e-12))
    throw InputError(options.mesh.string() + ": the mesh encloses no volume (a closed surface is needed to plan grasps)");
  return p;
}

/// The grasp family --family and --axis-point / --axis-direction (object frame) give, in the world.
grasp::GraspFamily family_of(const GraspOptions& options, const PlacedMesh& placed) {
  const grasp::GraspFamily::Kind kind = options.family == "rotational" ? grasp::GraspFamily::Kind::kRotational
                                        : options.family == "linear"   ? grasp::GraspFamily::Kind::kLinear
                                                                       : grasp::GraspFamily::Kind::kNone;
  const Line axis{placed.world_T_object * options.axis_point,
                  (placed.world_T_object.linear() * options.axis_direction).normalized()};
  return family_on_mesh(kind, axis, placed.mesh);
}

/// The eq. 4 manipulability search from a random feasible start of the plan: the grasp it ends on
/// with the arm's angle, IK branch, joints and manipulability; nothing when the plan has no grasp.
std::optional<Json> best_grasp(const grasp::GraspPlanner& planner, const grasp::ArmReach& arm,
                               const grasp::GraspFamily& family, const grasp::GraspPlan& plan, RandomStream& rng) {
  const grasp::SearchOptions search;
  const auto start = grasp::random_start(plan, arm, planner.options().steps, rng);
  if (!start) return std::nullopt;
  const grasp::SearchResult r = grasp::optimize_manipulability(
      planner, family, plan.seeds.at(std::size_t(start->grasp.family)), start->grasp, start->solution, search);
  Json best = grasp_json(r.grasp);
  best["arm_angle_rad"] = r.solution.psi;
  best["ik_branch"] = r.solution.branch;
  Json q = Json::array();
  for (int i = 0; i < 7; ++i) q.push_back(r.solution.q[i]);
  best["joints_rad"] = q;
  best["manipulability_initial"] = r.manipulability_initial;
  best["manipulability_final"] = r.manipulability_final;
  best["search_moves"] = r.moves;
  return best;
}

/// grasps.json's header: what was planned on and the plan's counts, rejections and time.
Json plan_json(const GraspOptions& options, const grasp::GraspFamily& family, const grasp::GraspPlan& plan) {
  Json out = Json::object();
  out["mesh"] = options.mesh.string();
  out["location"] = options.location;
  out["family"] = options.family;
  out["axis_point_m"] = vec_json(family.axis.point);
  out["axis_direction"] = vec_json(family.axis.direction);
  out["arm"] = options.arm;
  out["candidates"] = plan.candidates;
  out["seeds"] = plan.seeds.size();
  out["grasps_count"] = plan.grasps.size();
  Json rejected = Json::object();
  for (std::size_t v = 1; v < plan.rejected.size(); ++v) rejected[grasp::to_string(grasp::Verdict(v))] = plan.rejected[v];
  out["rejected"] = rejected;
  out["plan_ms"] = plan.plan_ms;
  return out;
}

}  // namespace

int grasp_command(const GraspOptions& options) {
  return run_verb([&] {
    const PlacedMesh placed = place_mesh(options);
    const grasp::GraspFamily family = family_of(options, placed);
    grasp::PlannerOptions planner_options;
    planner_options.gripper.opening_margin = options.opening_margin;
    const grasp::ArmReach arm;
    const grasp::GraspPlanner planner(placed.mesh, grasp::Obstacles{}, planner_options, options.arm ? &arm : nullptr);
    RandomStream rng(StreamKey{options.seed, "grasp", options.mesh.filename().string(), options.location, 0, "grasp"});
    const grasp::GraspPlan plan = planner.plan(family, rng);

    Json out = plan_json(options, family, plan);
    if (options.arm)
      if (const std::optional<Json> best = best_grasp(planner, arm, family, plan, rng)) out["best"] = *best;
    if (options.judge != "none") out["executions"] = judge_grasps(options, placed.loaded, placed.world_T_object, plan, planner_options);
    Json grasps = Json::array();
    for (const auto& g : plan.grasps) grasps.push_back(grasp_json(g));
    out["grasps"] = grasps;
    out["revision"] = build_info().revision;
    fs::create_directories(options.out);
    write_file_atomic((options.out / "grasps.json").string(), out.dump() + "\n");
    spdlog::info("{} grasps ({} candidates, {} seeds) in {:.0f} ms; wrote {}/grasps.json", plan.grasps.size(),
                 plan.candidates, plan.seeds.size(), plan.plan_ms, options.out.string());
    return int(ExitCode::kOk);
  });
}

}  // namespace symgrasp::app
