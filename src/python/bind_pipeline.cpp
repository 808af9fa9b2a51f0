// symgrasp python: the one completion pipeline (pipeline::observe_cloud + pipeline::complete through
// app::complete_cloud, as `bench complete --cloud` runs it), the simulated Kinect (as the `simulate`
// experiment runs it) and the surface metrics (eval::compare_to_mesh, as the accuracy experiment).
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>

#include "app/app.hpp"
#include "app/sim_config.hpp"
#include "common.hpp"
#include "eval/eval.hpp"
#include "perception/perception.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/sim.hpp"

namespace symgrasp::python {
namespace {

/// A simulated frame: the sensor's output, what perception made of it, the object's View.
struct FrameData {
  sim::SensorFrame frame;
  perception::Perception seen;
  const View* view = nullptr;  ///< into seen.objects; nullptr when no cluster is the object
  sim::KinectCamera camera;
  Pose world_T_object = Pose::Identity();
  std::string object, location, reason;
  int trial = 0;
  std::uint64_t seed = 1;
  std::size_t object_pixels = 0;
  double sim_ms = 0, perception_ms = 0;
};

/// The completion settings as `bench complete --config` reads them: a YAML file, or a config
/// given as text (a dict, as JSON, from the Python side).
void read_settings(const std::optional<std::string>& config_file, const std::optional<std::string>& config_text,
                   pipeline::CompletionSpec& spec, perception::PerceptionOptions& perception) {
  if (config_file) app::read_complete_settings(io::ConfigSection::load_file(*config_file), spec, perception);
  else if (config_text) app::read_complete_settings(io::ConfigSection::load_string(*config_text, "config"), spec, perception);
}

pipeline::Method method_named(const std::string& name) {
  pipeline::Method method;
  if (!pipeline::StringToMethod(name, &method))
    throw InputError("method '" + name + "' is not one of: " + pipeline::method_names());
  return method;
}

/// As complete_command: the settings (read_settings), then the method and the seed.
pipeline::CompletionSpec completion_spec(const std::optional<std::string>& config_file,
                                         const std::optional<std::string>& config_text, const std::string& method,
                                         std::uint64_t seed, perception::PerceptionOptions& perception) {
  pipeline::CompletionSpec spec;
  read_settings(config_file, config_text, spec, perception);
  spec.method = method_named(method);
  spec.seed = seed;
  return spec;
}

std::optional<Eigen::Vector4d> plane_from(const py::object& table) {
  if (table.is_none()) return std::nullopt;
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(table);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a || a.size() != 4) throw InputError("table: expected 4 numbers (a, b, c, d of a x + b y + c z + d = 0)");
  return Eigen::Vector4d(a.data()[0], a.data()[1], a.data()[2], a.data()[3]);
}

/// The bytes of a binary little-endian PLY with the points (and normals) as doubles: what
/// io::write_cloud_ply writes and `bench complete --cloud` reads, so that Python's cloud goes
/// through the same reader and checks (io::parse_cloud) as a file does.
std::string ply_bytes(const py::array_t<double, py::array::c_style | py::array::forcecast>& points,
                      const py::array_t<double, py::array::c_style | py::array::forcecast>* normals) {
  const std::size_t n = std::size_t(points.shape(0));
  std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) +
                       "\nproperty double x\nproperty double y\nproperty double z\n";
  if (normals) header += "property double nx\nproperty double ny\nproperty double nz\n";
  header += "end_header\n";
  const std::size_t fields = normals ? 6 : 3;
  std::string out(header.size() + n * fields * sizeof(double), '\0');
  std::memcpy(out.data(), header.data(), header.size());
  char* p = out.data() + header.size();
  if (!normals) {
    std::memcpy(p, points.data(), n * 3 * sizeof(double));
  } else {
    const double* a = points.data();
    const double* b = normals->data();
    for (std::size_t i = 0; i < n; ++i, p += 6 * sizeof(double)) {
      std::memcpy(p, a + 3 * i, 3 * sizeof(double));
      std::memcpy(p + 3 * sizeof(double), b + 3 * i, 3 * sizeof(double));
    }
  }
  return out;
}

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

