// Validation of meshes handed to the eval module and extraction of their non-degenerate faces.
#include "eval/mesh_triangles.hpp"

#include <stdexcept>
#include <string>

namespace symgrasp::eval::detail {

std::vector<Triangle> nondegenerate_triangles(const Mesh& mesh, const char* caller) {
  if (mesh.faces.empty())
    throw std::invalid_argument(std::string(caller) +
                                ": expected a mesh with at least one face, got an empty mesh");
  const long vertex_count = static_cast<long>(mesh.vertices.size());
  std::vector<Triangle> triangles;
  triangles.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3i& face = mesh.faces[f];
    for (int k = 0; k < 3; ++k)
      if (face[k] < 0 || face[k] >= vertex_count)
        throw std::invalid_argument(std::string(caller) + ": face " + std::to_string(f) +
                                    " uses vertex index " + std::to_string(face[k]) +
                                    ", expected an index in [0, " + std::to_string(vertex_count) +
                                    ")");
    Triangle t{mesh.vertices[face[0]], mesh.vertices[face[1]], mesh.vertices[face[2]]};
    if (t.area() > 0.0) triangles.push_back(t);
  }
  if (triangles.empty())
    throw std::invalid_argument(std::string(caller) + ": expected a mesh with a face of non-zero area, all " +
                                std::to_string(mesh.faces.size()) + " faces have zero area");
  return triangles;
}

}  // namespace symgrasp::eval::detail
