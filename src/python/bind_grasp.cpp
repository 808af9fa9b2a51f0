// symgrasp python: grasps planned on a completion as Table II plans them (app::plan_on_completion
// among the perceived table and clutter boxes, the LWA3's IK filter, the eq. 4 search), executions
// judged as Table II and `bench grasp --judge` judge them (app::ExecutionJudge), `bench run`
// (app::execute_run) and the figures' renderer (app::render_scene, OSMesa).
#include <cmath>

#include "app/app.hpp"
#include "app/figures.hpp"
#include "app/judges.hpp"
#include "common.hpp"
#include "grasp/grasp.hpp"
#include "pipeline/pipeline.hpp"

namespace symgrasp::python {
namespace {

/// One planned grasp, with the arm's solution where the eq. 4 search ended on it.
struct PyGrasp {
  grasp::Grasp g;
  std::optional<grasp::ArmReach::Solution> solution;
  double manipulability_initial = std::nan("");
  int search_moves = 0;
  /// The arm and the search's ψ step of the plan (planned grasps with an arm), for `best_on_lattice`.
  std::shared_ptr<const grasp::ArmReach> arm;
  double delta_psi = 0.0;
  mutable std::optional<std::optional<grasp::ArmReach::Solution>> lattice_best;  ///< computed on first access
};

/// The arm configuration of highest manipulability √det(J Jᵀ) among the grasp's feasible ones on the
/// δψ lattice the eq. 4 search moves on (every pose variant, IK branch and feasible interval); nullopt
/// without an arm or when none is feasible. A few hundred closed-form IK solves: done once, on first use.
const std::optional<grasp::ArmReach::Solution>& best_on_lattice(const PyGrasp& p) {
  if (p.lattice_best) return *p.lattice_best;
  std::optional<grasp::ArmReach::Solution> best;
  if (p.arm) {
    for (const grasp::ArmReach::Feasible& f : p.arm->feasible(p.g)) {
      const long lo = long(std::ceil(f.interval.lo / p.delta_psi - 1e-9));
      const long hi = long(std::floor(f.interval.hi / p.delta_psi + 1e-9));
      for (long k = lo; k <= hi; ++k) {
        const auto s = p.arm->solve(p.g, f.variant, f.branch, double(k) * p.delta_psi);
        if (s && (!best || s->manipulability > best->manipulability)) best = s;
      }
    }
  }
  p.lattice_best = best;
  return *p.lattice_best;
}

/// The search's solution for its result; for a planned grasp, its best configuration on the lattice.
const std::optional<grasp::ArmReach::Solution>& solution_of(const PyGrasp& g) {
  return g.solution ? g.solution : best_on_lattice(g);
}

py::array_t<double> pair_to_array(const std::array<Vec3, 2>& v) {
  py::array_t<double> a({2, 3});
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 3; ++k) a.mutable_data()[3 * i + k] = v[std::size_t(i)][k];
  return a;
}

py::tuple plan_grasps(const PyCompletion& completion, const std::string& location, const py::list& clutter,
                      std::uint64_t seed, int trial, bool arm, bool search, double clutter_margin) {
  const std::shared_ptr<const pipeline::Completion> c = completion.c;
  if (c->mesh.empty())
    throw InputError("plan_grasps: the completion has no mesh (method " + pipeline::MethodToString(c->method) + ", status " +
                     pipeline::StatusToString(c->status) + (c->reason.empty() ? "" : ": " + c->reason) + ")");
  (void)table_location(location);  // a valid location name (InputError listing them otherwise)
  if (!(clutter_margin >= 0.0 && clutter_margin <= 0.1)) throw InputError("clutter_margin: expected 0 to 0.1 m");
  std::vector<Cloud> clutter_clouds;
  for (const py::handle& item : clutter) {
    Cloud cloud;
    if (py::isinstance<PyView>(item)) cloud = item.cast<const PyView&>().view->cloud;
    else cloud.points = points_from(item, "clutter");
    clutter_clouds.push_back(std::move(cloud));
  }
  auto grasps = std::make_shared<std::vector<PyGrasp>>();
  std::optional<PyGrasp> best;
  grasp::GraspPlan plan;
  {
    py::gil_scoped_release release;
    // Table II: planning sees the perceived table and each perceived clutter cluster as a box.
    grasp::Obstacles obstacles;
    obstacles.table_z = -c->table.offset / c->table.normal.z();
    std::vector<std::unique_ptr<grasp::CollisionMesh>> boxes;
    for (const Cloud& cloud : clutter_clouds) {
      boxes.push_back(std::make_unique<grasp::CollisionMesh>(app::clutter_box(cloud, obstacles.table_z, clutter_margin)));
      obstacles.clutter.push_back(boxes.back().get());
    }
    const auto reach_ptr = std::make_shared<const grasp::ArmReach>();
    const grasp::ArmReach& reach = *reach_ptr;
    const grasp::PlannerOptions options;
    const grasp::SearchOptions so;
    const grasp::GraspPlanner planner(c->mesh, obstacles, options, arm ? &reach : nullptr);
    RandomStream rng(StreamKey{seed, "plan_grasps", c->digest, location, trial, "grasp"});
    plan = app::plan_on_completion(planner, *c, rng);
    for (const auto& g : plan.grasps) {
      PyGrasp p{g, std::nullopt};
      if (arm) p.arm = reach_ptr, p.delta_psi = options.steps.delta_psi;
      grasps->push_back(std::move(p));
    }
    if (arm && search) {
      if (const auto start = grasp::random_start(plan, reach, options.steps, rng)) {
        const grasp::SearchResult r = grasp::optimize_manipulability(
            planner, c->family, plan.seeds.at(std::size_t(start->grasp.family)), start->grasp, start->solution, so);
        best = PyGrasp{r.grasp, r.solution, r.manipulability_initial, r.moves};
      }
    }
  }
  py::list list;
  for (const auto& g : *grasps) list.append(py::cast(g));
  py::dict info;
  info["candidates"] = plan.candidates;
  info["seeds"] = plan.seeds.size();
  py::dict rejected;
  for (std::size_t v = 1; v < plan.rejected.size(); ++v) rejected[py::str(grasp::to_string(grasp::Verdict(v)))] = plan.rejected[v];
  info["rejected"] = rejected;
  info["plan_ms"] = plan.plan_ms;
  return py::make_tuple(list, best ? py::cast(*best) : py::none(), info);
}

py::dict execute(const PyGrasp& planned, const PyMesh& truth, const py::object& world_T_object, const py::object& judge,
                 const py::list& clutter, const py::object& error_pose, const py::object& calibration_seed) {
  std::vector<std::string> judges;
  if (py::isinstance<py::str>(judge)) {
    const std::string j = judge.cast<std::string>();
    if (j == "all") judges = app::judge_names();
    else judges = {j};
  } else {
    judges = judge.cast<std::vector<std::string>>();
  }
  for (const auto& j : judges)
    if (std::find(app::judge_names().begin(), app::judge_names().end(), j) == app::judge_names().end())
      throw InputError("judge '" + j + "' is not one of: physics, geometric, force-closure, all");
  const Pose T = world_T_object.is_none() ? Pose::Identity() : pose_from(world_T_object, "world_T_object");
  std::vector<std::pair<Mesh, Pose>> true_clutter;
  for (const py::handle& item : clutter) {
    const py::tuple t = py::reinterpret_borrow<py::object>(item).cast<py::tuple>();
    if (t.size() != 2 || !py::isinstance<PyMesh>(t[0])) throw InputError("clutter: expected (Mesh, world_T_object) items");
    true_clutter.emplace_back(*t[0].cast<const PyMesh&>().mesh, pose_from(t[1], "clutter pose"));
  }
  if (!error_pose.is_none() && !calibration_seed.is_none())
    throw InputError("give error or calibration_seed, not both");
  Pose error = error_pose.is_none() ? Pose::Identity() : pose_from(error_pose, "error");
  const grasp::ExecutionOptions execution;
  if (!calibration_seed.is_none()) {
    // Table II's calibration error: a rotation about a random axis through the grasp centre, then a translation.
    RandomStream rng(StreamKey{calibration_seed.cast<std::uint64_t>(), "execute", truth.name, "-", 0, "execution"});
    error = grasp::sample_calibration_error(rng, execution, planned.g.centre);
  }
  // A mesh given as a file, as `bench grasp --judge` builds its object: its convex hull for physics.
  io::ObjectSpec spec;
  const auto slash = truth.name.find('/');
  spec.dataset = slash == std::string::npos ? "file" : truth.name.substr(0, slash);
  spec.name = slash == std::string::npos ? truth.name : truth.name.substr(slash + 1);
  std::vector<std::pair<std::string, app::Judgement>> out;
  {
    py::gil_scoped_release release;
    const app::ExecutionJudge judgement(judges, spec, *truth.mesh, T, true_clutter, grasp::PlannerOptions{}.gripper, execution,
                                        physics::PhysicsOptions{});
    for (const auto& name : judgement.judges()) out.emplace_back(name, judgement.judge(name, planned.g, error));
  }
  py::dict d;
  for (const auto& [name, x] : out) {
    py::dict j;
    j["success"] = x.success;
    j["failure"] = x.failure;
    j["void"] = x.void_trial;
    if (x.width) j["width_mm"] = *x.width * 1e3;
    if (x.moment_arm) j["moment_arm_mm"] = *x.moment_arm * 1e3;
    if (x.mu_closure) j["mu_closure"] = *x.mu_closure;
    if (x.physics) {
      j["rise_mm"] = x.physics->rise * 1e3;
      j["approach_displacement_mm"] = x.physics->approach_displacement * 1e3;
      j["physics_ms"] = x.physics->wall_ms;
    }
    d[py::str(name)] = j;
  }
  return d;
}

int run(const std::string& config, const std::optional<std::string>& out, const std::optional<int>& threads,
        const std::optional<std::uint64_t>& seed, bool report, const std::optional<std::string>& meshes) {
  app::RunOptions options;
  options.config = config;
  if (out) options.out = *out;
  if (threads) {
    if (*threads < 0) throw InputError("threads: expected 0 (all cores) or more");
    options.threads = *threads;
  }
  options.seed = seed;
  options.report = report;
  if (meshes) options.meshes = *meshes;
  py::gil_scoped_release release;
  return app::execute_run(options);
}

py::array_t<std::uint8_t> render(const py::list& meshes, const py::list& points, bool table, const py::object& focus,
                                 const py::object& radius, int width, int height, const py::object& direction) {
  if (width < 16 || height < 16 || width > 4096 || height > 4096) throw InputError("width, height: expected 16 to 4096 pixels");
  app::SceneFigure f;
  auto colour = [](const std::string& role) -> report::Colour {
    namespace c = app::colours;
    if (role == "truth") return c::truth;
    if (role == "completion") return c::completion;
    if (role == "observed") return c::observed;
    if (role == "mirrored") return c::mirrored;
    if (role == "clutter") return c::clutter;
    if (role == "gripper") return c::gripper;
    throw InputError("colour '" + role + "' is not one of: truth, completion, observed, mirrored, clutter, gripper");
  };
  Box3 box;
  for (const py::handle& item : meshes) {
    const py::tuple t = py::reinterpret_borrow<py::object>(item).cast<py::tuple>();
    if (t.size() != 2 || !py::isinstance<PyMesh>(t[0])) throw InputError("meshes: expected (Mesh, colour) items");
    const Mesh& mesh = *t[0].cast<const PyMesh&>().mesh;
    for (const Vec3& v : mesh.vertices) box.extend(v);
    f.meshes.emplace_back(mesh, colour(t[1].cast<std::string>()));
  }
  for (const py::handle& item : points) {
    const py::tuple t = py::reinterpret_borrow<py::object>(item).cast<py::tuple>();
    if (t.size() != 2) throw InputError("points: expected (N x 3 points, colour) items");
    std::vector<Vec3> p = points_from(t[0], "points");
    for (const Vec3& v : p) box.extend(v);
    f.points.emplace_back(std::move(p), colour(t[1].cast<std::string>()));
  }
  if (!box.valid()) throw InputError("render: nothing to draw");
  f.table = table;
  f.focus = focus.is_none() ? box.center() : vec3_from(focus, "focus");
  f.radius = radius.is_none() ? 0.5 * box.extents().maxCoeff() + 0.03 : radius.cast<double>();
  if (!direction.is_none()) f.direction = vec3_from(direction, "direction");
  f.width = width;
  f.height = height;
  auto image = std::make_shared<Image<report::Rgb>>();
  {
    py::gil_scoped_release release;
    *image = app::render_scene(f);
  }
  static_assert(sizeof(report::Rgb) == 3, "Rgb must be three bytes");
  return borrowed<std::uint8_t>(reinterpret_cast<const std::uint8_t*>(image->pixels.data()),
                                {py::ssize_t(image->height), py::ssize_t(image->width), 3}, image);
}

}  // namespace