DoubleArray n_by_3(const py::handle& object, const std::string& what) {
  DoubleArray a;
  try {
    a = DoubleArray::ensure(object);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a) throw InputError(what + ": expected an N x 3 array of numbers");
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw InputError(what + ": expected an N x 3 array, found shape (" + shape + (a.ndim() == 1 ? ",)" : ")"));
  }
  return a;
}

/// `bench complete --cloud`'s completion of points given in memory. `cpp_ms`: the time spent here.
PyCompletion complete_points(const py::handle& points, const py::object& normals, const py::handle& viewpoint_in,
                             const py::object& table_in, const std::string& method, const std::optional<std::string>& config_file,
                             const std::optional<std::string>& config_text, const py::object& up_in, std::uint64_t seed,
                             const std::string& units_name, double* cpp_ms) {
  const Stopwatch clock;
  const DoubleArray p = n_by_3(points, "points");
  DoubleArray nrm;
  if (!normals.is_none()) {
    nrm = n_by_3(normals, "normals");
    if (nrm.shape(0) != p.shape(0)) throw InputError("normals: one per point expected");
  }
  const Vec3 viewpoint = vec3_from(viewpoint_in, "viewpoint");
  const std::optional<Eigen::Vector4d> abcd = plane_from(table_in);
  std::optional<Vec3> up;
  if (!up_in.is_none()) up = vec3_from(up_in, "up");
  PyCompletion out;
  {
    py::gil_scoped_release release;
    perception::PerceptionOptions perception;
    const pipeline::CompletionSpec spec = completion_spec(config_file, config_text, method, seed, perception);
    // As complete_clouds and complete_one_cloud, the option names being the arguments'.
    if (!viewpoint.allFinite()) throw InputError("viewpoint must be finite");
    if (up && !(up->allFinite() && up->norm() > 1e-12)) throw InputError("up must be a non-zero finite vector");
    std::optional<Plane> table;
    if (abcd) table = pipeline::checked_table(*abcd, viewpoint, "table");
    io::CloudUnits units;
    units.automatic = units_name == "auto";
    units.viewpoint = viewpoint;
    if (!units.automatic) units.metres_per_unit = io::metres_per_unit(io::parse_length_unit(units_name));
    double scale = 1.0;
    std::vector<std::string> warnings;
    const Cloud cloud = io::parse_cloud(ply_bytes(p, normals.is_none() ? nullptr : &nrm), ".ply", "points", &warnings,
                                        units, &scale);
    for (const auto& w : warnings) spdlog::warn("points: {}", w);
    auto view = std::make_shared<View>();
    auto c = std::make_shared<pipeline::Completion>(
        app::complete_cloud(cloud, scale, viewpoint, table, up.value_or(Vec3::UnitZ()), spec, perception, "points", view.get()));
    out.c = std::move(c);
    out.view = std::move(view);
  }
  if (cpp_ms) *cpp_ms = clock.elapsed_ms();
  return out;
}

/// A View's completion, as the experiments complete a perceived View: `table` "view" is the View's
/// own (perceived) table.
PyCompletion complete_view(const PyView& view, const py::object& table_in, const std::string& method,
                           const std::optional<std::string>& config_file, const std::optional<std::string>& config_text,
                           std::uint64_t seed) {
  std::optional<Plane> table;
  std::optional<Eigen::Vector4d> abcd;
  const bool own_table = py::isinstance<py::str>(table_in);
  if (own_table && table_in.cast<std::string>() != "view")
    throw InputError("table: expected None, 'view' (the View's perceived table) or (a, b, c, d)");
  if (!own_table) abcd = plane_from(table_in);
  PyCompletion out;
  out.view = view.view;
  py::gil_scoped_release release;
  perception::PerceptionOptions perception;
  const pipeline::CompletionSpec spec = completion_spec(config_file, config_text, method, seed, perception);
  if (own_table) table = view.view->table;
  else if (abcd) table = pipeline::checked_table(*abcd, view.view->viewpoint(), "table");
  out.c = std::make_shared<pipeline::Completion>(pipeline::complete(*view.view, table, spec));
  return out;
}

