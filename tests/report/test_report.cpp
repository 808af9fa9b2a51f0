// Tests of symgrasp::report: the renderer against analytic pinhole projections (a cube's
// silhouette, points on known pixels), background read-back, depth testing, blending, lines,
// multisampling, PNG round trips and the panel/thumbnail helpers. Everything renders offscreen
// through OSMesa; no display is needed.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "report/report.hpp"

using namespace symgrasp;
using namespace symgrasp::report;
namespace fs = std::filesystem;

namespace {

const Rgb kWhite{255, 255, 255};

Vec2 project(const RenderCamera& camera, const Vec3& world) {
  return camera.intrinsics.project(camera.world_T_camera.inverse() * world);
}

/// Area of the convex hull of 2-D points (monotone chain), px².
double hull_area(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vec2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  double area = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Vec2& a = h[i];
    const Vec2& b = h[(i + 1) % h.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * std::abs(area);
}

struct Silhouette {
  long area = 0;  // pixels that are not the background
  int umin = 1 << 30, umax = -1, vmin = 1 << 30, vmax = -1;
  double cu = 0, cv = 0;  // centroid
};

Silhouette silhouette(const Image<Rgb>& image, Rgb background = kWhite) {
  Silhouette s;
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u)
      if (image.at(u, v) != background) {
        ++s.area;
        s.umin = std::min(s.umin, u), s.umax = std::max(s.umax, u);
        s.vmin = std::min(s.vmin, v), s.vmax = std::max(s.vmax, v);
        s.cu += u, s.cv += v;
      }
  if (s.area) s.cu /= double(s.area), s.cv /= double(s.area);
  return s;
}

/// The known-answer scene: a 1 m cube (edge 1 m) centred at (0.3, -0.2, 0.5), seen from 3 m
/// along a generic oblique direction by the default 640 × 480 Kinect intrinsics (f = 525 px).
struct CubeScene {
  Vec3 centre{0.3, -0.2, 0.5};
  double half = 0.5;
  RenderCamera camera;
  CubeScene() {
    const Vec3 eye = centre + 3.0 * Vec3(0.8, -0.45, 0.55).normalized();
    camera.world_T_camera = look_at(eye, centre);
  }
  std::vector<Vec2> projected_corners() const {
    std::vector<Vec2> c;
    for (int i = 0; i < 8; ++i)
      c.push_back(project(camera, centre + Vec3((i & 1) ? half : -half, (i & 2) ? half : -half,
                                                (i & 4) ? half : -half)));
    return c;
  }
  void draw(Renderer& r) const {
    Pose T = Pose::Identity();
    T.translation() = centre;
    r.set_camera(camera);
    r.clear();
    r.draw_box(T, Vec3::Constant(half), Colour{0.2f, 0.4f, 0.8f});
  }
};

void expect_cube_matches_projection(int samples) {
  const CubeScene scene;
  Renderer r(640, 480, samples);
  scene.draw(r);
  const Silhouette s = silhouette(r.read());
  const std::vector<Vec2> corners = scene.projected_corners();
  const double area = hull_area(corners);
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (const Vec2& c : corners) {
    umin = std::min(umin, c.x()), umax = std::max(umax, c.x());
    vmin = std::min(vmin, c.y()), vmax = std::max(vmax, c.y());
  }
  ASSERT_GT(umin, 0);
  ASSERT_LT(umax, 639);
  ASSERT_GT(vmin, 0);
  ASSERT_LT(vmax, 479);
  // A pixel counts when its centre is covered: the projected extent [umin, umax] holds the
  // centres ceil(umin)..floor(umax), a width of about umax - umin + 1 - 1 = umax - umin.
  const double area_err = (double(s.area) - area) / area;
  const double w_err = (double(s.umax - s.umin) - (umax - umin)) / (umax - umin);
  const double h_err = (double(s.vmax - s.vmin) - (vmax - vmin)) / (vmax - vmin);
  std::cout << "[ cube KAT ] samples " << samples << ": area " << s.area << " px vs analytic "
            << area << " px (" << 100 * area_err << " %); bbox u " << s.umin << ".." << s.umax
            << " vs " << umin << ".." << umax << ", v " << s.vmin << ".." << s.vmax << " vs "
            << vmin << ".." << vmax << " (width " << 100 * w_err << " %, height " << 100 * h_err
            << " %)\n";
  EXPECT_LT(std::abs(area_err), 0.02);
  EXPECT_LT(std::abs(w_err), 0.02);
  EXPECT_LT(std::abs(h_err), 0.02);
  // Sharper still: every bbox edge within one pixel of the projection.
  EXPECT_NEAR(s.umin, umin, 1.0);
  EXPECT_NEAR(s.umax, umax, 1.0);
  EXPECT_NEAR(s.vmin, vmin, 1.0);
  EXPECT_NEAR(s.vmax, vmax, 1.0);
}

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / "symgrasp_test_report";
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Renderer, ReportsAGlVersionAndStartsWhite) {
  Renderer r(64, 48);
  EXPECT_EQ(r.width(), 64);
  EXPECT_EQ(r.height(), 48);
  const Image<Rgb> image = r.read();
  ASSERT_EQ(image.width, 64);
  ASSERT_EQ(image.height, 48);
  for (const Rgb& p : image.pixels) ASSERT_EQ(p, kWhite);
}

