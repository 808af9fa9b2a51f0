// Area-weighted uniform sampling of a triangle mesh's surface, face normals attached.
#include "eval/eval.hpp"
#include "eval/mesh_triangles.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace symgrasp::eval {

Cloud sample_surface(const Mesh& mesh, std::size_t n, RandomStream& rng) {
  if (n == 0) throw std::invalid_argument("sample_surface: expected n > 0 samples, got 0");
  const std::vector<detail::Triangle> triangles = detail::nondegenerate_triangles(mesh, "sample_surface");

  // Cumulative area: a uniform u·total falls into face i with probability area_i / total.
  std::vector<double> cumulative(triangles.size());
  std::vector<Vec3> normals(triangles.size());
  double total = 0.0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    total += triangles[i].area();
    cumulative[i] = total;
    normals[i] = triangles[i].unit_normal();
  }

  Cloud cloud;
  cloud.points.reserve(n);
  cloud.normals.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double u = rng.uniform() * total;
    // u < total up to rounding; the clamp keeps u·total == total (possible when rounding up) inside.
    const std::size_t i = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin()),
        triangles.size() - 1);
    const double s = std::sqrt(rng.uniform());
    const double r2 = rng.uniform();
    const detail::Triangle& t = triangles[i];
    cloud.points.push_back((1.0 - s) * t.a + s * (1.0 - r2) * t.b + s * r2 * t.c);
    cloud.normals.push_back(normals[i]);
  }
  return cloud;
}

}  // namespace symgrasp::eval
