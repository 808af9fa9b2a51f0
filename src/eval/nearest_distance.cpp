// Nearest-distance queries, the eval module's one CGAL translation unit: an AABB tree over a mesh's
// triangles (CGAL AABB_tree, Alliez, Tayeb & Wormser) and a kd-tree over a point set (CGAL
// Spatial_searching). Both are built eagerly in the constructors so that the const queries,
// run in parallel by TBB, never trigger a lazy build.
#include "eval/eval.hpp"
#include "eval/mesh_triangles.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Simple_cartesian.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <stdexcept>

namespace symgrasp::eval {
namespace {

// Distances need no exact predicates: plain doubles are what CGAL recommends for AABB trees.
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using CgalTriangle = Kernel::Triangle_3;

Point to_cgal(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

// distance(p) of every point, each entry computed on its own (so thread count never matters).
template <typename Query>
std::vector<double> parallel_distances(const std::vector<Vec3>& points, const Query& distance) {
  std::vector<double> d(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size()),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        d[i] = distance(points[i]);
                    });
  return d;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// MeshDistance

struct MeshDistance::Impl {
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<CgalTriangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

  // The tree holds iterators into `triangles`: Impl lives on the heap and is never copied or moved,
  // so they stay valid for its lifetime.
  std::vector<CgalTriangle> triangles;
  Tree tree;

  explicit Impl(const Mesh& mesh) {
    const std::vector<detail::Triangle> source = detail::nondegenerate_triangles(mesh, "MeshDistance");
    triangles.reserve(source.size());
    for (const detail::Triangle& t : source) triangles.emplace_back(to_cgal(t.a), to_cgal(t.b), to_cgal(t.c));
    tree.insert(triangles.cbegin(), triangles.cend());
    tree.build();
    tree.accelerate_distance_queries();  // builds the internal kd-tree of hint points now
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

MeshDistance::MeshDistance(const Mesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;

double MeshDistance::distance(const Vec3& p) const {
  return std::sqrt(impl_->tree.squared_distance(to_cgal(p)));
}

std::vector<double> MeshDistance::distances(const std::vector<Vec3>& points) const {
  return parallel_distances(points, [this](const Vec3& p) { return distance(p); });
}

// ---------------------------------------------------------------------------------------------
// PointDistance

struct PointDistance::Impl {
  using Traits = CGAL::Search_traits_3<Kernel>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;  // Euclidean, sliding-midpoint tree
  using Tree = Search::Tree;

  Tree tree;

  explicit Impl(const std::vector<Vec3>& points) {
    if (points.empty())
      throw std::invalid_argument("PointDistance: expected at least one point, got an empty set");
    std::vector<Point> cgal_points;
    cgal_points.reserve(points.size());
    for (const Vec3& p : points) cgal_points.push_back(to_cgal(p));
    tree.insert(cgal_points.begin(), cgal_points.end());
    tree.build();
  }
};

PointDistance::PointDistance(const std::vector<Vec3>& points) : impl_(std::make_unique<Impl>(points)) {}
PointDistance::~PointDistance() = default;
PointDistance::PointDistance(PointDistance&&) noexcept = default;
PointDistance& PointDistance::operator=(PointDistance&&) noexcept = default;

double PointDistance::distance(const Vec3& p) const {
  // k = 1, exact (eps = 0); the reported distance is the squared Euclidean distance.
  const Impl::Search search(impl_->tree, to_cgal(p), 1);
  return std::sqrt(search.begin()->second);
}

std::vector<double> PointDistance::distances(const std::vector<Vec3>& points) const {
  return parallel_distances(points, [this](const Vec3& p) { return distance(p); });
}

}  // namespace symgrasp::eval
