// symgrasp report: offscreen figures without a display. An OpenGL 3.3 core-profile renderer on
// OSMesa (Mesa's software rasteriser, llvmpipe), PNG output through OpenCV, and small image
// helpers for multi-panel figures.
//
// Units and frames: every geometry argument is in metres in the world frame (docs/CONVENTIONS.md
// §2: +x away from the robot, +y to its left, +z up, table top z = 0); widths and sizes on screen
// are in pixels. Cameras follow the OpenCV convention (x right, y down, z forward) and the
// project's pixel convention: pixel (u, v) (column, row) is centred at image coordinates (u, v),
// so a world point lands exactly on the pixel `Intrinsics::project` gives.
//
// Ownership: a Renderer owns one OSMesa context and its GL objects; geometry passed to draw calls
// is copied (uploaded) at once, so callers may free it on return. Images are plain values.
//
// BUILD-NOTES pitfall 4: OSMesa renders black, silently, when the system libGL is linked before
// it. This module links libOSMesa only (never OpenGL::GL, GLEW or VTK), resolves every GL entry
// point through OSMesaGetProcAddress (so a libGL pulled into the process by something else cannot
// intercept the calls) and checks glGetString(GL_VERSION) at start-up.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include "core/core.hpp"

namespace symgrasp::report {

/// 8-bit RGB pixel, in this order (not OpenCV's BGR).
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb& o) const { return !(*this == o); }
};

/// Colour with components in 0..1. Written to 8 bits as round(255·c) with no gamma encoding:
/// Colour{0.2f, 0.4f, 0.8f} reads back as Rgb{51, 102, 204}. `a` < 1 blends over what was drawn
/// before (source-over).
struct Colour {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};

/// Pinhole camera for figures, OpenCV convention like the simulated Kinect (sim's sensor).
struct RenderCamera {
  /// Camera pose (maps camera coordinates to world). Default: the Kinect's view of cell C3
  /// (`default_world_T_camera()`).
  Pose world_T_camera = look_at(Vec3(-0.15, 0, 0.75), Vec3(0.35, 0, 0));
  /// Pixels; pixel (u, v) centred at image coordinates (u, v). Default: Kinect v1, 640 × 480,
  /// f = 525 px. When the renderer's size differs, the intrinsics are scaled to it (see
  /// `Renderer::set_camera`).
  Intrinsics intrinsics;
  double near = 0.05;  ///< near clipping distance along the optical axis, m
  double far = 10.0;   ///< far clipping distance along the optical axis, m

  /// \brief A camera at `eye` looking at `target` (image up as close to world +z as possible).
  /// \param eye, target world points, metres; must differ.
  /// \param width, height image size, pixels (>= 1).
  /// \param vertical_fov_deg full vertical field of view, degrees in (0, 180); square pixels.
  /// The principal point is the image centre ((width − 1)/2, (height − 1)/2) under the
  /// pixel-centre convention, so `target` projects to the middle of the image; fy is set so that
  /// the image's top and bottom edges (v = −0.5 and v = height − 0.5) lie at ±fov/2.
  /// Throws std::invalid_argument for a bad size, field of view or eye == target.
  static RenderCamera looking_at(const Vec3& eye, const Vec3& target, int width, int height,
                                 double vertical_fov_deg);
};

/// \brief The 4 × 4 matrix taking homogeneous world points to OpenGL clip coordinates for a
/// `width` × `height` viewport, built from the intrinsics exactly (no field-of-view
/// approximation). After the divide, window x = u + 0.5 and window y = height − (v + 0.5) for the
/// pixel (u, v) that `Intrinsics::project` gives (GL's pixel centres sit at half-integers and its
/// rows go bottom-up; Renderer::read flips them). Depth maps [near, far] to NDC [−1, 1].
/// `camera.intrinsics` is scaled to `width` × `height` first (as in Renderer::set_camera).
Eigen::Matrix4d clip_T_world(const RenderCamera& camera, int width, int height);

/// \brief Intrinsics rescaled from their own size to `width` × `height` pixels, keeping the
/// pixel-centre convention: u' + 0.5 = (u + 0.5)·width/intrinsics.width (same for v). Identity
/// when the sizes agree.
Intrinsics scaled_intrinsics(const Intrinsics& intrinsics, int width, int height);

