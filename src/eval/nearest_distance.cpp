// Nearest-point queries, the eval module's one CGAL translation unit: a kd-tree over a point set
// (CGAL Spatial_searching), built eagerly in the constructor so that the const queries, run in
// parallel by TBB, never trigger a lazy build. Distances to meshes: mesh_distance.cpp.
#include "eval/eval.hpp"

#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Simple_cartesian.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <stdexcept>

namespace symgrasp::eval {
namespace {

// Distances need no exact predicates: plain doubles.
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;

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
