// symgrasp python: meshes, Views and the contained importers (io): load_mesh, read_cloud,
// read_depth, write_cloud_ply. Files go through the same io functions as bench, never assimp
// directly (docs/CONVENTIONS.md §6).
#include <spdlog/spdlog.h>

#include <array>
#include <cmath>

#include "common.hpp"
#include "pipeline/pipeline.hpp"

namespace symgrasp::python {
namespace {

std::shared_ptr<PyMesh> mesh_from_arrays(const py::handle& vertices, const py::handle& faces, const std::string& name) {
  auto mesh = std::make_shared<Mesh>();
  mesh->vertices = points_from(vertices, "vertices", true);
  py::array_t<std::int32_t, py::array::c_style | py::array::forcecast> f;
  try {
    f = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>::ensure(faces);
  } catch (const py::error_already_set&) {
    f = {};
  }
  if (!f || f.ndim() != 2 || f.shape(1) != 3) throw InputError("faces: expected an M x 3 array of vertex indices");
  const std::size_t m = std::size_t(f.shape(0));
  mesh->faces.resize(m);
  const std::int32_t* p = f.data();
  for (std::size_t i = 0; i < m; ++i) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t v = p[3 * i + k];
      if (v < 0 || std::size_t(v) >= mesh->vertices.size())
        throw InputError("faces: face " + std::to_string(i) + " indexes vertex " + std::to_string(v) + " of " +
                         std::to_string(mesh->vertices.size()));
      mesh->faces[i][k] = v;
    }
  }
  auto out = std::make_shared<PyMesh>();
  out->mesh = std::move(mesh);
  out->name = name;
  return out;
}

/// Mesh: a triangle mesh as numpy views, its measures and transformed copies.
void bind_mesh(py::module_& m) {
  py::class_<PyMesh, std::shared_ptr<PyMesh>>(m, "Mesh", R"doc(
A triangle mesh: vertices in metres (float64, N x 3) and faces (int32, M x 3, counter-clockwise seen
from outside: outward normals by the right-hand rule), as Open3D's TriangleMesh holds them.

Frames: a mesh from load_mesh() is in its object frame (z up, resting on z = 0, bounding box
centred in x-y); a completion's mesh is in its View's frame (the world frame of a simulated scene).
`vertices` and `faces` are read-only views of the C++ mesh (no copy).
)doc")
      .def(py::init(&mesh_from_arrays), py::arg("vertices"), py::arg("faces"), py::arg("name") = "file/mesh",
           "A mesh from arrays (copied once): vertices N x 3 (m), faces M x 3 vertex indices. `name` is the "
           "object's full name for stream keys (dataset/name).")
      .def_property_readonly("vertices", [](const std::shared_ptr<PyMesh>& self) {
        return borrowed_points(self->mesh->vertices, self->mesh);
      }, "N x 3 float64 vertex positions, metres (read-only, no copy).")
      .def_property_readonly("faces", [](const std::shared_ptr<PyMesh>& self) {
        static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(std::int32_t), "faces must be packed int32 triplets");
        const auto& f = self->mesh->faces;
        return borrowed<std::int32_t>(f.empty() ? nullptr : f.data()->data(), {py::ssize_t(f.size()), 3}, self->mesh);
      }, "M x 3 int32 vertex indices (read-only, no copy).")
      .def_readwrite("name", &PyMesh::name, "The object's full name (dataset/name; 'file/STEM' for a mesh from a "
                     "file), part of simulate()'s and metrics()' random stream keys.")
      .def_readonly("warnings", &PyMesh::warnings, "What the import's normalization warned about.")
      .def_readonly("scale", &PyMesh::scale, "Metres per file unit (times any rescale).")
      .def_readonly("units", &PyMesh::units, "The file's unit as used: mm, cm or m.")
      .def_property_readonly("object_T_file", [](const PyMesh& self) { return pose_to_array(self.object_T_file); },
                             "4 x 4: p_object = object_T_file * (scale * p_file).")
      .def_property_readonly("area_m2", [](const PyMesh& self) { return surface_area(*self.mesh); }, "Surface area, m².")
      .def_property_readonly("volume_m3", [](const PyMesh& self) { return signed_volume(*self.mesh); },
                             "Signed volume, m³ (positive for a closed, outward-oriented mesh).")
      .def_property_readonly("bounds", [](const PyMesh& self) {
        const Box3 b = bounding_box(self.mesh->vertices);
        return py::make_tuple(vec3_to_array(b.min), vec3_to_array(b.max));
      }, "(min, max) corners of the axis-aligned bounding box, metres.")
      .def("transformed", [](const PyMesh& self, const py::handle& pose) {
        auto out = std::make_shared<PyMesh>(self);
        const Pose T = pose_from(pose, "pose");
        out->mesh = std::make_shared<const Mesh>(transformed(*self.mesh, T));
        return out;
      }, py::arg("pose"), "A copy with every vertex mapped by the 4 x 4 `pose` (e.g. frame.world_T_object).")
      .def("__len__", [](const PyMesh& self) { return self.mesh->faces.size(); })
      .def("__repr__", [](const PyMesh& self) {
        return "<symgrasp.Mesh '" + self.name + "': " + std::to_string(self.mesh->vertices.size()) + " vertices, " +
               std::to_string(self.mesh->faces.size()) + " faces>";
      })
      .def_property_readonly("_vertices_address", [](const PyMesh& self) { return address(self.mesh->vertices.data()); })
      .def_property_readonly("_faces_address", [](const PyMesh& self) { return address(self.mesh->faces.data()); });
}