TEST(Renderer, EmptySceneReadsBackTheBackgroundEverywhere) {
  Renderer r(320, 240);
  r.clear(Colour{0.2f, 0.4f, 0.8f});  // exactly 51, 102, 204 in 8 bits
  const Image<Rgb> image = r.read();
  for (const Rgb& p : image.pixels) ASSERT_EQ(p, (Rgb{51, 102, 204}));
}

TEST(Renderer, BadSizesAndSamplesThrowRuntimeErrors) {
  EXPECT_THROW(Renderer(0, 10), std::runtime_error);
  EXPECT_THROW(Renderer(10, -1), std::runtime_error);
  EXPECT_THROW(Renderer(100000, 10), std::runtime_error);
  EXPECT_THROW(Renderer(10, 10, 0), std::runtime_error);
  EXPECT_THROW(Renderer(10, 10, 1024), std::runtime_error);
}

TEST(Projection, ClipMatrixPutsWorldPointsOnTheirIntrinsicsPixels) {
  const CubeScene scene;
  const Eigen::Matrix4d M = clip_T_world(scene.camera, 640, 480);
  for (const Vec3& p : {Vec3(0.3, -0.2, 0.5), Vec3(0.1, 0.2, 0.9), Vec3(0.7, -0.6, 0.0)}) {
    const Eigen::Vector4d clip = M * p.homogeneous();
    const Vec2 uv = project(scene.camera, p);
    const double wx = (clip.x() / clip.w() + 1.0) * 0.5 * 640, wy = (clip.y() / clip.w() + 1.0) * 0.5 * 480;
    EXPECT_NEAR(wx, uv.x() + 0.5, 1e-9);          // GL pixel centres at half-integers
    EXPECT_NEAR(wy, 480 - (uv.y() + 0.5), 1e-9);  // GL rows bottom-up
    const double z = (scene.camera.world_T_camera.inverse() * p).z();
    const double n = scene.camera.near, f = scene.camera.far;
    EXPECT_NEAR(clip.z() / clip.w(), (f + n) / (f - n) - 2 * f * n / ((f - n) * z), 1e-12);
  }
}

TEST(Projection, ScaledIntrinsicsKeepTheImageCorners) {
  Intrinsics k;  // 640 x 480, 525, (320, 240)
  const Intrinsics s = scaled_intrinsics(k, 1280, 960);
  EXPECT_DOUBLE_EQ(s.fx, 1050);
  EXPECT_DOUBLE_EQ(s.cx, 640.5);
  // The image corner (-0.5, -0.5) stays the corner; pixel centres scale about it.
  const Vec3 p(0.1, -0.05, 1.0);
  EXPECT_NEAR(s.project(p).x() + 0.5, 2 * (k.project(p).x() + 0.5), 1e-9);
  EXPECT_NEAR(s.project(p).y() + 0.5, 2 * (k.project(p).y() + 0.5), 1e-9);
}

TEST(Projection, LookingAtCentresTheTargetAndSpansTheFieldOfView) {
  const Vec3 eye(-0.5, 0.3, 1.2), target(0.35, 0.0, 0.05);
  const RenderCamera c = RenderCamera::looking_at(eye, target, 800, 600, 40.0);
  const Vec2 uv = project(c, target);
  EXPECT_NEAR(uv.x(), 399.5, 1e-9);
  EXPECT_NEAR(uv.y(), 299.5, 1e-9);
  // A camera-frame direction 20° above the axis lands on the top edge of the image (v = -0.5).
  const double t = std::tan(20.0 * M_PI / 180.0);
  EXPECT_NEAR(c.intrinsics.project(Vec3(0, -t, 1)).y(), -0.5, 1e-9);
  EXPECT_THROW(RenderCamera::looking_at(eye, eye, 800, 600, 40), std::invalid_argument);
  EXPECT_THROW(RenderCamera::looking_at(eye, target, 800, 600, 180), std::invalid_argument);
}

