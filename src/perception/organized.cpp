// Neighbourhoods through the depth image the points came from: exact 3-D nearest neighbours and
// Euclidean clusters found by scanning pixel windows instead of a kd-tree (a frame's points are
// organized: each is a pixel). No PCL here.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "perception/neighbours.hpp"

namespace symgrasp::perception {
namespace detail {
namespace {

/// The points of one pixel grid: which point each pixel holds (-1 for none), each point's pixel and
/// camera depth, and the pixel half-width that holds every point within a 3-D distance.
class PixelGrid {
 public:
  PixelGrid(const std::vector<Vec3>& points, const std::vector<int>& pixel_of_point, const Intrinsics& K,
            const Pose& world_T_camera)
      : points_(points), K_(K), index_(std::size_t(K.width) * std::size_t(K.height), -1),
        u_(points.size()), v_(points.size()), depth_(points.size()) {
    if (pixel_of_point.size() != points.size())
      throw std::invalid_argument("pixel grid: one pixel per point expected, got " + std::to_string(pixel_of_point.size()) +
                                  " for " + std::to_string(points.size()) + " points");
    const Pose camera_T_world = world_T_camera.inverse();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const int px = pixel_of_point[i];
      if (px < 0 || std::size_t(px) >= index_.size() || index_[std::size_t(px)] >= 0)
        throw std::invalid_argument("pixel grid: pixel " + std::to_string(px) + " is outside the image or holds two points");
      index_[std::size_t(px)] = int(i);
      u_[i] = px % K.width;
      v_[i] = px / K.width;
      depth_[i] = (camera_T_world * points[i]).z();
    }
  }

  /// Pixel half-width around point i that holds every point within `distance` of it (m); -1 when
  /// the bound does not hold (the distance reaches the camera).
  int reach(std::size_t i, double distance) const {
    const double z = depth_[i] - distance;
    if (!(z > 0.0)) return -1;
    const double slant = 1.0 + std::max(std::abs(u_[i] - K_.cx) / K_.fx, std::abs(v_[i] - K_.cy) / K_.fy);
    return int(std::ceil(std::max(K_.fx, K_.fy) * distance * slant / z));
  }

  /// Calls f(j) for every point j != i in the window of half-width w around point i; with `forward`
  /// only those after i in row-major pixel order.
  template <typename F>
  void window(std::size_t i, int w, bool forward, F&& f) const {
    const int u0 = u_[i], v0 = v_[i];
    for (int v = std::max(0, forward ? v0 : v0 - w); v <= std::min(K_.height - 1, v0 + w); ++v) {
      const int first = forward && v == v0 ? u0 + 1 : std::max(0, u0 - w);
      const int* row = index_.data() + std::size_t(v) * std::size_t(K_.width);
      for (int u = first; u <= std::min(K_.width - 1, u0 + w); ++u) {
        const int j = row[u];
        if (j >= 0 && std::size_t(j) != i) f(std::size_t(j));
      }
    }
  }

  const std::vector<Vec3>& points() const { return points_; }

 private:
  const std::vector<Vec3>& points_;
  Intrinsics K_;
  std::vector<int> index_;
  std::vector<int> u_, v_;
  std::vector<double> depth_;
};

class GridNeighbours final : public Neighbours {
 public:
  GridNeighbours(const std::vector<Vec3>& points, const std::vector<int>& pixel_of_point, const Intrinsics& K,
                 const Pose& world_T_camera)
      : grid_(points, pixel_of_point, K, world_T_camera) {}

  void nearest(std::size_t i, int k, std::vector<int>& out) const override {
    constexpr int kMaxHalfWidth = 64;
    const std::vector<Vec3>& pts = grid_.points();
    const Vec3& p = pts[i];
    // Start from the window the previous query needed (neighbouring queries need about the same).
    int w = std::max(2, last_kth_ > 0.0 ? grid_.reach(i, last_kth_) : int(std::ceil(std::sqrt(double(k)) * 0.75)));
    if (w < 0) w = kMaxHalfWidth;
    for (;;) {
      candidates_.clear();
      candidates_.emplace_back(0.0, int(i));
      grid_.window(i, w, false, [&](std::size_t j) { candidates_.emplace_back((pts[j] - p).squaredNorm(), int(j)); });
      const std::size_t keep = std::min<std::size_t>(std::size_t(k), candidates_.size());
      std::nth_element(candidates_.begin(), candidates_.begin() + std::ptrdiff_t(keep - 1), candidates_.end());
      const double kth = std::sqrt(candidates_[keep - 1].first);
      // Exact once the window holds the sphere through the k-th nearest (or every point there is).
      const int needed = keep < std::size_t(k) ? 2 * w : grid_.reach(i, kth);
      if ((needed >= 0 && needed <= w) || w >= kMaxHalfWidth) {
        last_kth_ = kth;
        out.resize(keep);
        for (std::size_t m = 0; m < keep; ++m) out[m] = candidates_[m].second;
        return;
      }
      w = std::min(kMaxHalfWidth, needed < 0 ? kMaxHalfWidth : std::max(needed, w + 1));
    }
  }

 private:
  PixelGrid grid_;
  mutable std::vector<std::pair<double, int>> candidates_;  // one query at a time
  mutable double last_kth_ = 0.0;
};

/// Union-find root with path halving.
int root_of(std::vector<int>& parent, int i) {
  while (parent[std::size_t(i)] != i) {
    parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
    i = parent[std::size_t(i)];
  }
  return i;
}

}  // namespace

std::unique_ptr<Neighbours> pixel_neighbours(const std::vector<Vec3>& points, const std::vector<int>& pixel_of_point,
                                             const Intrinsics& K, const Pose& world_T_camera) {
  return std::make_unique<GridNeighbours>(points, pixel_of_point, K, world_T_camera);
}

}  // namespace detail

std::vector<std::vector<int>> organized_euclidean_clusters(const std::vector<Vec3>& points,
                                                           const std::vector<int>& pixel_of_point, const Intrinsics& K,
                                                           const Pose& world_T_camera, double tolerance, int min_points,
                                                           int max_points) {
  if (!(tolerance > 0.0)) throw std::invalid_argument("organized_euclidean_clusters: tolerance must be > 0");
  const detail::PixelGrid grid(points, pixel_of_point, K, world_T_camera);
  std::vector<int> parent(points.size());
  std::iota(parent.begin(), parent.end(), 0);
  const double t2 = tolerance * tolerance;
  for (std::size_t i = 0; i < points.size(); ++i) {
    int w = grid.reach(i, tolerance);
    if (w < 0) w = std::max(K.width, K.height);  // within tolerance of the camera: every pixel
    grid.window(i, w, true, [&](std::size_t j) {
      if ((points[j] - points[i]).squaredNorm() < t2) {
        const int a = detail::root_of(parent, int(i)), b = detail::root_of(parent, int(j));
        if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);
      }
    });
  }
  // Components in order of their smallest index (the root, which is always the smallest).
  std::vector<int> slot(points.size(), -1);
  std::vector<std::vector<int>> components;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int r = detail::root_of(parent, int(i));
    if (slot[std::size_t(r)] < 0) {
      slot[std::size_t(r)] = int(components.size());
      components.emplace_back();
    }
    components[std::size_t(slot[std::size_t(r)])].push_back(int(i));
  }
  std::vector<std::vector<int>> clusters;
  for (auto& c : components)
    if (int(c.size()) >= std::max(1, min_points) && int(c.size()) <= std::max(1, max_points)) clusters.push_back(std::move(c));
  return clusters;
}

}  // namespace symgrasp::perception