/// View: one object seen from one sensor (cloud, viewpoint, table, image and mask) as numpy views.
void bind_view(py::module_& m) {
  py::class_<PyView, std::shared_ptr<PyView>>(m, "View", R"doc(
One object seen from one sensor (docs/CONVENTIONS.md §4): its points with normals toward the
viewpoint, the viewpoint, the supporting table as perceived, and for a simulated frame the depth
image and the object's mask. Frame: the world frame of a simulated scene (the cloud's frame for a
cloud). Arrays are read-only views of the C++ View (no copy).
)doc")
      .def_property_readonly("points", [](const PyView& self) { return borrowed_points(self.view->cloud.points, self.view); },
                             "N x 3 float64 points, metres.")
      .def_property_readonly("normals", [](const PyView& self) -> py::object {
        if (!self.view->cloud.has_normals()) return py::none();
        return borrowed_points(self.view->cloud.normals, self.view);
      }, "N x 3 float64 unit normals toward the viewpoint (None without normals).")
      .def_property_readonly("viewpoint", [](const PyView& self) { return vec3_to_array(self.view->viewpoint()); },
                             "Sensor position (3,), metres.")
      .def_property_readonly("table", [](const PyView& self) { return plane_to_tuple(self.view->table); },
                             "The table plane as perceived, (a, b, c, d) of a x + b y + c z + d = 0, unit normal up.")
      .def_property_readonly("up", [](const PyView& self) { return vec3_to_array(self.view->up()); }, "The table's unit normal.")
      .def_property_readonly("has_image", [](const PyView& self) { return self.view->has_image(); })
      .def_property_readonly("depth", [](const PyView& self) -> py::object {
        if (!self.view->has_image()) return py::none();
        return borrowed_image(self.view->depth, self.view);
      }, "H x W float32 depth, metres along the optical axis, 0 = no return (None for a cloud).")
      .def_property_readonly("mask", [](const PyView& self) -> py::object {
        if (!self.view->has_image()) return py::none();
        return borrowed_image(self.view->mask, self.view);
      }, "H x W uint8, 255 on the object's pixels (None for a cloud).")
      .def_property_readonly("world_T_camera", [](const PyView& self) { return pose_to_array(self.view->world_T_camera); })
      .def_property_readonly("intrinsics", [](const PyView& self) {
        const Intrinsics& K = self.view->intrinsics;
        py::dict d;
        d["fx"] = K.fx;
        d["fy"] = K.fy;
        d["cx"] = K.cx;
        d["cy"] = K.cy;
        d["width"] = K.width;
        d["height"] = K.height;
        return d;
      }, "fx, fy, cx, cy (pixels), width, height of depth and mask.")
      .def_property_readonly("digest", [](const PyView& self) { return pipeline::view_digest(*self.view); },
                             "FNV-1a 64 of the points, normals and table (keys the completion's random stream).")
      .def("__len__", [](const PyView& self) { return self.view->cloud.size(); })
      .def("__repr__", [](const PyView& self) {
        return "<symgrasp.View: " + std::to_string(self.view->cloud.size()) + " points" +
               (self.view->has_image() ? ", with image>" : ">");
      })
      .def_property_readonly("_points_address", [](const PyView& self) { return address(self.view->cloud.points.data()); });
}

