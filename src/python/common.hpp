// symgrasp python: the pieces every binding file shares. Arrays handed to Python are views of
// C++-owned memory (no copy): a capsule holding a shared_ptr to the owner is the array's base, so
// the owner lives as long as any array on it. They are read-only: the C++ objects stay what the
// pipeline made (their digests keep meaning something). Inputs are copied once into C++ values.
//
// Units and frames are the project's (docs/CONVENTIONS.md): metres, radians, milliseconds for
// timings; poses world_T_thing as 4 x 4 float64 arrays.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/core.hpp"
#include "io/io.hpp"
#include "results/results.hpp"

namespace py = pybind11;

namespace symgrasp::pipeline {
struct Completion;
}

namespace symgrasp::python {

/// A read-only numpy array over `data` (C order, `shape`), kept alive by `owner`.
template <typename T>
py::array_t<T> borrowed(const T* data, const std::vector<py::ssize_t>& shape, std::shared_ptr<const void> owner) {
  auto* keep = new std::shared_ptr<const void>(std::move(owner));
  py::capsule base(keep, [](void* p) { delete static_cast<std::shared_ptr<const void>*>(p); });
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(T);
  for (std::size_t i = shape.size(); i-- > 0;) {
    strides[i] = stride;
    stride *= shape[i];
  }
  py::array_t<T> a(shape, strides, data, base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// N x 3 float64 view of a vector of Eigen 3-vectors (contiguous doubles: Vec3 has no padding).
inline py::array_t<double> borrowed_points(const std::vector<Vec3>& v, std::shared_ptr<const void> owner) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
  return borrowed<double>(v.empty() ? nullptr : v.data()->data(), {py::ssize_t(v.size()), 3}, std::move(owner));
}

/// H x W view of an image.
template <typename T>
py::array_t<T> borrowed_image(const Image<T>& image, std::shared_ptr<const void> owner) {
  return borrowed<T>(image.pixels.empty() ? nullptr : image.pixels.data(), {py::ssize_t(image.height), py::ssize_t(image.width)},
                     std::move(owner));
}

/// The address of a C++ buffer, for the tests' zero-copy checks.
inline std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

/// An N x 3 array of finite doubles (`what` names the argument in errors). Copied.
std::vector<Vec3> points_from(const py::handle& array, const std::string& what, bool allow_empty = false);
/// A 3-vector (any sequence of 3 numbers).
Vec3 vec3_from(const py::handle& value, const std::string& what);
/// A 4 x 4 rigid transform (rotation, translation, last row 0 0 0 1).
Pose pose_from(const py::handle& value, const std::string& what);
/// 4 x 4 float64 copy of a pose.
py::array_t<double> pose_to_array(const Pose& pose);
py::array_t<double> vec3_to_array(const Vec3& v);
py::tuple plane_to_tuple(const Plane& p);
/// results::Json as plain Python values (dict, list, str, float, bool, None).
py::object json_to_python(const results::Json& j);

/// A triangle mesh as Python sees it. `mesh` may alias a larger owner (a Completion).
struct PyMesh {
  std::shared_ptr<const Mesh> mesh;
  /// The object's full name as `bench run` names it (dataset/name; "file/STEM" for a mesh from a
  /// file): part of the random stream keys of simulate() and metrics().
  std::string name = "file/mesh";
  std::vector<std::string> warnings;  ///< from the import's normalization
  double scale = 1.0;                 ///< metres per file unit (times any rescale)
  std::string units = "m";            ///< the unit used
  Pose object_T_file = Pose::Identity();
};

/// A View (docs/CONVENTIONS.md §4); `view` may alias a Frame or a Completion.
struct PyView {
  std::shared_ptr<const View> view;
};

/// A completion (pipeline::Completion) and the View it completed.
struct PyCompletion {
  std::shared_ptr<const pipeline::Completion> c;
  std::shared_ptr<const View> view;
};

void bind_geometry(py::module_& m);
void bind_pipeline(py::module_& m);
void bind_grasp(py::module_& m);

}  // namespace symgrasp::python
