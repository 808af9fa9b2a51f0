// Cameras for figures: the look-at constructor, rescaling intrinsics to another image size, and
// the exact pinhole projection as an OpenGL clip matrix (pixel (u, v) centred at (u, v)).
#include <cmath>
#include <stdexcept>

#include "report/report.hpp"

namespace symgrasp::report {

RenderCamera RenderCamera::looking_at(const Vec3& eye, const Vec3& target, int width, int height,
                                      double vertical_fov_deg) {
  if (width < 1 || height < 1)
    throw std::invalid_argument("RenderCamera::looking_at: image size must be at least 1 x 1 px");
  if (!(vertical_fov_deg > 0.0 && vertical_fov_deg < 180.0))
    throw std::invalid_argument("RenderCamera::looking_at: vertical field of view must lie in (0, 180) degrees");
  if (!((target - eye).norm() > 0.0))
    throw std::invalid_argument("RenderCamera::looking_at: eye and target coincide");
  RenderCamera camera;
  camera.world_T_camera = look_at(eye, target);
  Intrinsics& k = camera.intrinsics;
  k.width = width;
  k.height = height;
  // The image spans v in [-0.5, height - 0.5]: height pixels across the field of view.
  k.fy = 0.5 * height / std::tan(0.5 * vertical_fov_deg * kPi / 180.0);
  k.fx = k.fy;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return camera;
}

Intrinsics scaled_intrinsics(const Intrinsics& k, int width, int height) {
  if (k.width == width && k.height == height) return k;
  if (k.width < 1 || k.height < 1 || width < 1 || height < 1)
    throw std::invalid_argument("scaled_intrinsics: image sizes must be at least 1 x 1 px");
  const double sx = double(width) / k.width, sy = double(height) / k.height;
  Intrinsics s = k;
  s.width = width;
  s.height = height;
  s.fx = k.fx * sx;
  s.fy = k.fy * sy;
  // Scale about the image's corner (-0.5, -0.5), not about pixel (0, 0)'s centre.
  s.cx = (k.cx + 0.5) * sx - 0.5;
  s.cy = (k.cy + 0.5) * sy - 0.5;
  return s;
}

Eigen::Matrix4d clip_T_world(const RenderCamera& camera, int width, int height) {
  const Intrinsics k = scaled_intrinsics(camera.intrinsics, width, height);
  const double W = width, H = height, n = camera.near, f = camera.far;
  // Rows act on OpenCV camera coordinates (x right, y down, z forward) with w_clip = z.
  // x_ndc = 2(u + 0.5)/W - 1 puts pixel u's centre at window x = u + 0.5 (GL pixel centres are
  // at half-integers); y_ndc = 1 - 2(v + 0.5)/H puts row v at window y = H - (v + 0.5), GL rows
  // counting from the bottom. Depth: z = n -> -1, z = f -> +1.
  Eigen::Matrix4d clip_T_camera = Eigen::Matrix4d::Zero();
  clip_T_camera(0, 0) = 2.0 * k.fx / W;
  clip_T_camera(0, 2) = 2.0 * (k.cx + 0.5) / W - 1.0;
  clip_T_camera(1, 1) = -2.0 * k.fy / H;
  clip_T_camera(1, 2) = 1.0 - 2.0 * (k.cy + 0.5) / H;
  clip_T_camera(2, 2) = (f + n) / (f - n);
  clip_T_camera(2, 3) = -2.0 * f * n / (f - n);
  clip_T_camera(3, 2) = 1.0;
  return clip_T_camera * camera.world_T_camera.inverse().matrix();
}

}  // namespace symgrasp::report