std::shared_ptr<FrameData> simulate(const PyMesh& mesh, const std::string& location, const std::optional<double>& yaw_deg,
                                    const py::list& clutter, const std::string& config_text, std::uint64_t seed, int trial) {
  struct ClutterItem {
    std::shared_ptr<const Mesh> mesh;
    std::string name;
    TableLocation location;
  };
  std::vector<ClutterItem> items;
  for (const py::handle& item : clutter) {
    const py::tuple t = py::reinterpret_borrow<py::object>(item).cast<py::tuple>();
    if (t.size() < 2 || t.size() > 3 || !py::isinstance<PyMesh>(t[0]))
      throw InputError("clutter: expected (Mesh, location) or (Mesh, location, yaw_deg) items");
    const auto cm = t[0].cast<std::shared_ptr<PyMesh>>();
    ClutterItem c{cm->mesh, cm->name, table_location(t[1].cast<std::string>())};
    // As the config's clutter: {object, location, yaw_deg (default 0)}.
    const double yaw = t.size() == 3 ? t[2].cast<double>() : 0.0;
    if (!(yaw >= -360.0 && yaw <= 360.0)) throw InputError("clutter: yaw_deg must lie in [-360, 360]");
    c.location.yaw = yaw * M_PI / 180.0;
    items.push_back(std::move(c));
  }
  auto fd = std::make_shared<FrameData>();
  py::gil_scoped_release release;
  // The config readers of every simulating experiment (camera, sensor, perception).
  const io::ConfigSection config = io::ConfigSection::load_string(config_text, "simulate() settings");
  fd->camera = app::read_camera(config);
  const sim::SensorOptions sensor = app::read_sensor(config);
  const perception::PerceptionOptions perception = app::read_perception(config);
  config.check_no_unknown_keys();
  TableLocation where = table_location(location);
  if (yaw_deg) {
    if (!std::isfinite(*yaw_deg)) throw InputError("yaw_deg must be finite");
    where.yaw = *yaw_deg * M_PI / 180.0;
  }
  fd->object = mesh.name;
  fd->location = location;
  fd->trial = trial;
  fd->seed = seed;
  // The experiment `simulate`'s kinect trial.
  sim::Scene scene;
  scene.add(mesh.name, *mesh.mesh, where);
  for (const auto& c : items) scene.add(c.name, *c.mesh, c.location, true);
  fd->world_T_object = scene.objects[0].world_T_object;
  const int target_id = 1;  // Scene::objects[0] + 1
  Stopwatch sim_clock;
  const sim::RayCaster caster(scene);
  fd->frame = sim::simulate_frame(caster, fd->camera, sensor,
                                  RandomStream(StreamKey{seed, "simulate", mesh.name, location, trial, "sensor"}));
  fd->sim_ms = sim_clock.elapsed_ms();
  for (int id : fd->frame.clean.object_id.pixels) fd->object_pixels += id == target_id;
  Stopwatch perception_clock;
  try {
    fd->seen = perception::perceive(fd->frame.depth, fd->camera.intrinsics, fd->camera.world_T_camera, perception);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {  // no table: the trial fails, as a failed row of `bench run`
    fd->reason = e.what();
    return fd;
  }
  fd->perception_ms = perception_clock.elapsed_ms();
  fd->view = app::object_view(fd->seen, fd->frame.clean.object_id, target_id);
  if (!fd->view)
    fd->reason = fd->object_pixels == 0 ? "the object is not in the camera's view" : "perception found no cluster on the object";
  return fd;
}

std::shared_ptr<PyView> frame_view(const std::shared_ptr<FrameData>& fd, const View* v) {
  auto out = std::make_shared<PyView>();
  out->view = std::shared_ptr<const View>(fd, v);
  return out;
}

py::dict metrics(const py::object& completion_or_points, const PyMesh& truth, const py::object& world_T_object,
                 std::uint64_t seed, long samples) {
  std::shared_ptr<const pipeline::Completion> c;
  std::vector<Vec3> given;
  if (py::isinstance<PyCompletion>(completion_or_points)) {
    c = completion_or_points.cast<const PyCompletion&>().c;
    if (c->completed.points.empty())
      throw InputError("metrics: the completion has no points (status " + pipeline::StatusToString(c->status) +
                       (c->reason.empty() ? "" : ": " + c->reason) + ")");
  } else {
    given = points_from(completion_or_points, "points");
  }
  if (samples < 100 || samples > 10000000) throw InputError("samples: expected 100 to 10000000");
  std::optional<Pose> T;
  if (!world_T_object.is_none()) T = pose_from(world_T_object, "world_T_object");
  if (truth.mesh->faces.empty()) throw InputError("truth: the mesh has no faces");
  eval::SurfaceMetrics m;
  {
    py::gil_scoped_release release;
    const Mesh truth_world = T ? transformed(*truth.mesh, *T) : *truth.mesh;
    RandomStream rng(StreamKey{seed, "metrics", truth.name, "-", 0, "eval"});
    eval::SurfaceMetricsOptions options;
    options.ground_truth_samples = std::size_t(samples);
    m = eval::compare_to_mesh(c ? c->completed.points : given, truth_world, rng, options);
  }
  py::dict d;
  d["accuracy_mm"] = m.accuracy.mean * 1e3;
  d["accuracy_median_mm"] = m.accuracy.median * 1e3;
  d["accuracy_p95_mm"] = m.accuracy.p95 * 1e3;
  d["completeness_mm"] = m.completeness.mean * 1e3;
  d["completeness_median_mm"] = m.completeness.median * 1e3;
  d["completeness_p95_mm"] = m.completeness.p95 * 1e3;
  d["chamfer_l1_halfsum_mm"] = m.chamfer_l1 * 1e3;
  d["chamfer_l1_sum_mm"] = (m.accuracy.mean + m.completeness.mean) * 1e3;
  d["fscore_2mm"] = m.fscore_at(0.002);
  d["fscore_5mm"] = m.fscore_at(0.005);
  d["precision_2mm"] = m.precision[0];
  d["precision_5mm"] = m.precision[1];
  d["recall_2mm"] = m.recall[0];
  d["recall_5mm"] = m.recall[1];
  d["hausdorff_mm"] = m.hausdorff * 1e3;
  d["hausdorff_p95_mm"] = m.hausdorff_p95 * 1e3;
  d["points"] = m.accuracy.count;
  d["truth_samples"] = m.completeness.count;
  return d;
}

/// Completion: the outcome of complete() as Python values and numpy views.
void bind_completion(py::module_& m) {
  py::class_<PyCompletion>(m, "Completion", R"doc(
The outcome of complete(): what `bench complete` writes (completed.ply, mesh.ply, parameters.json)
as Python values. A cloud the method could not complete is a Completion with status 'failed' and
its reason, not an exception. Frame: the View's (the world frame of a simulated scene, the cloud's
frame for points). Arrays are read-only views of the C++ completion (no copy).
)doc")
      .def_property_readonly("mesh", [](const PyCompletion& self) -> py::object {
        if (self.c->mesh.empty()) return py::none();
        auto mesh = std::make_shared<PyMesh>();
        mesh->mesh = std::shared_ptr<const Mesh>(self.c, &self.c->mesh);
        mesh->name = "completion/" + self.c->digest;
        return py::cast(mesh);
      }, "The completed surface (Mesh, View frame, metres), None for visible-only and failures.")
      .def_property_readonly("points", [](const PyCompletion& self) { return borrowed_points(self.c->completed.points, self.c); },
                             "N x 3 float64 completed points, metres (the observed points for visible-only).")
      .def_property_readonly("normals", [](const PyCompletion& self) -> py::object {
        if (!self.c->completed.has_normals()) return py::none();
        return borrowed_points(self.c->completed.normals, self.c);
      }, "N x 3 float64 outward unit normals of the completed points (None without).")
      .def_property_readonly("view", [](const PyCompletion& self) {
        auto v = std::make_shared<PyView>();
        v->view = self.view;
        return v;
      }, "The View that was completed (the observed cloud with its normals).")
      .def_property_readonly("method", [](const PyCompletion& self) { return pipeline::MethodToString(self.c->method); })
      .def_property_readonly("kind", [](const PyCompletion& self) { return pipeline::KindToString(self.c->kind); },
                             "none, superquadric, superquadric+mirror, rotational, linear or visible.")
      .def_property_readonly("status", [](const PyCompletion& self) { return pipeline::StatusToString(self.c->status); },
                             "ok, suspect (flagged by a verdict rule, see reason) or failed.")
      .def_property_readonly("reason", [](const PyCompletion& self) { return self.c->reason; })
      .def_property_readonly("ok", [](const PyCompletion& self) { return self.c->ok(); })
      .def_property_readonly("completed", [](const PyCompletion& self) { return self.c->completed_shape(); },
                             "True for ok and suspect (a shape was completed).")
      .def_property_readonly("table_known", [](const PyCompletion& self) { return self.c->table_known; })
      .def_property_readonly("table", [](const PyCompletion& self) { return plane_to_tuple(self.c->table); },
                             "(a, b, c, d): the table used (or the View's guess when not known).")
      .def_property_readonly("digest", [](const PyCompletion& self) { return self.c->digest; },
                             "FNV-1a 64 of the mesh's and completed cloud's bytes (parameters.json's digest).")
      .def_property_readonly("hollow", [](const PyCompletion& self) { return self.c->hollow; })
      .def_property_readonly("observed_points", [](const PyCompletion& self) { return self.c->observed_points; })
      .def_property_readonly("free_space", [](const PyCompletion& self) { return self.c->free_space; },
                             "Share (0..1) of the completion's surface where the sensor saw through.")
      .def_property_readonly("parameters", [](const PyCompletion& self) { return json_to_python(pipeline::completion_json(*self.c)); },
                             "parameters.json of `bench complete` (method, kind, status, table, the method's parameters, "
                             "timings, digest) as a dict; lengths in metres.")
      .def_property_readonly("timings", [](const PyCompletion& self) {
        const auto& t = self.c->times;
        py::dict d;
        d["symmetry_ms"] = t.symmetry_ms;
        d["fit_ms"] = t.fit_ms;
        d["analysis_ms"] = t.analysis_ms;
        d["mesh_ms"] = t.mesh_ms;
        d["total_ms"] = t.total_ms;
        return d;
      }, "Steps' times, ms (steady clock), 0 for steps the method does not run.")
      .def_property_readonly("family", [](const PyCompletion& self) {
        const grasp::GraspFamily& f = self.c->family;
        py::dict d;
        d["kind"] = f.kind == grasp::GraspFamily::Kind::kRotational ? "rotational"
                    : f.kind == grasp::GraspFamily::Kind::kLinear   ? "linear"
                                                                   : "none";
        d["axis_point"] = vec3_to_array(f.axis.point);
        d["axis_direction"] = vec3_to_array(f.axis.direction);
        d["alpha_min_m"] = f.alpha_min;
        d["alpha_max_m"] = f.alpha_max;
        return d;
      }, "The grasp family of the shape: rotational or linear axis (View frame) and extent along it, m.")
      .def("__repr__", [](const PyCompletion& self) {
        return "<symgrasp.Completion " + pipeline::MethodToString(self.c->method) + ": " +
               pipeline::KindToString(self.c->kind) + ", " + pipeline::StatusToString(self.c->status) +
               (self.c->reason.empty() ? "" : " (" + self.c->reason + ")") + ">";
      })
      .def_property_readonly("_points_address", [](const PyCompletion& self) { return address(self.c->completed.points.data()); })
      .def_property_readonly("_mesh_vertices_address", [](const PyCompletion& self) { return address(self.c->mesh.vertices.data()); });
}

