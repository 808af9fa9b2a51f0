// symgrasp python: the extension module `symgrasp._symgrasp` (the package `symgrasp` re-exports
// it). Errors: symgrasp::InputError (what `bench` exits 2 on) becomes symgrasp.InputError, a
// ValueError; every other C++ exception a RuntimeError; both with the C++ message unchanged.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "common.hpp"
#include "pipeline/pipeline.hpp"

namespace symgrasp::python {

std::vector<Vec3> points_from(const py::handle& object, const std::string& what, bool allow_empty) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a) throw InputError(what + ": expected an N x 3 array of numbers");
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw InputError(what + ": expected an N x 3 array, found shape " + shape + (a.ndim() == 1 ? ",)" : ")"));
  }
  const std::size_t n = std::size_t(a.shape(0));
  if (n == 0 && !allow_empty) throw InputError(what + ": the array has no points");
  std::vector<Vec3> out(n);
  const double* p = a.data();
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    if (!out[i].allFinite()) throw InputError(what + ": point " + std::to_string(i) + " is not finite (NaN or Inf)");
  }
  return out;
}

Vec3 vec3_from(const py::handle& value, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a || a.size() != 3) throw InputError(what + ": expected 3 numbers (x, y, z)");
  return Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

Pose pose_from(const py::handle& value, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) throw InputError(what + ": expected a 4 x 4 array");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = a.data()[4 * r + c];
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!m.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      R.determinant() < 0 || (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-12)
    throw InputError(what + ": not a rigid transform (expected a rotation, a translation and a last row 0 0 0 1)");
  Pose pose = Pose::Identity();
  pose.linear() = R;
  pose.translation() = m.topRightCorner<3, 1>();
  return pose;
}

py::array_t<double> pose_to_array(const Pose& pose) {
  py::array_t<double> a({4, 4});
  const Eigen::Matrix4d m = pose.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.mutable_data()[4 * r + c] = m(r, c);
  return a;
}

py::array_t<double> vec3_to_array(const Vec3& v) {
  py::array_t<double> a(3);
  for (int k = 0; k < 3; ++k) a.mutable_data()[k] = v[k];
  return a;
}

py::tuple plane_to_tuple(const Plane& p) { return py::make_tuple(p.normal.x(), p.normal.y(), p.normal.z(), p.offset); }

py::object json_to_python(const results::Json& j) {
  if (j.is_null()) return py::none();
  if (j.is_bool()) return py::bool_(j.as_bool());
  if (j.is_number()) return py::float_(j.as_number());
  if (j.is_string()) return py::str(j.as_string());
  if (j.is_array()) {
    py::list l;
    for (const auto& v : j.as_array()) l.append(json_to_python(v));
    return std::move(l);
  }
  py::dict d;
  for (const auto& [k, v] : j.as_object()) d[py::str(k)] = json_to_python(v);
  return std::move(d);
}

}  // namespace symgrasp::python

PYBIND11_MODULE(_symgrasp, m) {
  using namespace symgrasp;
  using namespace symgrasp::python;
  m.doc() = "symgrasp: shape completion and grasp planning from single depth views (ICRA 2015 reproduction). "
            "Units: metres, radians, milliseconds for timings; frames as docs/CONVENTIONS.md.";

  // Log to stderr as bench does (spdlog's default logger writes to stdout).
  if (!spdlog::get("symgrasp")) {
    auto logger = spdlog::stderr_color_mt("symgrasp");
    spdlog::set_default_logger(logger);
    spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  }

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() = "Bad input (what bench exits with code 2 on): a config, mesh, cloud, option or argument "
                      "that is wrong. The message is bench's, naming the file, key or argument.";
  py::register_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    try {
      std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (TypeError, ValueError, ...): its default translator
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  m.def("set_log_level", [](const std::string& level) {
    const auto l = spdlog::level::from_str(level);
    if (l == spdlog::level::off && level != "off")
      throw InputError("log level '" + level + "' is not one of: trace, debug, info, warn, error, critical, off");
    spdlog::set_level(l);
  }, py::arg("level"), "The level of symgrasp's log on stderr: trace, debug, info (default), warn, error, critical, off.");

  m.def("build_info", [] {
    const BuildInfo& b = build_info();
    py::dict d;
    d["version"] = b.version;
    d["revision"] = b.revision;
    py::dict libs;
    for (const auto& [name, version] : b.libraries) libs[py::str(name)] = version;
    d["libraries"] = libs;
    return d;
  }, "Version, git revision and library versions of the build (as `bench --version`).");

  m.def("locations", [] {
    py::dict d;
    for (const TableLocation& l : table_locations())
      d[py::str(l.name)] = py::make_tuple(l.xy.x(), l.xy.y(), l.yaw * 180.0 / M_PI);
    return d;
  }, "The named table locations: name -> (x_m, y_m, yaw_deg), world frame (docs/CONVENTIONS.md §3).");

  m.def("methods", [] {
    py::dict d;
    for (const auto& info : pipeline::methods()) d[py::str(info.name)] = info.description;
    return d;
  }, "The completion methods: name -> description (as `bench list`).");

  m.attr("__version__") = build_info().version;
  bind_geometry(m);
  bind_pipeline(m);
  bind_grasp(m);
}
