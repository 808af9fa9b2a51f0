// Mesh export (Wavefront OBJ), written atomically: temporary name, then rename.
#include <fmt/format.h>


#include "io/io.hpp"

namespace symgrasp::io {

std::string obj_text(const Mesh& mesh) {
  std::string text;
  text.reserve(mesh.vertices.size() * 40 + mesh.faces.size() * 24);
  text += "# symgrasp mesh, metres\n";
  for (const Vec3& v : mesh.vertices) text += fmt::format("v {:.9g} {:.9g} {:.9g}\n", v.x(), v.y(), v.z());
  for (const auto& f : mesh.faces) text += fmt::format("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
  return text;
}

void write_obj(const Mesh& mesh, const fs::path& path) { write_file_atomic(path.string(), obj_text(mesh)); }

}  // namespace symgrasp::io
