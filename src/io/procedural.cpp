// Procedural household objects: meshes built from exact profiles, so that their ground truth
// (axis, profile, volume, area) is known analytically.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/io.hpp"

namespace symgrasp::io {
namespace {

// Columns: where u, v and the extrusion direction w go in the object frame (a proper rotation).
Eigen::Matrix3d extrusion_frame(const std::string& axis) {
  Eigen::Matrix3d R;
  if (axis == "z") R << 1, 0, 0, 0, 1, 0, 0, 0, 1;
  else if (axis == "x") R.col(0) = Vec3::UnitY(), R.col(1) = Vec3::UnitZ(), R.col(2) = Vec3::UnitX();
  else if (axis == "y") R.col(0) = -Vec3::UnitX(), R.col(1) = Vec3::UnitZ(), R.col(2) = Vec3::UnitY();
  else throw InputError("extrusion axis '" + axis + "' is not one of x, y, z");
  return R;
}

Vec2 polygon_centroid(const std::vector<Vec2>& p) {
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    const double c = u.x() * v.y() - v.x() * u.y();
    a += c;
    cx += (u.x() + v.x()) * c;
    cy += (u.y() + v.y()) * c;
  }
  return {cx / (3 * a), cy / (3 * a)};
}

}  // namespace

Mesh build_procedural_mesh(const ObjectSpec& spec) {
  if (!spec.procedural) throw std::logic_error(spec.full_name() + " is not procedural");
  const ProceduralShape& s = *spec.procedural;
  Mesh m;
  if (s.kind == "revolve") {
    m = make_revolved_profile(s.polygon, s.segments);
  } else if (s.kind == "extrude") {
    m = make_extruded_polygon(s.polygon, s.length);
    Pose R = Pose::Identity();
    R.linear() = extrusion_frame(s.axis);
    m = transformed(m, R);
  } else {
    throw std::logic_error("unknown procedural kind " + s.kind);
  }
  // Bring it into the object frame (centred in x-y, resting on z = 0): the ground truth of the
  // manifest is expressed there, and normalize_mesh then leaves the mesh where it is.
  const Box3 box = bounding_box(m.vertices);
  const Vec3 shift(-box.center().x(), -box.center().y(), -box.min.z());
  for (Vec3& v : m.vertices) v += shift;
  return m;
}

/// Ground-truth axis of a procedural shape in the object frame (same shift as the mesh).
Line procedural_axis(const ProceduralShape& s) {
  if (s.kind == "revolve") return Line{Vec3::Zero(), Vec3::UnitZ()};
  const Eigen::Matrix3d R = extrusion_frame(s.axis);
  Mesh prism = make_extruded_polygon(s.polygon, s.length);
  Box3 box;
  for (const Vec3& v : prism.vertices) box.extend(R * v);
  const Vec3 shift(-box.center().x(), -box.center().y(), -box.min.z());
  const Vec2 c = polygon_centroid(s.polygon);
  return Line{R * Vec3(c.x(), c.y(), 0.0) + shift, R.col(2)};
}

void materialize_procedural(ObjectSpec& spec, const fs::path& folder) {
  const Mesh m = build_procedural_mesh(spec);
  const fs::path path = folder / (spec.file_stem() + ".obj");
  // Regenerate unless an identical file is there (parallel runs may share the folder).
  std::string current;
  {
    std::ifstream in(path, std::ios::binary);
    if (in) { std::stringstream ss; ss << in.rdbuf(); current = ss.str(); }
  }
  const std::string text = obj_text(m);
  if (current != text) write_file_atomic(path.string(), text);
  spec.mesh_path = path;
  spec.import.units = LengthUnit::kMetre;
  spec.import.up = "z";
}

NormalizedMesh load_object_mesh(ObjectSpec& spec, const fs::path& mesh_cache) {
  if (spec.procedural) materialize_procedural(spec, mesh_cache);
  return load_mesh(spec.mesh_path, spec.import);
}

}  // namespace symgrasp::io