/// _complete_points, _complete_points_timed, _complete_view: the completion entry points behind
/// symgrasp.complete().
void bind_complete(py::module_& m) {
  m.def("_complete_points", [](const py::handle& points, const py::object& normals, const py::handle& viewpoint,
                               const py::object& table, const std::string& method, const std::optional<std::string>& config_file,
                               const std::optional<std::string>& config_text, const py::object& up, std::uint64_t seed,
                               const std::string& units) {
    return complete_points(points, normals, viewpoint, table, method, config_file, config_text, up, seed, units, nullptr);
  });
  m.def("_complete_points_timed", [](const py::handle& points, const py::object& normals, const py::handle& viewpoint,
                                     const py::object& table, const std::string& method,
                                     const std::optional<std::string>& config_file,
                                     const std::optional<std::string>& config_text, const py::object& up,
                                     std::uint64_t seed, const std::string& units) {
    double ms = 0;
    PyCompletion c = complete_points(points, normals, viewpoint, table, method, config_file, config_text, up, seed, units, &ms);
    return py::make_tuple(py::cast(std::move(c)), ms);
  }, "As _complete_points, with the milliseconds spent in C++ (argument conversion included).");
  m.def("_complete_view", &complete_view);
}

/// Frame: one simulated Kinect frame with what perception made of it.
void bind_frame(py::module_& m) {
  py::class_<FrameData, std::shared_ptr<FrameData>>(m, "Frame", R"doc(
One simulated Kinect frame of an object on the table (the `simulate` experiment's trial): the depth
the sensor returned, the noiseless per-pixel object id, and what perception made of it (the table
and one View per cluster; `view` is the object's). World frame (docs/CONVENTIONS.md §2); depth in
metres along the optical axis, 0 = no return. Arrays are read-only views (no copy).
)doc")
      .def_property_readonly("depth", [](const std::shared_ptr<FrameData>& self) { return borrowed_image(self->frame.depth, self); },
                             "H x W float32, metres, 0 = no return.")
      .def_property_readonly("clean_depth", [](const std::shared_ptr<FrameData>& self) {
        return borrowed_image(self->frame.clean.depth, self);
      }, "H x W float32 noiseless render, metres (ground truth: evaluation only).")
      .def_property_readonly("object_id", [](const std::shared_ptr<FrameData>& self) {
        static_assert(sizeof(int) == sizeof(std::int32_t), "int must be 32 bits");
        return borrowed<std::int32_t>(self->frame.clean.object_id.pixels.data(),
                                      {py::ssize_t(self->frame.clean.object_id.height), py::ssize_t(self->frame.clean.object_id.width)},
                                      self);
      }, "H x W int32 per-pixel object id of the noiseless render: -1 nothing, 0 the table, 1 the object, 2... the clutter.")
      .def_property_readonly("view", [](const std::shared_ptr<FrameData>& self) -> py::object {
        if (!self->view) return py::none();
        return py::cast(frame_view(self, self->view));
      }, "The object's View (the perceived cluster covering most of its pixels), None when perception found none (see reason).")
      .def_property_readonly("views", [](const std::shared_ptr<FrameData>& self) {
        py::list l;
        for (const auto& o : self->seen.objects) l.append(frame_view(self, &o.view));
        return l;
      }, "Every perceived cluster's View, sorted by centroid x, then y, then z.")
      .def_property_readonly("clutter_views", [](const std::shared_ptr<FrameData>& self) {
        py::list l;
        for (const auto& o : self->seen.objects)
          if (&o.view != self->view) l.append(frame_view(self, &o.view));
        return l;
      }, "The perceived clusters other than the object's (what plan_grasps avoids).")
      .def_property_readonly("table", [](const std::shared_ptr<FrameData>& self) { return plane_to_tuple(self->seen.table.plane); },
                             "The perceived table plane (a, b, c, d), normal up.")
      .def_property_readonly("world_T_object", [](const std::shared_ptr<FrameData>& self) { return pose_to_array(self->world_T_object); },
                             "4 x 4: where the object stands (ground truth; for metrics and execute).")
      .def_property_readonly("world_T_camera", [](const std::shared_ptr<FrameData>& self) {
        return pose_to_array(self->camera.world_T_camera);
      })
      .def_property_readonly("intrinsics", [](const std::shared_ptr<FrameData>& self) {
        const Intrinsics& K = self->camera.intrinsics;
        py::dict d;
        d["fx"] = K.fx;
        d["fy"] = K.fy;
        d["cx"] = K.cx;
        d["cy"] = K.cy;
        d["width"] = K.width;
        d["height"] = K.height;
        return d;
      })
      .def_readonly("object", &FrameData::object, "The object's full name (the stream key's object).")
      .def_readonly("location", &FrameData::location)
      .def_readonly("trial", &FrameData::trial)
      .def_readonly("seed", &FrameData::seed)
      .def_readonly("reason", &FrameData::reason, "Why there is no view ('' when there is one).")
      .def_readonly("object_pixels", &FrameData::object_pixels, "Pixels of the object in the noiseless render.")
      .def_property_readonly("valid_pixels", [](const FrameData& f) { return f.frame.valid_pixels; })
      .def_property_readonly("shadowed_pixels", [](const FrameData& f) { return f.frame.shadowed; })
      .def_property_readonly("edge_pixels", [](const FrameData& f) { return f.frame.edge_pixels; })
      .def_property_readonly("grazing_pixels", [](const FrameData& f) { return f.frame.grazing_pixels; })
      .def_property_readonly("hole_pixels", [](const FrameData& f) { return f.frame.hole_pixels; })
      .def_readonly("sim_ms", &FrameData::sim_ms)
      .def_readonly("perception_ms", &FrameData::perception_ms)
      .def("__repr__", [](const FrameData& f) {
        return "<symgrasp.Frame " + f.object + " at " + f.location + " t" + std::to_string(f.trial) + ": " +
               (f.view ? std::to_string(f.view->cloud.size()) + " object points>" : "no view (" + f.reason + ")>");
      })
      .def_property_readonly("_depth_address", [](const FrameData& f) { return address(f.frame.depth.pixels.data()); });
}

/// _simulate and metrics: the simulated frame and the surface metrics of a completion.
void bind_simulate_and_metrics(py::module_& m) {
  m.def("_simulate", &simulate);

  m.def("metrics", &metrics, py::arg("completion_or_points"), py::arg("truth"), py::arg("world_T_object") = py::none(),
        py::arg("seed") = 1, py::arg("samples") = 20000, R"doc(
Surface metrics of a completion (its completed points) or of N x 3 points against the true mesh,
as the accuracy experiment computes them (eval::compare_to_mesh): accuracy (completed points ->
true mesh, the paper's metric), completeness (`samples` true-surface samples -> nearest completed
point), Chamfer-L1 as the half sum (ours) and the sum (EMS, PCN), F-scores at 2 and 5 mm (Tanks and
Temples), Hausdorff. The truth is mapped by `world_T_object` (4 x 4, e.g. frame.world_T_object)
into the completion's frame. Keys carry the units (_mm); fscore_*, precision_*, recall_* in [0, 1].
The true-surface samples come from the stream (seed, 'metrics', truth.name, '-', 0, 'eval').
)doc");
}

}  // namespace

void bind_pipeline(py::module_& m) {
  bind_completion(m);
  bind_complete(m);
  bind_frame(m);
  bind_simulate_and_metrics(m);
}

}  // namespace symgrasp::python
