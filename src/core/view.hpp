// Images and the View: what the sensor hands to completion (docs/CONVENTIONS.md §4).
#pragma once

#include "core/geometry.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace symgrasp {

/// Row-major image, (u, v) = (column, row) with v growing downward (OpenCV convention).
template <typename T>
struct Image {
  int width = 0, height = 0;
  std::vector<T> pixels;
  Image() = default;
  Image(int w, int h, T fill = T{}) : width(w), height(h), pixels(std::size_t(w) * h, fill) {}
  T& at(int u, int v) { return pixels[std::size_t(v) * width + u]; }
  const T& at(int u, int v) const { return pixels[std::size_t(v) * width + u]; }
  bool contains(int u, int v) const { return u >= 0 && v >= 0 && u < width && v < height; }
  bool empty() const { return pixels.empty(); }
};

/// Pinhole intrinsics in pixels; camera frame x right, y down, z forward (OpenCV).
struct Intrinsics {
  int width = 640, height = 480;
  double fx = 525.0, fy = 525.0, cx = 320.0, cy = 240.0;
  /// Pixel of a camera-frame point (z > 0).
  Vec2 project(const Vec3& p_camera) const {
    return {fx * p_camera.x() / p_camera.z() + cx, fy * p_camera.y() / p_camera.z() + cy};
  }
  /// Camera-frame point at depth z (metres, along the optical axis) behind pixel (u, v).
  Vec3 back_project(double u, double v, double z) const {
    return {(u - cx) / fx * z, (v - cy) / fy * z, z};
  }
};

/// One object seen from one camera: everything completion may use. Completion code reads Views
/// and never the simulator; only evaluation and grasp execution see ground truth.
struct View {
  Image<float> depth;            ///< metres along the optical axis; 0 = no return
  Image<std::uint8_t> mask;      ///< 255 where the pixel belongs to this object, else 0
  Intrinsics intrinsics;         ///< of `depth` and `mask`
  Pose world_T_camera = Pose::Identity();
  Cloud cloud;                   ///< the object's points (world frame) with normals toward the camera
  Plane table{Vec3::UnitZ(), 0.0};  ///< supporting plane as perceived, normal pointing up
  Vec3 viewpoint() const { return world_T_camera.translation(); }
  Vec3 up() const { return table.normal; }
  bool has_image() const { return !depth.empty(); }
};

}  // namespace symgrasp
