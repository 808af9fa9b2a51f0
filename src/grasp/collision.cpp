// CollisionMesh: a median-split bounding-volume hierarchy over a mesh's triangles, with exact
// triangle / oriented-box overlap (the separating-axis test of Akenine-Möller, "Fast 3D
// triangle-box overlap testing", JGT 2001, in the box's frame) and line crossings
// (Möller & Trumbore, JGT 1997). Written here rather than taken from CGAL to keep CGAL's
// compile cost out of the grasp module; the queries are few and simple.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "grasp/grasp.hpp"

namespace symgrasp::grasp {

namespace {

struct Triangle {
  Vec3 a, b, c;
  Vec3 normal;  // unit, outward by the right-hand rule
};

struct Node {
  Box3 box;
  int left = -1, right = -1;  // children; both -1 for a leaf
  int first = 0, count = 0;   // leaf range in the permuted triangle order
};

bool boxes_overlap(const Box3& a, const Box3& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

// Slab test of the segment origin + t·dir, t in [t0, t1], against an axis-aligned box.
bool segment_hits_box(const Vec3& origin, const Vec3& inv_dir, double t0, double t1, const Box3& box) {
  for (int k = 0; k < 3; ++k) {
    double ta = (box.min[k] - origin[k]) * inv_dir[k];
    double tb = (box.max[k] - origin[k]) * inv_dir[k];
    if (std::isnan(ta) || std::isnan(tb)) {  // direction parallel to the slab, origin on its plane
      if (origin[k] < box.min[k] || origin[k] > box.max[k]) return false;
      continue;
    }
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// Möller–Trumbore: parameter t of the line's crossing with the triangle, if any.
std::optional<double> line_triangle(const Vec3& origin, const Vec3& dir, const Triangle& tri) {
  const Vec3 e1 = tri.b - tri.a, e2 = tri.c - tri.a;
  const Vec3 p = dir.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-18) return std::nullopt;
  const double inv = 1.0 / det;
  const Vec3 s = origin - tri.a;
  // Inclusive by a hair: a line through a shared edge or vertex hits every face there (rounding
  // could otherwise miss them all); crossings() merges the repeats.
  constexpr double kEdge = 1e-9;
  const double u = s.dot(p) * inv;
  if (u < -kEdge || u > 1.0 + kEdge) return std::nullopt;
  const Vec3 q = s.cross(e1);
  const double v = dir.dot(q) * inv;
  if (v < -kEdge || u + v > 1.0 + kEdge) return std::nullopt;
  return e2.dot(q) * inv;
}

// Separating-axis test of a triangle (in the box's frame) against the box [-h, h].
bool triangle_overlaps_box(const Vec3& v0, const Vec3& v1, const Vec3& v2, const Vec3& h) {
  // 1. The box's face normals (the triangle's bounding box against the box).
  for (int k = 0; k < 3; ++k) {
    const double lo = std::min({v0[k], v1[k], v2[k]}), hi = std::max({v0[k], v1[k], v2[k]});
    if (lo > h[k] || hi < -h[k]) return false;
  }
  // 2. The triangle's normal.
  const Vec3 e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
  const Vec3 n = e0.cross(e1);
  {
    const double d = n.dot(v0);
    const double r = h.x() * std::abs(n.x()) + h.y() * std::abs(n.y()) + h.z() * std::abs(n.z());
    if (std::abs(d) > r) return false;
  }
  // 3. The nine cross products of box axes and triangle edges.
  const Vec3 edges[3] = {e0, e1, e2};
  const Vec3 verts[3] = {v0, v1, v2};
  for (const Vec3& e : edges) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 axis = Vec3::Unit(k).cross(e);
      if (axis.squaredNorm() < 1e-30) continue;
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Vec3& v : verts) {
        const double p = axis.dot(v);
        lo = std::min(lo, p);
        hi = std::max(hi, p);
      }
      const double r = h.x() * std::abs(axis.x()) + h.y() * std::abs(axis.y()) + h.z() * std::abs(axis.z());
      if (lo > r || hi < -r) return false;
    }
  }
  return true;
}

}  // namespace

struct CollisionMesh::Impl {
  std::vector<Triangle> triangles;
  std::vector<Node> nodes;

  int build(int first, int count, std::vector<Box3>& boxes, std::vector<Vec3>& centres, std::vector<int>& order) {
    Node node;
    for (int i = first; i < first + count; ++i) {
      node.box.extend(boxes[order[i]].min);
      node.box.extend(boxes[order[i]].max);
    }
    const int index = int(nodes.size());
    nodes.push_back(node);
    if (count <= 4) {
      nodes[index].first = first;
      nodes[index].count = count;
      return index;
    }
    Box3 centre_box;
    for (int i = first; i < first + count; ++i) centre_box.extend(centres[order[i]]);
    int axis = 0;
    centre_box.extents().maxCoeff(&axis);
    const int mid = first + count / 2;
    std::nth_element(order.begin() + first, order.begin() + mid, order.begin() + first + count,
                     [&](int a, int b) { return centres[a][axis] < centres[b][axis]; });
    const int left = build(first, mid - first, boxes, centres, order);
    const int right = build(mid, first + count - mid, boxes, centres, order);
    nodes[index].left = left;
    nodes[index].right = right;
    return index;
  }
};

