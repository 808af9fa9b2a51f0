// libFuzzer target: untrusted mesh bytes -> the structural pre-check (io::check_mesh_file) ->
// for what it accepts, the production import (io::import_mesh_bytes: assimp on the same bytes,
// as import_mesh reads these formats) -> normalization of the checked and the imported geometry.
//
// The first byte picks the format ('p' PLY, 'o' OBJ, 's' STL, 'f' OFF; other bytes by value), the
// rest is the file. Properties checked: the pre-check ends in a result or an InputError; what it
// accepts has every face index in range and does not crash or hang assimp (the isolation of
// docs/CONVENTIONS.md §6); normalize_mesh ends in an InputError or a mesh in the object frame.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "io/io.hpp"

namespace {

using namespace symgrasp;

const char* extension(std::uint8_t b) {
  switch (b) {
    case 'p': return ".ply";
    case 'o': return ".obj";
    case 's': return ".stl";
    case 'f': return ".off";
    default: break;
  }
  static const char* all[] = {".ply", ".obj", ".stl", ".off"};
  return all[b % 4];
}

void require(bool ok) {
  if (!ok) std::abort();
}

// normalize_mesh ends in an InputError or a mesh in the object frame of the size it accepts.
void check_normalized(const Mesh& mesh, const std::string& ext) {
  try {
    io::MeshImportOptions options;  // units: auto, up: auto
    const io::NormalizedMesh n = io::normalize_mesh(mesh, options, "fuzz" + ext, ext);
    const Box3 box = bounding_box(n.mesh.vertices);
    require(!n.mesh.faces.empty() && box.valid());
    for (const Vec3& v : n.mesh.vertices) require(v.allFinite());
    const double extent = box.extents().maxCoeff();
    require(extent >= 0.002 * (1 - 1e-9) && extent <= 5.0 * (1 + 1e-9));
    require(std::abs(box.min.z()) <= 1e-9 * (1 + extent));
  } catch (const InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string ext = extension(data[0]);
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  io::MeshFileCheck check;
  try {
    check = io::check_mesh_file(bytes, ext, "fuzz" + ext, true);
  } catch (const InputError&) {
    return 0;
  }
  const Mesh& g = check.geometry;
  require(check.faces > 0 && !check.format.empty());
  for (const auto& f : g.faces)
    for (int k = 0; k < 3; ++k) require(f[k] >= 0 && std::size_t(f[k]) < g.vertices.size());

  // The pre-check's promise: assimp survives whatever it lets through (the production import of
  // these formats: the same bytes, no file system).
  try {
    check_normalized(io::import_mesh_bytes(std::string(bytes), ext, "fuzz" + ext), ext);
  } catch (const InputError&) {
  }
  check_normalized(g, ext);
  return 0;
}
