// completion/surface: Poisson surface reconstruction (Kazhdan, Bolitho & Hoppe 2006) with
// CGAL 5.5's poisson_surface_reconstruction_delaunay. The module's only CGAL translation unit
// (≈ 50 s and ≈ 1.7 GB of compiler memory): keep everything else out of it.
#include "completion/surface/surface.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/poisson_surface_reconstruction.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace symgrasp::completion {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using PointWithNormal = std::pair<Point, Vector>;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

// Reseeds CGAL's (thread-local) default random generator for one reconstruction and restores the
// caller's generator afterwards, so poisson_mesh has no side effect on other CGAL users.
class ScopedCgalSeed {
 public:
  explicit ScopedCgalSeed(std::uint64_t seed) : saved_(CGAL::get_default_random()) {
    const auto folded = static_cast<unsigned int>((seed ^ (seed >> 32)) & 0xffffffffu);
    CGAL::get_default_random() = CGAL::Random(folded);
  }
  ~ScopedCgalSeed() { CGAL::get_default_random() = saved_; }
  ScopedCgalSeed(const ScopedCgalSeed&) = delete;
  ScopedCgalSeed& operator=(const ScopedCgalSeed&) = delete;

 private:
  CGAL::Random saved_;
};

void check_inputs(const Cloud& cloud, const PoissonOptions& o) {
  if (!cloud.has_normals())
    throw std::invalid_argument("poisson_mesh: the cloud needs one normal per point (" +
                                std::to_string(cloud.points.size()) + " points, " +
                                std::to_string(cloud.normals.size()) + " normals)");
  if (cloud.size() < 20)
    throw std::invalid_argument("poisson_mesh: need >= 20 points, got " +
                                std::to_string(cloud.size()));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite() || !cloud.normals[i].allFinite())
      throw std::invalid_argument("poisson_mesh: non-finite point or normal at index " +
                                  std::to_string(i));
    if (!(cloud.normals[i].norm() > 1e-12))
      throw std::invalid_argument("poisson_mesh: zero normal at index " + std::to_string(i));
  }
  const double k = std::round(o.spacing_neighbours);
  if (!(k >= 1) || !(k < double(cloud.size())))
    throw std::invalid_argument("poisson_mesh: spacing_neighbours must be in [1, points - 1]");
  if (!(o.sm_angle > 0 && o.sm_angle <= 30))
    throw std::invalid_argument("poisson_mesh: sm_angle must be in (0, 30] degrees");
  if (!(o.sm_radius > 0) || !std::isfinite(o.sm_radius))
    throw std::invalid_argument("poisson_mesh: sm_radius must be positive");
  if (!(o.sm_distance > 0) || !std::isfinite(o.sm_distance))
    throw std::invalid_argument("poisson_mesh: sm_distance must be positive");
}

// facets_in_complex_2_to_triangle_mesh walks the complex through containers ordered by handle
// (memory addresses), so the same surface comes out with its faces (and possibly vertices) in an
// order that changes between runs. Sort both: vertices lexicographically by position, each face
// rotated to start at its smallest index (orientation kept), faces lexicographically.
Mesh canonical_order(Mesh mesh) {
  const std::size_t n = mesh.vertices.size();
  std::vector<int> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = int(i);
  auto less = [&](int a, int b) {
    const Vec3 &p = mesh.vertices[a], &q = mesh.vertices[b];
    return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
  };
  std::stable_sort(order.begin(), order.end(), less);
  std::vector<int> new_index(n);
  Mesh out;
  out.vertices.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    new_index[order[k]] = int(k);
    out.vertices.push_back(mesh.vertices[order[k]]);
  }
  out.faces.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) {
    Eigen::Vector3i g(new_index[f[0]], new_index[f[1]], new_index[f[2]]);
    while (g[0] > g[1] || g[0] > g[2]) g = Eigen::Vector3i(g[1], g[2], g[0]);
    out.faces.push_back(g);
  }
  std::sort(out.faces.begin(), out.faces.end(),
            [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
              return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
            });
  return out;
}

}  // namespace

Mesh poisson_mesh(const Cloud& oriented_cloud, const PoissonOptions& options, std::uint64_t seed) {
  check_inputs(oriented_cloud, options);

  std::vector<PointWithNormal> points;
  points.reserve(oriented_cloud.size());
  for (std::size_t i = 0; i < oriented_cloud.size(); ++i) {
    const Vec3& p = oriented_cloud.points[i];
    const Vec3 n = oriented_cloud.normals[i].normalized();
    points.emplace_back(Point(p.x(), p.y(), p.z()), Vector(n.x(), n.y(), n.z()));
  }
  const auto point_map = CGAL::First_of_pair_property_map<PointWithNormal>();
  const auto normal_map = CGAL::Second_of_pair_property_map<PointWithNormal>();

  SurfaceMesh sm;
  double spacing = 0.0;
  try {
    ScopedCgalSeed reseed(seed);
    spacing = CGAL::compute_average_spacing<CGAL::Sequential_tag>(
        points, static_cast<unsigned int>(std::round(options.spacing_neighbours)),
        CGAL::parameters::point_map(point_map));
    if (!(spacing > 0) || !std::isfinite(spacing))
      throw std::runtime_error("Poisson reconstruction failed: average spacing is " +
                               std::to_string(spacing) + " (duplicate points?)");
    if (!CGAL::poisson_surface_reconstruction_delaunay(points.begin(), points.end(), point_map,
                                                       normal_map, sm, spacing, options.sm_angle,
                                                       options.sm_radius, options.sm_distance))
      throw std::runtime_error(
          "Poisson reconstruction failed: CGAL could not solve the implicit function or found "
          "no surface");
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind("Poisson reconstruction failed", 0) == 0) throw;
    throw std::runtime_error(std::string("Poisson reconstruction failed: ") + e.what());
  } catch (const std::exception& e) {  // CGAL's precondition / assertion failures and others
    throw std::runtime_error(std::string("Poisson reconstruction failed: ") + e.what());
  }
  if (sm.number_of_faces() == 0)
    throw std::runtime_error("Poisson reconstruction failed: the mesher produced no facet");

  Mesh mesh;
  auto index = sm.add_property_map<SurfaceMesh::Vertex_index, int>("v:symgrasp_index", -1).first;
  mesh.vertices.reserve(sm.number_of_vertices());
  for (const auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    index[v] = int(mesh.vertices.size());
    mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  mesh.faces.reserve(sm.number_of_faces());
  for (const auto f : sm.faces()) {
    int corner[3];
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) corner[k] = index[v];
      ++k;
    }
    if (k != 3) throw std::runtime_error("Poisson reconstruction failed: non-triangular facet");
    mesh.faces.emplace_back(corner[0], corner[1], corner[2]);
  }
  // The mesher's facet orientation is consistent but not necessarily outward: make it outward.
  if (signed_volume(mesh) < 0)
    for (auto& f : mesh.faces) std::swap(f[1], f[2]);
  return canonical_order(std::move(mesh));
}

}  // namespace symgrasp::completion
