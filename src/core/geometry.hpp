// Geometry value types: vectors, poses, meshes, clouds, boxes, planes and lines. Metres; poses are
// named a_T_b and map b into a (docs/CONVENTIONS.md §2).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace symgrasp {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Pose = Eigen::Isometry3d;  ///< world_T_thing: maps points of `thing` into the world frame.

/// Triangle mesh, vertices in metres in the frame named by its owner; faces index `vertices`,
/// counter-clockwise seen from outside (outward normals by the right-hand rule).
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> faces;
  bool empty() const { return faces.empty(); }
};

/// Point cloud with optional per-point unit normals (normals empty, or one per point).
struct Cloud {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
  std::size_t size() const { return points.size(); }
  bool has_normals() const { return !points.empty() && normals.size() == points.size(); }
};

/// Axis-aligned box; empty (min > max) until a point is added.
struct Box3 {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Vec3& p) { min = min.cwiseMin(p); max = max.cwiseMax(p); }
  bool valid() const { return (min.array() <= max.array()).all(); }
  Vec3 extents() const { return valid() ? Vec3(max - min) : Vec3::Zero(); }
  Vec3 center() const { return 0.5 * (min + max); }
};

/// Plane n·x + d = 0 with unit normal n.
struct Plane {
  Vec3 normal = Vec3::UnitZ();
  double offset = 0.0;
  double signed_distance(const Vec3& p) const { return normal.dot(p) + offset; }
};

/// Infinite line through `point` along unit `direction`.
struct Line {
  Vec3 point = Vec3::Zero();
  Vec3 direction = Vec3::UnitZ();
  double distance(const Vec3& p) const { return (p - point).cross(direction).norm(); }
};

}  // namespace symgrasp