// Known answer: the rendered cube's silhouette against the convex hull of its 8 projected corners.
TEST(Renderer, CubeSilhouetteMatchesItsAnalyticProjection) { expect_cube_matches_projection(1); }

TEST(Renderer, MultisampledCubeSilhouetteMatchesToo) { expect_cube_matches_projection(4); }

TEST(Renderer, PointsLandOnTheirProjectedPixels) {
  RenderCamera camera = RenderCamera::looking_at(Vec3(-0.4, 0.1, 0.9), Vec3(0.3, 0.0, 0.0), 640, 480, 50.0);
  Renderer r(640, 480);
  r.set_camera(camera);
  const std::vector<Vec3> points = {Vec3(0.3, 0.0, 0.0), Vec3(0.41, -0.137, 0.023), Vec3(0.12, 0.21, 0.15),
                                    Vec3(0.55, 0.3, -0.05), Vec3(0.2, -0.3, 0.31)};
  for (const Vec3& p : points) {
    const Vec2 uv = project(camera, p);
    for (float size : {1.0f, 3.0f, 5.0f}) {
      r.clear();
      r.draw_points({p}, Colour{1, 0, 0}, size);
      const Silhouette s = silhouette(r.read());
      ASSERT_GT(s.area, 0) << "point " << p.transpose() << " size " << size;
      EXPECT_NEAR(s.cu, uv.x(), 1.0) << "size " << size;
      EXPECT_NEAR(s.cv, uv.y(), 1.0) << "size " << size;
      if (size == 1.0f) {
        EXPECT_EQ(s.area, 1);
        // The pixel whose square [u - 0.5, u + 0.5] holds the point (either one on a tie: the
        // first point projects to the image centre, (319.5, 239.5)).
        EXPECT_NEAR(s.umin, uv.x(), 0.5 + 1e-6);
        EXPECT_NEAR(s.vmin, uv.y(), 0.5 + 1e-6);
      }
    }
  }
}

TEST(Renderer, CameraOfAnotherSizeIsScaledToTheRenderer) {
  RenderCamera camera;  // the Kinect's 640 x 480 view of C3
  const Vec3 p(0.35, 0.0, 0.0);
  const Vec2 uv = project(camera, p);
  Renderer r(1280, 960);
  r.set_camera(camera);
  r.clear();
  r.draw_points({p}, Colour{0, 0, 0}, 1.0f);
  const Silhouette s = silhouette(r.read());
  ASSERT_EQ(s.area, 1);
  EXPECT_NEAR(s.umin, 2 * (uv.x() + 0.5) - 0.5, 0.5 + 1e-6);
  EXPECT_NEAR(s.vmin, 2 * (uv.y() + 0.5) - 0.5, 0.5 + 1e-6);
}

TEST(Renderer, CloudWithPerPointColours) {
  const RenderCamera camera = RenderCamera::looking_at(Vec3(0, 0, 2), Vec3(0, 0.001, 0), 200, 200, 40);
  Renderer r(200, 200);
  r.set_camera(camera);
  r.clear();
  Cloud cloud;
  cloud.points = {Vec3(-0.2, 0, 0), Vec3(0.2, 0, 0)};
  r.draw_points(cloud, {Colour{1, 0, 0}, Colour{0, 0, 1}}, 5.0f);
  const Image<Rgb> image = r.read();
  const Vec2 a = project(camera, cloud.points[0]), b = project(camera, cloud.points[1]);
  EXPECT_EQ(image.at(int(std::lround(a.x())), int(std::lround(a.y()))), (Rgb{255, 0, 0}));
  EXPECT_EQ(image.at(int(std::lround(b.x())), int(std::lround(b.y()))), (Rgb{0, 0, 255}));
  EXPECT_THROW(r.draw_points(cloud, {Colour{}, Colour{}, Colour{}}), std::invalid_argument);
  // With normals, dots are lit: a normal facing the light is brighter than one edge-on.
  cloud.normals = {camera.world_T_camera.linear() * Vec3(-0.3, -0.5, -1.0).normalized(),
                   camera.world_T_camera.linear() * Vec3(1, -0.6, 0).normalized()};
  r.clear();
  r.draw_points(cloud, {Colour{1, 1, 1}}, 5.0f);
  const Image<Rgb> lit = r.read();
  EXPECT_GE(lit.at(int(std::lround(a.x())), int(std::lround(a.y()))).r, 250);
  EXPECT_LE(lit.at(int(std::lround(b.x())), int(std::lround(b.y()))).r, 100);
}