CollisionMesh::CollisionMesh(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  std::vector<Triangle> tris;
  tris.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) {
    Triangle t{mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]], Vec3::Zero()};
    const Vec3 n = (t.b - t.a).cross(t.c - t.a);
    if (n.norm() < 1e-16) continue;
    t.normal = n.normalized();
    tris.push_back(t);
  }
  std::vector<Box3> boxes(tris.size());
  std::vector<Vec3> centres(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) {
    boxes[i].extend(tris[i].a);
    boxes[i].extend(tris[i].b);
    boxes[i].extend(tris[i].c);
    centres[i] = (tris[i].a + tris[i].b + tris[i].c) / 3.0;
  }
  std::vector<int> order(tris.size());
  std::iota(order.begin(), order.end(), 0);
  if (!tris.empty()) impl_->build(0, int(tris.size()), boxes, centres, order);
  impl_->triangles.reserve(tris.size());
  for (int i : order) impl_->triangles.push_back(tris[i]);
}

CollisionMesh::~CollisionMesh() = default;
CollisionMesh::CollisionMesh(CollisionMesh&&) noexcept = default;
CollisionMesh& CollisionMesh::operator=(CollisionMesh&&) noexcept = default;

std::size_t CollisionMesh::triangles() const { return impl_->triangles.size(); }

Box3 CollisionMesh::bounds() const { return impl_->nodes.empty() ? Box3{} : impl_->nodes[0].box; }

bool CollisionMesh::intersects(const OrientedBox& box) const {
  if (impl_->nodes.empty()) return false;
  const Pose box_T_world = box.world_T_box.inverse();
  const Eigen::Matrix3d R = box.world_T_box.linear();
  // The box's world-frame axis-aligned bounds, for the hierarchy.
  Box3 world_box;
  const Vec3 c = box.world_T_box.translation();
  const Vec3 r = R.cwiseAbs() * box.half_extents;
  world_box.extend(c - r);
  world_box.extend(c + r);
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Node& node = impl_->nodes[stack.back()];
    stack.pop_back();
    if (!boxes_overlap(node.box, world_box)) continue;
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const Triangle& t = impl_->triangles[i];
        if (triangle_overlaps_box(box_T_world * t.a, box_T_world * t.b, box_T_world * t.c, box.half_extents))
          return true;
      }
      continue;
    }
    stack.push_back(node.left);
    stack.push_back(node.right);
  }
  return false;
}

std::vector<LineCrossing> CollisionMesh::crossings(const Vec3& origin, const Vec3& direction, double t_min,
                                                   double t_max) const {
  std::vector<LineCrossing> out;
  if (impl_->nodes.empty()) return out;
  const Vec3 inv(1.0 / direction.x(), 1.0 / direction.y(), 1.0 / direction.z());
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Node& node = impl_->nodes[stack.back()];
    stack.pop_back();
    if (!segment_hits_box(origin, inv, t_min, t_max, node.box)) continue;
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const Triangle& tri = impl_->triangles[i];
        const auto t = line_triangle(origin, direction, tri);
        if (t && *t >= t_min && *t <= t_max) out.push_back({*t, tri.normal});
      }
      continue;
    }
    stack.push_back(node.left);
    stack.push_back(node.right);
  }
  std::sort(out.begin(), out.end(), [](const LineCrossing& a, const LineCrossing& b) { return a.t < b.t; });
  // A line through a shared edge or vertex crosses two or more faces at one t: one crossing.
  std::vector<LineCrossing> unique;
  for (const LineCrossing& c : out) {
    if (!unique.empty() && std::abs(c.t - unique.back().t) < 1e-9 &&
        (c.normal.dot(direction) > 0) == (unique.back().normal.dot(direction) > 0))
      continue;
    unique.push_back(c);
  }
  return unique;
}

bool CollisionMesh::contains(const Vec3& p) const {
  if (impl_->nodes.empty()) return false;
  const double reach = 2.0 * (bounds().extents().norm() + (p - bounds().center()).norm()) + 1.0;
  // Three fixed, irrational-ish directions: none is likely to run along a mesh edge.
  const Vec3 dirs[3] = {Vec3(0.8017, 0.2673, 0.5345).normalized(), Vec3(-0.3015, 0.9045, 0.3015).normalized(),
                        Vec3(0.2357, -0.4714, -0.8499).normalized()};
  int inside = 0;
  for (const Vec3& d : dirs) inside += crossings(p, d, 0.0, reach).size() % 2 == 1;
  return inside >= 2;
}

}  // namespace symgrasp::grasp