void bind_grasp(py::module_& m) {
  py::class_<PyGrasp>(m, "Grasp", R"doc(
A parallel-jaw grasp in the world frame (docs/CONVENTIONS.md §12). pose: the 4 x 4 TCP pose
world_T_tcp (z = approach, palm toward fingertips; y = closing; x = y × z). Lengths in metres.
family: the index of the seed grasp it was swept from (-1: none); phi_rad / alpha_m: its place in
the family. manipulability, joints_rad, arm_angle_rad, ik_branch: the LWA3's arm configuration of
the grasp: for the eq. 4 search's result, where the search ended; for a planned grasp, the feasible
configuration of highest manipulability √det(J Jᵀ) on the search's δψ lattice (computed on first
access, about 1 ms a grasp); None when planned without the arm.
)doc")
      .def_property_readonly("pose", [](const PyGrasp& g) { return pose_to_array(g.g.world_T_tcp()); })
      .def_property_readonly("centre", [](const PyGrasp& g) { return vec3_to_array(g.g.centre); })
      .def_property_readonly("approach", [](const PyGrasp& g) { return vec3_to_array(g.g.approach); })
      .def_property_readonly("closing", [](const PyGrasp& g) { return vec3_to_array(g.g.closing); })
      .def_property_readonly("width_m", [](const PyGrasp& g) { return g.g.width; })
      .def_property_readonly("opening_m", [](const PyGrasp& g) { return g.g.opening; })
      .def_property_readonly("contacts", [](const PyGrasp& g) { return pair_to_array(g.g.contacts); }, "2 x 3, m.")
      .def_property_readonly("normals", [](const PyGrasp& g) { return pair_to_array(g.g.normals); }, "2 x 3 outward normals.")
      .def_property_readonly("phi_rad", [](const PyGrasp& g) { return g.g.phi; })
      .def_property_readonly("alpha_m", [](const PyGrasp& g) { return g.g.alpha; })
      .def_property_readonly("family", [](const PyGrasp& g) { return g.g.family; })
      .def_property_readonly("manipulability", [](const PyGrasp& g) -> py::object {
        const auto& s = solution_of(g);
        return s ? py::object(py::float_(s->manipulability)) : py::none();
      })
      .def_property_readonly("manipulability_initial", [](const PyGrasp& g) -> py::object {
        return g.solution ? py::object(py::float_(g.manipulability_initial)) : py::none();
      })
      .def_property_readonly("joints_rad", [](const PyGrasp& g) -> py::object {
        const auto& s = solution_of(g);
        if (!s) return py::none();
        py::array_t<double> q(7);
        for (int i = 0; i < 7; ++i) q.mutable_data()[i] = s->q[i];
        return std::move(q);
      }, "q1..q7 of the LWA3, rad.")
      .def_property_readonly("arm_angle_rad", [](const PyGrasp& g) -> py::object {
        const auto& s = solution_of(g);
        return s ? py::object(py::float_(s->psi)) : py::none();
      })
      .def_property_readonly("ik_branch", [](const PyGrasp& g) -> py::object {
        const auto& s = solution_of(g);
        return s ? py::object(py::int_(s->branch)) : py::none();
      })
      .def_property_readonly("search_moves", [](const PyGrasp& g) { return g.search_moves; })
      .def("__repr__", [](const PyGrasp& g) {
        return "<symgrasp.Grasp width " + std::to_string(g.g.width * 1e3) + " mm, family " + std::to_string(g.g.family) + ">";
      });

  m.def("_plan_grasps", &plan_grasps);
  m.def("execute", &execute, py::arg("grasp"), py::arg("truth"), py::arg("world_T_object") = py::none(),
        py::arg("judge") = "all", py::arg("clutter") = py::list(), py::arg("error") = py::none(),
        py::arg("calibration_seed") = py::none(), R"doc(
Executes a grasp on the true object and judges it as Table II does (docs/CONVENTIONS.md §12):
'physics' (a MuJoCo lift: the object as convex pieces, here its convex hull as for `bench grasp`),
'geometric' (the contact rules) and 'force-closure' (μ 0.5); judge: one name, a list, or 'all'.
truth: the object's Mesh in its object frame, standing at `world_T_object` (frame.world_T_object).
clutter: [(Mesh, world_T_object), ...] (the true clutter). error: a 4 x 4 calibration error applied
to the gripper (default none); calibration_seed: draw Table II's error (N(0, 2°) rotation, N(0, 5 mm)
translation) from the stream (seed, 'execute', truth.name, '-', 0, 'execution') instead.
Returns {judge: {success, failure, void, width_mm, moment_arm_mm, mu_closure, rise_mm, ...}}.
)doc");
  m.def("_run", &run);
  m.def("_render", &render);
}

}  // namespace symgrasp::python