/// load_mesh: a mesh file imported and normalized as bench loads it.
void bind_load_mesh(py::module_& m) {
  m.def("revolved_mesh", [](const std::vector<std::array<double, 2>>& profile_rz, int segments, const std::string& name) {
    if (profile_rz.size() < 3) throw InputError("profile_rz: expected at least 3 (r, z) points");
    if (segments < 3) throw InputError("segments: expected at least 3");
    std::vector<Vec2> profile;
    for (const auto& q : profile_rz) {
      if (!(std::isfinite(q[0]) && std::isfinite(q[1]) && q[0] >= 0.0)) throw InputError("profile_rz: expected finite r >= 0 and z");
      profile.emplace_back(q[0], q[1]);
    }
    auto out = std::make_shared<PyMesh>();
    out->mesh = std::make_shared<Mesh>(make_revolved_profile(profile, segments));
    out->name = name;
    return out;
  }, py::arg("profile_rz"), py::arg("segments") = 64, py::arg("name") = "file/revolved", R"doc(
A closed solid of revolution about +z (core's make_revolved_profile): the profile polygon in the
(r, z) half-plane, metres, counter-clockwise (outer wall upward; r = 0 points are poles), e.g. a can
[(0, 0), (0.03, 0), (0.03, 0.12), (0, 0.12)]. `segments` facets around the axis.
)doc");
  m.def("load_mesh", [](const std::filesystem::path& path, const std::string& units, const std::string& up,
                        const std::optional<std::string>& name) {
    io::MeshImportOptions options;
    options.units = io::parse_length_unit(units);
    options.up = up;
    auto loaded = std::make_shared<io::NormalizedMesh>();
    {
      py::gil_scoped_release release;
      *loaded = io::load_mesh(path, options);
    }
    for (const auto& w : loaded->warnings) spdlog::warn("{}: {}", path.string(), w);
    auto out = std::make_shared<PyMesh>();
    out->mesh = std::shared_ptr<const Mesh>(loaded, &loaded->mesh);
    out->name = name ? *name : "file/" + io::safe_file_stem(path.stem().string());
    out->warnings = loaded->warnings;
    out->scale = loaded->scale;
    out->units = io::to_string(loaded->units_used);
    out->object_T_file = loaded->object_T_file;
    return out;
  }, py::arg("path"), py::arg("units") = "auto", py::arg("up") = "auto", py::arg("name") = py::none(), R"doc(
Imports a mesh file (OBJ, STL, PLY, OFF pre-checked by symgrasp's own parser; glTF, Collada and the
rest in the isolated importer process) and normalizes it into its object frame, as `bench` loads
every mesh (docs/CONVENTIONS.md §6): welded, units resolved, up axis to +z, resting on z = 0,
centred in x-y.

units: 'auto' | 'mm' | 'cm' | 'm'. up: 'auto' (y for glTF/Collada, z otherwise) or x, y, z, -x, -y, -z.
name: the object's full name for stream keys (default 'file/STEM', as a config object {name: STEM, mesh: PATH}).
Raises InputError with bench's message for a missing, malformed or absurd file.
)doc");
}

/// read_cloud, write_cloud_ply, read_depth: clouds and depth images through bench's readers and writer.
void bind_cloud_io(py::module_& m) {
  m.def("read_cloud", [](const std::filesystem::path& path, const std::string& units, const py::object& viewpoint) {
    io::CloudUnits u;
    u.automatic = units == "auto";
    if (!viewpoint.is_none()) u.viewpoint = vec3_from(viewpoint, "viewpoint");
    if (!u.automatic) u.metres_per_unit = io::metres_per_unit(io::parse_length_unit(units));
    auto cloud = std::make_shared<Cloud>();
    {
      py::gil_scoped_release release;
      *cloud = io::read_cloud(path, nullptr, u);
    }
    py::object normals = cloud->has_normals() ? py::object(borrowed_points(cloud->normals, cloud)) : py::none();
    return py::make_tuple(borrowed_points(cloud->points, cloud), normals);
  }, py::arg("path"), py::arg("units") = "m", py::arg("viewpoint") = py::none(), R"doc(
Reads a cloud file as `bench complete --cloud` does (PLY, PCD, text): returns (points, normals),
N x 3 float64 metres (normals None unless every point has one). units: m | cm | mm | auto (auto:
the unit that puts the cloud 0.5-4 m from `viewpoint`, in file units). InputError on bad files.
)doc");

  m.def("write_cloud_ply", [](const py::handle& points, const std::filesystem::path& path, const py::object& normals,
                              const std::string& precision) {
    Cloud cloud;
    cloud.points = points_from(points, "points");
    if (!normals.is_none()) {
      cloud.normals = points_from(normals, "normals");
      if (cloud.normals.size() != cloud.points.size()) throw InputError("normals: one per point expected");
    }
    if (precision != "float" && precision != "double") throw InputError("precision: expected 'float' or 'double'");
    py::gil_scoped_release release;
    io::write_cloud_ply(cloud, path, precision == "double" ? io::PlyPrecision::kDouble : io::PlyPrecision::kFloat);
  }, py::arg("points"), py::arg("path"), py::arg("normals") = py::none(), py::arg("precision") = "double",
     "Writes a binary PLY cloud (x y z [nx ny nz]) as bench writes them; 'double' reads back bit for bit.");

  m.def("read_depth", [](const std::filesystem::path& path) {
    auto image = std::make_shared<Image<float>>();
    {
      py::gil_scoped_release release;
      *image = io::read_depth_image(path);
    }
    return borrowed_image(*image, image);
  }, py::arg("path"), "A depth image (16-bit PNG in mm, or float TIFF in m) as H x W float32 metres, 0 = no return.");
}

}  // namespace

void bind_geometry(py::module_& m) {
  bind_mesh(m);
  bind_view(m);
  bind_load_mesh(m);
  bind_cloud_io(m);
}

}  // namespace symgrasp::python