TEST(Renderer, DepthTestKeepsTheNearerBoxWhateverTheOrder) {
  const RenderCamera camera = RenderCamera::looking_at(Vec3(-1, 0, 0.3), Vec3(0.5, 0, 0.3), 160, 120, 45);
  const Vec2 centre = project(camera, Vec3(0.5, 0, 0.3));
  Pose near_box = Pose::Identity(), far_box = Pose::Identity();
  near_box.translation() = Vec3(0.2, 0, 0.3);
  far_box.translation() = Vec3(0.8, 0, 0.3);
  for (bool near_first : {true, false}) {
    Renderer r(160, 120);
    r.set_camera(camera);
    r.clear();
    if (near_first) r.draw_box(near_box, Vec3::Constant(0.05), Colour{1, 0, 0});
    r.draw_box(far_box, Vec3::Constant(0.2), Colour{0, 0, 1});
    if (!near_first) r.draw_box(near_box, Vec3::Constant(0.05), Colour{1, 0, 0});
    const Rgb p = r.read().at(int(std::lround(centre.x())), int(std::lround(centre.y())));
    EXPECT_GT(p.r, 50) << "near first: " << near_first;
    EXPECT_EQ(p.b, 0) << "near first: " << near_first;
  }
}

TEST(Renderer, TranslucentPointsBlendOverTheBackground) {
  Renderer r(100, 100);
  r.set_camera(RenderCamera::looking_at(Vec3(0, 0, 1), Vec3(0, 0.001, 0), 100, 100, 40));
  r.clear(Colour{1, 1, 1});
  r.draw_points({Vec3(0, 0, 0)}, Colour{1, 0, 0, 0.5f}, 9.0f);
  const Rgb p = r.read().at(50, 50);
  EXPECT_EQ(p.r, 255);
  EXPECT_NEAR(p.g, 128, 2);
  EXPECT_NEAR(p.b, 128, 2);
}

TEST(Renderer, LinesAreDrawnWithTheirPixelWidth) {
  const RenderCamera camera = RenderCamera::looking_at(Vec3(0, 0, 2), Vec3(0, 0.001, 0), 200, 200, 40);
  for (float width : {1.0f, 2.0f, 6.0f}) {
    Renderer r(200, 200);
    r.set_camera(camera);
    r.clear();
    // Across the image through its centre, ending inside it.
    r.draw_lines({{Vec3(-0.3, 0, 0), Vec3(0.3, 0, 0)}}, Colour{0, 0, 0}, width);
    const Image<Rgb> image = r.read();
    const Vec2 a = project(camera, Vec3(-0.3, 0, 0)), b = project(camera, Vec3(0.3, 0, 0));
    ASSERT_LT(std::abs(a.y() - b.y()), 1e-6);  // horizontal on screen
    const int u = int(std::lround(0.5 * (a.x() + b.x())));
    int thickness = 0;
    for (int v = 0; v < 200; ++v) thickness += image.at(u, v) != kWhite;
    EXPECT_NEAR(thickness, width, 1.0) << "width " << width;
    const Silhouette s = silhouette(image);
    EXPECT_NEAR(s.cu, 0.5 * (a.x() + b.x()), 1.0);
    EXPECT_NEAR(s.cv, a.y(), 1.0);
    EXPECT_NEAR(s.umax - s.umin, b.x() - a.x() + width, 2.0);  // square caps
  }
}

TEST(Renderer, LinesCrossingTheNearPlaneAreClippedNotLost) {
  const RenderCamera camera = RenderCamera::looking_at(Vec3(0, 0, 1), Vec3(1, 0, 1), 200, 200, 60);
  Renderer r(200, 200);
  r.set_camera(camera);
  r.clear();
  // From behind the camera to 2 m in front of it, below the optical axis.
  r.draw_lines({{Vec3(-1, 0, 0.8), Vec3(2, 0, 0.8)}}, Colour{0, 0, 0}, 3.0f);
  const Silhouette s = silhouette(r.read());
  EXPECT_GT(s.area, 100);
  const Vec2 far_end = project(camera, Vec3(2, 0, 0.8));
  EXPECT_NEAR(s.vmin, far_end.y(), 3.0);  // the far end is the line's highest pixel
}