/// Offscreen renderer: one OSMesa OpenGL 3.3 core-profile context drawing into its own
/// framebuffer object. Not thread-safe; use one per thread (each call makes its context current
/// on the calling thread, so several Renderers may be interleaved on one thread).
///
/// Draw order: depth testing is on; opaque geometry may be drawn in any order. Geometry with
/// alpha < 1 is blended without writing depth, so draw it after the opaque geometry it should
/// show; overlapping translucent surfaces blend in submission order.
class Renderer {
 public:
  /// \brief Creates the context and compiles the shaders.
  /// \param width, height image size, pixels, 1..8192.
  /// \param samples multisample anti-aliasing samples per pixel; 1 (default) = none, so silhouette
  /// pixels are exactly the pixels whose centres the geometry covers; 4 gives smoother figures.
  /// The camera starts as RenderCamera{} (scaled to this size); the image starts cleared to white.
  /// Throws std::runtime_error naming the problem (bad size, no OSMesa 3.3 core context, GL entry
  /// point missing, glGetString(GL_VERSION) null, shader or framebuffer failure).
  Renderer(int width, int height, int samples = 1);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const;
  int height() const;
  int samples() const;
  /// The camera as set (intrinsics as given, not scaled).
  const RenderCamera& camera() const;

  /// \brief Sets the view. The projection comes from `camera.intrinsics` exactly (clip_T_world);
  /// intrinsics of another size than the renderer's are scaled to it (scaled_intrinsics), so a
  /// 640 × 480 Kinect camera renders the same view at 1280 × 960.
  /// Throws std::invalid_argument when near/far are not 0 < near < far or fx, fy are not > 0.
  void set_camera(const RenderCamera& camera);

  /// \brief Clears colour and depth. \param background default opaque white.
  void clear(const Colour& background = {1.0f, 1.0f, 1.0f, 1.0f});

  /// \brief Draws a triangle mesh (world frame, metres) flat-shaded with per-face normals:
  /// ambient 0.35 + Lambert 0.65 from a light near the camera (a headlight tilted up and to the
  /// left). Lit from either side (open meshes show their inside). `c.a` < 1 blends.
  void draw_mesh(const Mesh& world_mesh, const Colour& c);

  /// \brief Draws points as round dots of `size_px` pixels (default 3; squares below 3 px),
  /// unlit, in one colour. Points are nudged 0.2 % of their distance toward the camera along their
  /// viewing rays, so a cloud sampled on a drawn surface shows on it without moving on screen.
  void draw_points(const std::vector<Vec3>& world_points, const Colour& c, float size_px = 3.0f);

  /// \brief Draws a cloud's points with one colour per point (`per_point.size() == cloud.size()`)
  /// or one colour for all (`per_point.size() == 1`). With normals (`cloud.has_normals()`) the
  /// dots are lit like surfaces (two-sided); without, they are flat.
  /// Throws std::invalid_argument for any other number of colours.
  void draw_points(const Cloud& cloud, const std::vector<Colour>& per_point, float size_px = 3.0f);

  /// \brief Draws line segments (world frame) as screen-aligned quads `width_px` pixels wide with
  /// square caps, built by a geometry shader (core profile forbids relying on wide GL lines), so
  /// any width works. Segments are clipped at the near plane; nudged toward the camera like
  /// points so that lines on drawn surfaces stay visible.
  void draw_lines(const std::vector<std::pair<Vec3, Vec3>>& segments, const Colour& c,
                  float width_px = 2.0f);

  /// \brief Draws a solid oriented box (gripper finger and palm glyphs, obstacles), shaded like a
  /// mesh. \param world_T_box box centre and axes; \param half_extents half sizes along the box's
  /// x, y, z, metres (> 0).
  void draw_box(const Pose& world_T_box, const Vec3& half_extents, const Colour& c);

  /// \brief Draws the table as a slab 2 cm thick whose top is z = 0, over x ∈ [x0, x1],
  /// y ∈ [y0, y1] (metres, world). Throws std::invalid_argument unless x0 < x1 and y0 < y1.
  void draw_table(double x0, double x1, double y0, double y1, const Colour& c);

  /// \brief The image so far, rows top-down (OpenCV order), multisamples resolved. Waits for the
  /// rendering to finish.
  Image<Rgb> read() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief Writes `image` as an 8-bit RGB PNG through a temporary file and a rename (a killed run
/// never leaves half a file). Creates missing parent folders. Throws std::runtime_error naming the
/// path when the image is empty, cannot be encoded or the file cannot be written.
void write_png(const Image<Rgb>& image, const std::filesystem::path& path);

/// \brief Places `panels` left to right with `gap_px` pixels (default 8) of `background`
/// (default white) between them, for paper-like multi-panel figures. Panels of different heights
/// are centred vertically and padded with `background`. An empty list gives an empty image.
Image<Rgb> side_by_side(const std::vector<Image<Rgb>>& panels, int gap_px = 8,
                        Rgb background = {255, 255, 255});

/// \brief Shrinks `image` to `max_width` pixels wide keeping its aspect ratio (cv::resize with
/// INTER_AREA, which averages rather than aliases); an image already that narrow is returned
/// unchanged. Throws std::invalid_argument when max_width < 1.
Image<Rgb> thumbnail(const Image<Rgb>& image, int max_width);

}  // namespace symgrasp::report
