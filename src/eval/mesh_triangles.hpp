// Internal to the eval module (not part of its API): the triangles of a mesh, checked once, for the
// sampler and the AABB tree to share one definition of "a valid mesh" and of "a face that counts".
#pragma once

#include "core/core.hpp"

#include <vector>

namespace symgrasp::eval::detail {

/// One face of a mesh as corner positions, metres, in the face's vertex order.
struct Triangle {
  Vec3 a, b, c;
  double area() const { return 0.5 * (b - a).cross(c - a).norm(); }
  Vec3 unit_normal() const { return (b - a).cross(c - a).normalized(); }  ///< right-hand rule
};

/// \brief The faces of `mesh` with non-zero area, in face order.
/// \param caller name put in front of error messages ("sample_surface", "MeshDistance").
/// \throws std::invalid_argument if the mesh has no face, a face indexes a missing vertex, or
///         every face has zero area.
std::vector<Triangle> nondegenerate_triangles(const Mesh& mesh, const char* caller);

}  // namespace symgrasp::eval::detail