TEST(Renderer, TableAndMeshesDraw) {
  Renderer r(320, 240);
  r.set_camera(RenderCamera{});
  r.clear();
  r.draw_table(0.0, 0.6, -0.3, 0.3, Colour{0.8f, 0.7f, 0.6f});
  Mesh sphere = make_icosphere(0.05, 3);
  Pose T = Pose::Identity();
  T.translation() = Vec3(0.35, 0.0, 0.05);
  r.draw_mesh(transformed(sphere, T), Colour{0.9f, 0.2f, 0.2f});
  const Image<Rgb> image = r.read();
  const Vec2 c = project(r.camera(), Vec3(0.35, 0, 0.05));
  const Rgb at_sphere = image.at(int(std::lround(c.x() / 2)), int(std::lround(c.y() / 2)));
  EXPECT_GT(at_sphere.r, 2 * at_sphere.g);
  EXPECT_THROW(r.draw_table(1, 0, 0, 1, Colour{}), std::invalid_argument);
  EXPECT_THROW(r.draw_box(Pose::Identity(), Vec3(0.1, 0, 0.1), Colour{}), std::invalid_argument);
  Mesh broken = sphere;
  broken.faces.front()[1] = int(broken.vertices.size());
  EXPECT_THROW(r.draw_mesh(broken, Colour{}), std::invalid_argument);
}

TEST(Renderer, InterleavedRenderersKeepTheirOwnImages) {
  Renderer a(50, 40), b(30, 20);
  a.clear(Colour{1, 0, 0});
  b.clear(Colour{0, 1, 0});
  a.draw_points({Vec3(0.35, 0, 0)}, Colour{0, 0, 1}, 1.0f);
  EXPECT_EQ(b.read().at(5, 5), (Rgb{0, 255, 0}));
  EXPECT_EQ(a.read().at(5, 5), (Rgb{255, 0, 0}));
  Renderer c = std::move(a);
  EXPECT_EQ(c.read().at(0, 0), (Rgb{255, 0, 0}));
}

TEST(Images, WritePngReadsBackWithTheSameSizeAndColours) {
  Image<Rgb> image(37, 23, Rgb{10, 20, 30});
  image.at(3, 4) = Rgb{250, 0, 5};
  const fs::path path = temp_dir() / "nested" / "panel.png";
  fs::remove_all(temp_dir() / "nested");
  write_png(image, path);
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_COLOR);  // BGR
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.cols, 37);
  EXPECT_EQ(back.rows, 23);
  EXPECT_EQ(back.at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));
  EXPECT_EQ(back.at<cv::Vec3b>(4, 3), cv::Vec3b(5, 0, 250));
  EXPECT_THROW(write_png(Image<Rgb>(), path), std::runtime_error);
}

TEST(Images, RenderedFigureWritesToPng) {
  const CubeScene scene;
  Renderer r(160, 120, 4);
  scene.draw(r);
  const fs::path path = temp_dir() / "cube.png";
  write_png(r.read(), path);
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_COLOR);
  EXPECT_EQ(back.cols, 160);
  EXPECT_EQ(back.rows, 120);
}

TEST(Images, SideBySideDimensionsAndPadding) {
  const Image<Rgb> a(100, 50, Rgb{1, 2, 3}), b(60, 80, Rgb{4, 5, 6});
  const Image<Rgb> out = side_by_side({a, b});
  EXPECT_EQ(out.width, 100 + 8 + 60);
  EXPECT_EQ(out.height, 80);
  EXPECT_EQ(out.at(0, 15), (Rgb{1, 2, 3}));    // a centred: rows 15..64
  EXPECT_EQ(out.at(0, 14), kWhite);            // padding above it
  EXPECT_EQ(out.at(104, 40), kWhite);          // the gap
  EXPECT_EQ(out.at(108, 0), (Rgb{4, 5, 6}));
  EXPECT_EQ(side_by_side({a, b}, 0, Rgb{0, 0, 0}).width, 160);
  EXPECT_TRUE(side_by_side({}).empty());
}

TEST(Images, ThumbnailShrinksKeepingTheAspect) {
  Image<Rgb> image(640, 480, Rgb{200, 100, 50});
  const Image<Rgb> t = thumbnail(image, 160);
  EXPECT_EQ(t.width, 160);
  EXPECT_EQ(t.height, 120);
  EXPECT_EQ(t.at(80, 60), (Rgb{200, 100, 50}));
  const Image<Rgb> same = thumbnail(image, 1000);
  EXPECT_EQ(same.width, 640);
  EXPECT_THROW(thumbnail(image, 0), std::invalid_argument);
}
