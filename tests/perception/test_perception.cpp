// Tests of the perception module on depth images rendered analytically here (ray against a bounded
// table plane z = 0, a sphere and an axis-aligned box; nearest hit wins), seen by the project's
// default Kinect pose and intrinsics. Every expected value follows from that geometry, and the
// comment beside it says why.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/core.hpp"
#include "perception/neighbours.hpp"
#include "perception/perception.hpp"

using namespace symgrasp;
using namespace symgrasp::perception;

namespace {

constexpr double kMm = 1e-3;

enum Id : int { kNone = 0, kTable = 1, kSphere = 2, kBox = 3 };

/// A sphere of radius 4 cm resting on the table at C3, and a 6 × 4 × 10 cm box (x × y × z)
/// standing at B4: 6 cm apart in y, so they are two clusters at any tolerance below that.
struct Scene {
  Pose world_T_camera = default_world_T_camera();
  Intrinsics K{};
  bool with_objects = true;
  double r = 0.04;
  Vec3 sphere_c;
  Vec3 box_min, box_max;
  Scene() {
    const Vec2 c3 = table_location("C3").xy;
    const Vec2 b4 = table_location("B4").xy;
    sphere_c = Vec3(c3.x(), c3.y(), r);
    box_min = Vec3(b4.x() - 0.03, b4.y() - 0.02, 0.0);
    box_max = Vec3(b4.x() + 0.03, b4.y() + 0.02, 0.10);
  }
  Vec3 camera() const { return world_T_camera.translation(); }
};

/// What the renderer saw: depth (float, as a sensor gives it), per-pixel hit id and the exact
/// world hit point (double).
struct Render {
  Image<float> depth;
  Image<int> id;
  std::vector<Vec3> hit;  // per pixel, NaN where no hit
};

/// Ray o + t·d with d = R·((u − cx)/fx, (v − cy)/fy, 1): the camera-frame z of the point at t is
/// t itself, so the nearest t is the depth.
Render render(const Scene& s) {
  Render out;
  const int W = s.K.width, H = s.K.height;
  out.depth = Image<float>(W, H, 0.0f);
  out.id = Image<int>(W, H, kNone);
  out.hit.assign(std::size_t(W) * H, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
  const Vec3 o = s.camera();
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const Vec3 d = s.world_T_camera.linear() * s.K.back_project(u, v, 1.0);
      double best = std::numeric_limits<double>::infinity();
      int id = kNone;
      if (d.z() < 0.0) {  // table z = 0 on x ∈ [0, 1], y ∈ [−0.5, 0.5]
        const double t = -o.z() / d.z();
        const Vec3 p = o + t * d;
        if (p.x() >= 0.0 && p.x() <= 1.0 && std::abs(p.y()) <= 0.5) best = t, id = kTable;
      }
      if (s.with_objects) {
        const Vec3 oc = o - s.sphere_c;  // sphere
        const double a = d.dot(d), b = 2.0 * d.dot(oc), c = oc.dot(oc) - s.r * s.r;
        const double disc = b * b - 4.0 * a * c;
        if (disc >= 0.0) {
          const double t = (-b - std::sqrt(disc)) / (2.0 * a);
          if (t > 0.0 && t < best) best = t, id = kSphere;
        }
        double t_near = -std::numeric_limits<double>::infinity();  // box (slabs)
        double t_far = std::numeric_limits<double>::infinity();
        for (int i = 0; i < 3; ++i) {
          const double t1 = (s.box_min[i] - o[i]) / d[i], t2 = (s.box_max[i] - o[i]) / d[i];
          t_near = std::max(t_near, std::min(t1, t2));
          t_far = std::min(t_far, std::max(t1, t2));
        }
        if (t_near <= t_far && t_near > 0.0 && t_near < best) best = t_near, id = kBox;
      }
      if (id != kNone) {
        out.depth.at(u, v) = static_cast<float>(best);
        out.id.at(u, v) = id;
        out.hit[std::size_t(v) * W + u] = o + best * d;
      }
    }
  }
  return out;
}

/// Depth with N(0, 1 mm) added to every valid pixel, draws in row-major order.
Image<float> with_noise(const Image<float>& depth, double sigma) {
  RandomStream rng(StreamKey{2015, "test_perception", "", "", 0, "noise"});
  Image<float> noisy = depth;
  for (float& z : noisy.pixels)
    if (z > 0.0f) z = static_cast<float>(z + rng.gaussian(0.0, sigma));
  return noisy;
}

struct Fixture {
  Scene scene;
  Render clean;
  Perception seen;          // perceive(clean)
  Image<float> noisy;
  Perception seen_noisy;    // perceive(noisy)
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.clean = render(x.scene);
    x.seen = perceive(x.clean.depth, x.scene.K, x.scene.world_T_camera);
    x.noisy = with_noise(x.clean.depth, 1.0 * kMm);
    x.seen_noisy = perceive(x.noisy, x.scene.K, x.scene.world_T_camera);
    return x;
  }();
  return f;
}

/// Objects are sorted by centroid x: the box at B4 (x = 0.25) comes before the sphere at C3 (0.35).
const View& box_view(const Perception& p) { return p.objects.at(0).view; }
const View& sphere_view(const Perception& p) { return p.objects.at(1).view; }

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

/// Distance from a point on or inside-ish the box to its surface (0 on a face).
double box_surface_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  if (outside.norm() > 0.0) return outside.norm();
  double inside = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) inside = std::min({inside, p[i] - lo[i], hi[i] - p[i]});
  return inside;
}

/// Lowest point (world z) of the sphere that a camera at `eye` can see: the bottom of the circle
/// where the tangent cone from the eye touches the sphere. On it the outward normal n satisfies
/// n·w = r/D (w the unit vector centre → eye, D the distance); its lowest member has
/// n_z = (r/D)·w_z − √(1 − (r/D)²)·√(1 − w_z²).
double lowest_visible_sphere_height(const Vec3& c, double r, const Vec3& eye) {
  const Vec3 w = (eye - c).normalized();
  const double q = r / (eye - c).norm();
  const double nz = q * w.z() - std::sqrt(1.0 - q * q) * std::sqrt(1.0 - w.z() * w.z());
  return c.z() + r * nz;
}

/// Pixel (u, v) whose ray passes through world point p.
Vec2 pixel_of(const Vec3& p, const View& view) {
  return view.intrinsics.project(view.world_T_camera.inverse() * p);
}

// ---------------------------------------------------------------------------------------------

TEST(BackProject, RenderedPointsReturnToTheirWorldPoints) {
  const Fixture& f = fixture();
  std::vector<int> pixel;
  const Cloud cloud = back_project(f.clean.depth, f.scene.K, f.scene.world_T_camera, 0.5, 4.0, &pixel);
  ASSERT_EQ(pixel.size(), cloud.size());
  EXPECT_FALSE(cloud.has_normals());
  // Every rendered hit is within the Kinect's 0.5–4 m (docs/CONVENTIONS.md §3: every cell is), so every
  // hit pixel comes back, and only those.
  std::size_t hits = 0;
  for (int id : f.clean.id.pixels) hits += id != kNone;
  EXPECT_EQ(cloud.size(), hits);
  double worst = 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_NE(f.clean.id.pixels[pixel[i]], kNone);
    worst = std::max(worst, (cloud.points[i] - f.clean.hit[pixel[i]]).norm());
  }
  // Only the float rounding of depth separates them: ≈ 1e-7 m at 1 m.
  EXPECT_LT(worst, 1e-6);
  EXPECT_TRUE(std::is_sorted(pixel.begin(), pixel.end()));  // row-major order
}

TEST(BackProject, SkipsInvalidPixelsAndKeepsTheirIndex) {
  Intrinsics K;
  K.width = 4, K.height = 2, K.fx = K.fy = 2.0, K.cx = 1.5, K.cy = 0.5;
  Image<float> depth(4, 2, 0.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  depth.pixels = {0.0f, 1.0f, nan, -1.0f,   // row 0: only (1, 0) valid
                  0.4f, inf, 4.5f, 2.0f};   // row 1: only (3, 1) valid (0.4 < 0.5, 4.5 > 4)
  Pose T = Pose::Identity();
  T.translation() = Vec3(1.0, 2.0, 3.0);
  std::vector<int> pixel;
  const Cloud c = back_project(depth, K, T, 0.5, 4.0, &pixel);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(pixel, (std::vector<int>{1, 7}));
  // (u − cx)/fx·z, (v − cy)/fy·z, z, then + translation.
  EXPECT_LT((c.points[0] - Vec3(1.0 + (1 - 1.5) / 2.0, 2.0 + (0 - 0.5) / 2.0, 4.0)).norm(), 1e-12);
  EXPECT_LT((c.points[1] - Vec3(1.0 + (3 - 1.5) / 2.0 * 2.0, 2.0 + (1 - 0.5) / 2.0 * 2.0, 5.0)).norm(), 1e-12);
  Image<float> wrong(3, 2, 1.0f);
  EXPECT_THROW(back_project(wrong, K, T, 0.5, 4.0), std::invalid_argument);
}

TEST(TablePlane, IsZEqualsZeroWithNormalUp) {
  const Perception& p = fixture().seen;
  const Plane& t = p.table.plane;
  EXPECT_GT(t.normal.z(), 0.0);
  EXPECT_NEAR(t.normal.norm(), 1.0, 1e-12);
  EXPECT_LT(angle_deg(t.normal, Vec3::UnitZ()), 0.5);
  EXPECT_LT(std::abs(t.offset), 1.0 * kMm);
  // Most valid pixels are table; at 1 cm threshold at least all the table pixels are inliers.
  std::size_t table_pixels = 0;
  for (int id : fixture().clean.id.pixels) table_pixels += id == kTable;
  EXPECT_GE(p.table.inliers, table_pixels);
  std::cout << "[ percept  ] table n = " << t.normal.transpose() << ", d = " << t.offset
            << ", inliers " << p.table.inliers << " of " << p.valid_pixels << "\n";
}

TEST(TablePlane, NormalIsOrientedUpWhateverRansacReturns) {
  // Points on z = 0.2 under a camera-less fit: the plane is n = +z, d = −0.2 either way round.
  std::vector<Vec3> pts;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) pts.emplace_back(0.01 * i, 0.01 * j, 0.2);
  const TableFit fit = fit_table_plane(pts, PerceptionOptions{});
  EXPECT_LT(angle_deg(fit.plane.normal, Vec3::UnitZ()), 1e-3);
  EXPECT_NEAR(fit.plane.offset, -0.2, 1e-6);
  EXPECT_EQ(fit.inliers, pts.size());
}

TEST(TablePlane, NoPointsIsAnError) {
  try {
    fit_table_plane({Vec3::Zero(), Vec3::UnitX()}, PerceptionOptions{});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("no table plane found: ", 0), 0u) << e.what();
  }
  const Scene s;
  const Image<float> empty(s.K.width, s.K.height, 0.0f);
  EXPECT_THROW(perceive(empty, s.K, s.world_T_camera), std::runtime_error);
}

TEST(Perceive, FindsExactlyTheTwoObjectsOnTheirTrueSurfaces) {
  const Fixture& f = fixture();
  const Perception& p = f.seen;
  ASSERT_EQ(p.objects.size(), 2u);
  const View& sphere = sphere_view(p);
  const View& box = box_view(p);
  for (const Vec3& q : sphere.cloud.points)
    ASSERT_LT(std::abs((q - f.scene.sphere_c).norm() - f.scene.r), 0.01 * kMm) << q.transpose();
  for (const Vec3& q : box.cloud.points)
    ASSERT_LT(box_surface_distance(q, f.scene.box_min, f.scene.box_max), 0.01 * kMm) << q.transpose();
  // Noiseless, no voxel grid: the cloud is the cluster; the centroid is its mean.
  for (const PerceivedObject& o : p.objects) {
    EXPECT_EQ(o.view.cloud.size(), o.pixels);
    Vec3 mean = Vec3::Zero();
    for (const Vec3& q : o.view.cloud.points) mean += q;
    EXPECT_LT((mean / double(o.pixels) - o.centroid).norm(), 1e-9);
    // Every field of the View is filled.
    EXPECT_TRUE(o.view.has_image());
    EXPECT_EQ(o.view.depth.pixels, f.clean.depth.pixels);
    EXPECT_EQ(o.view.mask.width, f.scene.K.width);
    EXPECT_EQ(o.view.mask.height, f.scene.K.height);
    EXPECT_EQ(o.view.intrinsics.fx, f.scene.K.fx);
    EXPECT_TRUE(o.view.world_T_camera.isApprox(f.scene.world_T_camera, 0.0));
    EXPECT_EQ(o.view.table.normal, p.table.plane.normal);
    EXPECT_EQ(o.view.table.offset, p.table.plane.offset);
    EXPECT_TRUE(o.view.cloud.has_normals());
  }
  // Noiseless table points have height ≈ 0: only object points pass the 3 mm cut. A few of them
  // are not in either cluster: on the box's side face y = −0.08, which the camera (at y = 0)
  // sees at a grazing ≈ 6°, neighbouring pixels land ≈ 1.5 cm apart, more than the 1 cm
  // tolerance, and its far-edge points form clusters under 50 points (a real Kinect returns
  // nothing at such angles). They must stay a small fraction.
  const std::size_t clustered = p.objects[0].pixels + p.objects[1].pixels;
  EXPECT_GE(p.above_table_points, clustered);
  EXPECT_LT(p.above_table_points - clustered, p.above_table_points / 100);
  std::cout << "[ percept  ] " << p.above_table_points << " points above the table, " << clustered
            << " in the two clusters\n";
}

TEST(Perceive, KeepsTheBottomOfEachObject) {
  const Fixture& f = fixture();
  const Perception& p = f.seen;
  ASSERT_EQ(p.objects.size(), 2u);
  // Box: its front face (x = 0.22, facing the camera) is visible down to the table, and only
  // points within 3 mm of the table are cut. So the cluster's lowest point is the lowest box
  // pixel the renderer drew above 3 mm, and that lies within one pixel row of 3 mm: rows on the
  // front face are Δz = (range / fy) / cos(elevation) apart at its bottom edge (≈ 3.6 mm here:
  // the ray comes down at ≈ 64°), so the lowest kept point is at most 3 mm + Δz, well under 1 cm.
  double box_min_h = 1.0;
  for (const Vec3& q : box_view(p).cloud.points) box_min_h = std::min(box_min_h, q.z());
  double rendered_min_h = 1.0;
  for (std::size_t i = 0; i < f.clean.hit.size(); ++i)
    if (f.clean.id.pixels[i] == kBox && f.clean.hit[i].z() >= 3.1 * kMm &&
        std::abs(f.clean.hit[i].x() - f.scene.box_min.x()) < 1e-9)  // on the front face
      rendered_min_h = std::min(rendered_min_h, f.clean.hit[i].z());
  const Vec3 front_bottom(f.scene.box_min.x(), 0.5 * (f.scene.box_min.y() + f.scene.box_max.y()), 0.0);
  const Vec3 ray = front_bottom - f.scene.camera();
  const double elevation = std::asin(-ray.z() / ray.norm());
  const double row_dz = ray.norm() / f.scene.K.fy / std::cos(elevation);
  EXPECT_GT(row_dz, 2.0 * kMm);
  EXPECT_LT(row_dz, 5.0 * kMm);
  EXPECT_NEAR(box_min_h, rendered_min_h, 1e-6);  // the same pixel (float depth: ≈ 1e-7 m)
  EXPECT_LE(box_min_h, 3.0 * kMm + row_dz);
  EXPECT_GE(box_min_h, 3.0 * kMm - 0.01 * kMm);
  // Sphere: from 56° above, the lowest point the camera sees is where the tangent cone touches,
  // ≈ 18 mm up (lowest_visible_sphere_height); nothing is cut there, so the cluster holds EVERY
  // pixel the renderer drew on the sphere, and no other.
  const double h_star = lowest_visible_sphere_height(f.scene.sphere_c, f.scene.r, f.scene.camera());
  EXPECT_GT(h_star, 15.0 * kMm);
  EXPECT_LT(h_star, 22.0 * kMm);
  double sphere_min_h = 1.0;
  for (const Vec3& q : sphere_view(p).cloud.points) sphere_min_h = std::min(sphere_min_h, q.z());
  EXPECT_GE(sphere_min_h, h_star - 0.01 * kMm);  // nothing below the tangent circle is visible
  EXPECT_LT(sphere_min_h, h_star + 3.0 * kMm);   // and the pixels reach close to it
  const View& sphere = sphere_view(p);
  for (std::size_t i = 0; i < sphere.mask.pixels.size(); ++i)
    ASSERT_EQ(sphere.mask.pixels[i] == 255, f.clean.id.pixels[i] == kSphere) << "pixel " << i;
  // Box: the mask holds only box pixels, and every box pixel more than 4 mm up except some on
  // the side face y = −0.08 that the camera sees at a grazing ≈ 6° (see the test above).
  const View& box = box_view(p);
  std::size_t well_seen = 0, box_above_4mm = 0, box_above_4mm_missing = 0;
  for (std::size_t i = 0; i < box.mask.pixels.size(); ++i) {
    const bool is_box = f.clean.id.pixels[i] == kBox;
    if (box.mask.pixels[i] == 255) {
      ASSERT_TRUE(is_box) << "pixel " << i;
    }
    if (!is_box || f.clean.hit[i].z() < 4.0 * kMm) continue;
    ++box_above_4mm;
    const Vec3& h = f.clean.hit[i];
    if (box.mask.pixels[i] != 255) {
      ++box_above_4mm_missing;
      ASSERT_LT(std::abs(h.y() - f.scene.box_max.y()), 1e-9) << "pixel " << i << " hit " << h.transpose();
    } else {
      ++well_seen;
    }
  }
  EXPECT_GT(well_seen, 1900u);
  std::cout << "[ percept  ] sphere " << p.objects[1].pixels << " px, lowest " << sphere_min_h / kMm
            << " mm (tangent circle " << h_star / kMm << " mm); box " << p.objects[0].pixels
            << " px, lowest " << box_min_h / kMm << " mm (row spacing " << row_dz / kMm
            << " mm), " << box_above_4mm_missing << " of " << box_above_4mm
            << " box pixels above 4 mm not clustered\n";
}

TEST(Perceive, NormalsPointOutwardAndTowardTheCamera) {
  const Fixture& f = fixture();
  const Perception& p = f.seen;
  ASSERT_EQ(p.objects.size(), 2u);
  const Vec3 cam = f.scene.camera();
  for (const PerceivedObject& o : p.objects)
    for (std::size_t i = 0; i < o.view.cloud.size(); ++i) {
      const Vec3& q = o.view.cloud.points[i];
      const Vec3& n = o.view.cloud.normals[i];
      ASSERT_NEAR(n.norm(), 1.0, 1e-9);
      ASSERT_GT(n.dot(cam - q), 0.0) << q.transpose();
    }
  const View& sphere = sphere_view(p);
  double worst = 1.0;
  for (std::size_t i = 0; i < sphere.cloud.size(); ++i)
    worst = std::min(worst, sphere.cloud.normals[i].dot((sphere.cloud.points[i] - f.scene.sphere_c).normalized()));
  EXPECT_GT(worst, 0.9);
  // Box faces away from their edges (1 cm margin > the ≈ 5 mm reach of 20 neighbours): the top
  // face's normal is +z, the front face's (x = 0.22, toward the camera) is −x.
  const View& box = box_view(p);
  const Vec3 lo = f.scene.box_min, hi = f.scene.box_max;
  std::size_t top = 0, front = 0;
  for (std::size_t i = 0; i < box.cloud.size(); ++i) {
    const Vec3& q = box.cloud.points[i];
    const Vec3& n = box.cloud.normals[i];
    const bool inner_x = q.x() > lo.x() + 0.01 && q.x() < hi.x() - 0.01;
    const bool inner_y = q.y() > lo.y() + 0.01 && q.y() < hi.y() - 0.01;
    const bool inner_z = q.z() > lo.z() + 0.01 && q.z() < hi.z() - 0.01;
    if (std::abs(q.z() - hi.z()) < 1e-5 && inner_x && inner_y) {
      ++top;
      EXPECT_GT(n.z(), 0.99) << q.transpose();
    }
    if (std::abs(q.x() - lo.x()) < 1e-5 && inner_y && inner_z) {
      ++front;
      EXPECT_LT(n.x(), -0.99) << q.transpose();
    }
  }
  EXPECT_GT(top, 50u);
  EXPECT_GT(front, 50u);
  std::cout << "[ percept  ] sphere worst outward dot " << worst << "; box top " << top
            << " pts, front " << front << " pts\n";
}

TEST(EstimateNormals, UsesTheGivenViewpointNotTheOrigin) {
  // docs/BUILDING.md, pitfall 11: PCL's default viewpoint is (0, 0, 0), below the box top (z = 0.1): oriented
  // toward it the top face's normals would point down. With the camera they point up.
  const Fixture& f = fixture();
  ASSERT_EQ(f.seen.objects.size(), 2u);
  std::vector<Vec3> top;
  for (const Vec3& q : box_view(f.seen).cloud.points)
    if (std::abs(q.z() - f.scene.box_max.z()) < 1e-5 && q.x() > 0.23 && q.x() < 0.27 &&
        q.y() > -0.11 && q.y() < -0.09)
      top.push_back(q);
  ASSERT_GT(top.size(), 50u);
  const Cloud toward_camera = estimate_normals(top, f.scene.camera(), 20);
  const Cloud toward_origin = estimate_normals(top, Vec3::Zero(), 20);
  ASSERT_EQ(toward_camera.normals.size(), top.size());
  EXPECT_EQ(toward_camera.points, top);
  for (std::size_t i = 0; i < top.size(); ++i) {
    EXPECT_GT(toward_camera.normals[i].z(), 0.999);
    EXPECT_LT(toward_origin.normals[i].z(), -0.999);
  }
}

TEST(EstimateNormals, TooFewNeighboursFaceTheViewpoint) {
  // Two points: PCA needs 3, PCL returns NaN; the fallback is the unit direction to the viewpoint.
  const std::vector<Vec3> two = {Vec3(0, 0, 0), Vec3(0.01, 0, 0)};
  const Vec3 vp(0.3, 0.4, 1.2);
  const Cloud c = estimate_normals(two, vp, 20);
  ASSERT_EQ(c.normals.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_LT((c.normals[i] - (vp - two[i]).normalized()).norm(), 1e-12);
  EXPECT_TRUE(estimate_normals({}, vp, 20).points.empty());
  EXPECT_THROW(estimate_normals(two, vp, 2), std::invalid_argument);
}

/// A square grid of `pitch` (m) in the plane z = 0, n × n points, each moved along z by Gaussian
/// noise of standard deviation `sigma` (m).
std::vector<Vec3> noisy_grid(int n, double pitch, double sigma, std::uint64_t seed) {
  RandomStream rng(StreamKey{seed, "test_perception", "grid", "", 0, "noise"});
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out.emplace_back(i * pitch, j * pitch, sigma * rng.gaussian());
  return out;
}

TEST(CloudScale, MeasuresTheSpacingAndTheNoiseOfANoisyPlane) {
  // A 2.5 mm grid with 1 mm noise along the normal, about a real Kinect capture at 1 m. The spacing
  // is the grid's area per point on the tangent plane, the pitch, up to the 30 neighbours of a grid
  // filling a disc only roughly (10 %); the residual off a 30-point local plane is σ up to the
  // (k − 3)/k of a fitted plane's degrees of freedom and the sampling of the median.
  const CloudScale s = measure_cloud_scale(noisy_grid(60, 2.5 * kMm, 1.0 * kMm, 1));
  EXPECT_EQ(s.samples, 450u);  // every 8th of the 3600 points: at most 500 samples
  EXPECT_NEAR(s.spacing, 2.5 * kMm, 0.25 * kMm);
  EXPECT_NEAR(s.noise, 0.95 * kMm, 0.12 * kMm);
  // Noise-free, the residual vanishes; the spacing is still the pitch.
  const CloudScale clean = measure_cloud_scale(noisy_grid(40, 2.0 * kMm, 0.0, 1));
  EXPECT_NEAR(clean.spacing, 2.0 * kMm, 0.2 * kMm);
  EXPECT_LT(clean.noise, 1e-9);
  EXPECT_EQ(measure_cloud_scale(noisy_grid(5, 2.0 * kMm, 0.0, 1)).samples, 0u);  // 25 < 30 points
}

TEST(CloudScale, NeighboursFollowTheTiltFormulaWithinTheirBounds) {
  // k = 2√π σ / (s θ) with θ = 0.05 rad: σ = 1.15 mm at s = 2.45 mm (a real capture) gives 33.3.
  EXPECT_EQ(normal_neighbours_for({2.45 * kMm, 1.15 * kMm, 100}, 5000), 33);
  EXPECT_EQ(normal_neighbours_for({1.0 * kMm, 0.0, 100}, 5000), 10);           // noise-free: the floor
  EXPECT_EQ(normal_neighbours_for({1.0 * kMm, 10.0 * kMm, 100}, 5000), 200);   // the ceiling
  EXPECT_EQ(normal_neighbours_for({1.0 * kMm, 10.0 * kMm, 100}, 300), 100);    // a third of the cloud
  EXPECT_EQ(normal_neighbours_for({}, 5000), 10);                              // not measured
}

TEST(CloudScale, DepthStepsAreNotReadAsANoiseFreeSurface) {
  // A dense cloud (0.7 mm grid) of a slope z = 0.15 x quantized into 3 mm depth steps, as a
  // disparity sensor at 1 m quantizes depth: terraces 20 mm wide. The 30 nearest neighbours of
  // most points lie on one terrace, exactly coplanar (noise zero, k at its floor, normals straight
  // up, 8.5° off the slope); measured over a 7.5 mm disc most neighbourhoods straddle a step.
  std::vector<Vec3> terraces;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) {
      const double x = i * 0.7 * kMm, y = j * 0.7 * kMm;
      terraces.emplace_back(x, y, std::floor(0.15 * x / (3.0 * kMm)) * 3.0 * kMm);
    }
  EXPECT_LT(measure_cloud_scale(terraces, 30).noise, 1e-9);
  EXPECT_GT(choose_normal_neighbours(terraces), 30);
}

TEST(EstimateNormals, FromTheCloudAreAccurateUnderNoiseWhereTwentyNeighboursAreNot) {
  // The paper's cut: about 1.4 mm of noise at under 1 mm spacing. Twenty neighbours span a disc of
  // about 2 mm radius, over which the normal tilts by 2σs/(√π r²) ≈ 16° an axis; the chosen k
  // keeps it near 3° an axis (the median of the tilt's magnitude is 1.18 times that). Median angle
  // to the true normal +z.
  const std::vector<Vec3> grid = noisy_grid(70, 0.8 * kMm, 1.4 * kMm, 2);
  auto median_tilt_deg = [&](int k) {
    const Cloud c = estimate_normals(grid, Vec3(0.03, 0.03, 1.0), k);
    std::vector<double> tilt;
    for (const Vec3& n : c.normals) tilt.push_back(std::acos(std::min(1.0, n.z())) * 180.0 / kPi);
    std::nth_element(tilt.begin(), tilt.begin() + std::ptrdiff_t(tilt.size() / 2), tilt.end());
    return tilt[tilt.size() / 2];
  };
  const double chosen = median_tilt_deg(kNeighboursFromCloud), twenty = median_tilt_deg(20);
  EXPECT_LT(chosen, 5.0);
  EXPECT_GT(twenty, 2.0 * chosen);
}

TEST(Perceive, MasksHoldEachClusterAndAreDisjoint) {
  const Fixture& f = fixture();
  const Perception& p = f.seen;
  ASSERT_EQ(p.objects.size(), 2u);
  for (std::size_t k = 0; k < p.objects.size(); ++k) {
    const View& view = p.objects[k].view;
    const View& other = p.objects[1 - k].view;
    std::size_t set = 0;
    for (std::uint8_t m : view.mask.pixels) {
      ASSERT_TRUE(m == 0 || m == 255);
      set += m == 255;
    }
    EXPECT_EQ(set, p.objects[k].pixels);
    // Each point projects back onto the integer pixel it came from (float depth: ≈ 1e-4 px).
    for (const Vec3& q : view.cloud.points) {
      const Vec2 uv = pixel_of(q, view);
      const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
      ASSERT_LT((uv - Vec2(u, v)).norm(), 1e-3);
      ASSERT_EQ(view.mask.at(u, v), 255);
      ASSERT_EQ(other.mask.at(u, v), 0);
    }
  }
  for (std::size_t i = 0; i < p.objects[0].view.mask.pixels.size(); ++i)
    ASSERT_FALSE(p.objects[0].view.mask.pixels[i] == 255 && p.objects[1].view.mask.pixels[i] == 255);
}

TEST(VoxelDownsample, OnePointPerSquareCentimetre) {
  // 200 × 200 points at 1 mm pitch on a 0.2 m × 0.2 m patch of z = 0.1, offset by 0.5 mm so that
  // no point lies on a voxel boundary (multiples of 1 cm): 400 occupied 1 cm voxels = area / 1 cm².
  std::vector<Vec3> patch;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) patch.emplace_back(0.0005 + 0.001 * i, 0.0005 + 0.001 * j, 0.1);
  const std::vector<Vec3> down = voxel_downsample(patch, 0.01);
  const double expected = (0.2 * 0.2) / (0.01 * 0.01);
  EXPECT_NEAR(double(down.size()), expected, 0.2 * expected);
  for (const Vec3& q : down) {
    EXPECT_NEAR(q.z(), 0.1, 1e-6);
    EXPECT_GE(q.x(), 0.0);
    EXPECT_LE(q.x(), 0.2);
  }
  EXPECT_EQ(voxel_downsample(patch, 0.0), patch);
  EXPECT_EQ(voxel_downsample(patch, -1.0), patch);
  std::cout << "[ percept  ] 1 cm voxels: " << patch.size() << " -> " << down.size() << " points\n";
}

TEST(Perceive, VoxelSizeDownsamplesEachObjectBeforeNormals) {
  const Fixture& f = fixture();
  PerceptionOptions o;
  o.voxel_size = 0.005;
  const Perception p = perceive(f.clean.depth, f.scene.K, f.scene.world_T_camera, o);
  ASSERT_EQ(p.objects.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const PerceivedObject& obj = p.objects[k];
    EXPECT_EQ(obj.pixels, f.seen.objects[k].pixels);  // mask and pixel count: the full cluster
    EXPECT_LT(obj.view.cloud.size(), obj.pixels / 2);
    ASSERT_TRUE(obj.view.cloud.has_normals());
    for (std::size_t i = 0; i < obj.view.cloud.size(); ++i)
      ASSERT_GT(obj.view.cloud.normals[i].dot(f.scene.camera() - obj.view.cloud.points[i]), 0.0);
  }
}

TEST(Perceive, OnlyTheTableGivesNoObjects) {
  Scene s;
  s.with_objects = false;
  const Render r = render(s);
  const Perception p = perceive(r.depth, s.K, s.world_T_camera);
  EXPECT_TRUE(p.objects.empty());
  EXPECT_EQ(p.above_table_points, 0u);
  EXPECT_LT(angle_deg(p.table.plane.normal, Vec3::UnitZ()), 0.01);
}

TEST(Perceive, SurvivesOneMillimetreDepthNoise) {
  const Fixture& f = fixture();
  const Perception& p = f.seen_noisy;
  ASSERT_EQ(p.objects.size(), 2u);
  // The plane within 2 mm where the objects stand (and at the world origin), normal up.
  const Plane& t = p.table.plane;
  EXPECT_GT(t.normal.z(), 0.0);
  EXPECT_LT(std::abs(t.offset), 2.0 * kMm);
  EXPECT_LT(std::abs(t.signed_distance(Vec3(0.35, 0.0, 0.0))), 2.0 * kMm);
  EXPECT_LT(std::abs(t.signed_distance(Vec3(0.25, -0.10, 0.0))), 2.0 * kMm);
  EXPECT_LT(angle_deg(t.normal, Vec3::UnitZ()), 0.5);
  std::cout << "[ percept  ] noisy table: d = " << t.offset / kMm << " mm, tilt "
            << angle_deg(t.normal, Vec3::UnitZ()) << " deg; objects " << p.objects[0].pixels << " + "
            << p.objects[1].pixels << " px\n";
  // Same objects as without noise: centroids within a few millimetres, about as many pixels.
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_LT((p.objects[k].centroid - f.seen.objects[k].centroid).norm(), 3.0 * kMm);
    EXPECT_NEAR(double(p.objects[k].pixels), double(f.seen.objects[k].pixels),
                0.1 * f.seen.objects[k].pixels);
  }
  // Sphere points within a few σ of its surface (noise is along the ray, σ = 1 mm).
  std::size_t far = 0;
  for (const Vec3& q : sphere_view(p).cloud.points)
    far += std::abs((q - f.scene.sphere_c).norm() - f.scene.r) > 5.0 * kMm;
  EXPECT_LT(far, sphere_view(p).cloud.size() / 100);
}

TEST(Perceive, SameInputGivesBitIdenticalOutput) {
  const Fixture& f = fixture();
  const Perception again = perceive(f.noisy, f.scene.K, f.scene.world_T_camera);
  const Perception& first = f.seen_noisy;
  EXPECT_EQ(again.table.plane.normal, first.table.plane.normal);
  EXPECT_EQ(again.table.plane.offset, first.table.plane.offset);
  EXPECT_EQ(again.table.inliers, first.table.inliers);
  ASSERT_EQ(again.objects.size(), first.objects.size());
  for (std::size_t k = 0; k < first.objects.size(); ++k) {
    EXPECT_EQ(again.objects[k].view.cloud.points, first.objects[k].view.cloud.points);
    EXPECT_EQ(again.objects[k].view.cloud.normals, first.objects[k].view.cloud.normals);
    EXPECT_EQ(again.objects[k].view.mask.pixels, first.objects[k].view.mask.pixels);
    EXPECT_EQ(again.objects[k].centroid, first.objects[k].centroid);
  }
}

TEST(ViewFromCloud, OrientsNormalsTowardTheViewpointAndSetsPoseAndTable) {
  // The upper hemisphere of a 5 cm sphere centred 5 cm above the table, seen from above and in
  // front: estimated normals face the viewpoint, and where the surface faces it they are radial.
  RandomStream rng(StreamKey{2015, "test_perception", "", "", 0, "view_from_cloud"});
  const Vec3 c(0.3, 0.0, 0.05);
  Cloud cloud;
  while (cloud.size() < 3000) {
    const Vec3 n = rng.unit_vector();
    if (n.z() >= 0.0) cloud.points.push_back(c + 0.05 * n);
  }
  const Vec3 vp(-0.2, 0.1, 0.8);
  const View view = view_from_cloud(cloud, vp);
  EXPECT_FALSE(view.has_image());
  ASSERT_TRUE(view.cloud.has_normals());
  EXPECT_EQ(view.cloud.points, cloud.points);
  std::size_t faced = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vec3& q = cloud.points[i];
    const Vec3& n = view.cloud.normals[i];
    ASSERT_NEAR(n.norm(), 1.0, 1e-9);
    ASSERT_GE(n.dot(vp - q), 0.0);
    const Vec3 radial = (q - c).normalized();
    if (radial.dot((vp - q).normalized()) > 0.3) {
      ++faced;
      EXPECT_GT(n.dot(radial), 0.95);
    }
  }
  EXPECT_GT(faced, 1000u);
  // Pose at the viewpoint, optical axis (+z of the camera) toward the centroid.
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& q : cloud.points) centroid += q;
  centroid /= double(cloud.size());
  EXPECT_LT((view.viewpoint() - vp).norm(), 1e-12);
  EXPECT_LT(angle_deg(view.world_T_camera.linear().col(2), centroid - vp), 1e-6);
  // Table: normal up, through the lowest point (the hemisphere's rim, z ≈ 0.05).
  EXPECT_EQ(view.up(), Vec3::UnitZ());
  double lowest = 1.0;
  for (const Vec3& q : cloud.points) lowest = std::min(lowest, view.table.signed_distance(q));
  EXPECT_NEAR(lowest, 0.0, 1e-12);
  // Given normals are kept as they are.
  Cloud with = cloud;
  with.normals.assign(cloud.size(), Vec3::UnitX());
  EXPECT_EQ(view_from_cloud(with, vp).cloud.normals, with.normals);
  EXPECT_THROW(view_from_cloud(Cloud{}, vp), std::invalid_argument);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The organized steps perceive takes against the kd-tree ones they replace: the same clusters, the
// same neighbours (up to ties at the k-th distance), hence the same normals.

namespace {

/// The noisy frame's points within [3 mm, 0.5 m] above the true table, with their pixels.
struct AboveTable {
  std::vector<Vec3> points;
  std::vector<int> pixels;
};

AboveTable above_table(const Fixture& f) {
  std::vector<int> pixel;
  const Cloud all = back_project(f.noisy, f.scene.K, f.scene.world_T_camera, 0.5, 4.0, &pixel);
  AboveTable a;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all.points[i].z() >= 0.003 && all.points[i].z() <= 0.5) a.points.push_back(all.points[i]), a.pixels.push_back(pixel[i]);
  return a;
}

}  // namespace

TEST(OrganizedClusters, AreTheEuclideanClustersFoundThroughTheImage) {
  const AboveTable a = above_table(fixture());
  ASSERT_GT(a.points.size(), 1000u);
  for (double tolerance : {0.004, 0.01, 0.03}) {
    const auto organized = organized_euclidean_clusters(a.points, a.pixels, fixture().scene.K, fixture().scene.world_T_camera,
                                                        tolerance, 1, 1000000);
    const auto kdtree = euclidean_clusters(a.points, tolerance, 1, 1000000);
    EXPECT_EQ(organized, kdtree) << "tolerance " << tolerance;
  }
  EXPECT_THROW(organized_euclidean_clusters(a.points, std::vector<int>(a.points.size(), 0), fixture().scene.K,
                                            fixture().scene.world_T_camera, 0.01, 1, 10),
               std::invalid_argument);  // two points on one pixel
}

TEST(PixelNeighbours, AreTheKdTreesNearestNeighbours) {
  const Fixture& f = fixture();
  const View& box = box_view(f.seen_noisy);
  // The box's cluster again, with its pixels (perceive keeps the points in pixel order).
  const AboveTable a = above_table(f);
  std::vector<Vec3> points;
  std::vector<int> pixels;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    if (box.mask.pixels[std::size_t(a.pixels[i])]) points.push_back(a.points[i]), pixels.push_back(a.pixels[i]);
  ASSERT_GT(points.size(), 500u);
  const auto grid = detail::pixel_neighbours(points, pixels, f.scene.K, f.scene.world_T_camera);
  const auto tree = detail::kdtree_neighbours(points);
  for (int k : {10, 30, 100}) {
    std::size_t differ = 0;
    std::vector<int> g, t;
    for (std::size_t i = 0; i < points.size(); ++i) {
      grid->nearest(i, k, g);
      tree->nearest(i, k, t);
      ASSERT_EQ(g.size(), t.size());
      std::sort(g.begin(), g.end());
      std::sort(t.begin(), t.end());
      if (g == t) continue;
      ++differ;
      // A different set can only swap points at the k-th distance (the kd-tree measures in float).
      double kth = 0;
      for (int j : t) kth = std::max(kth, (points[std::size_t(j)] - points[i]).norm());
      for (int j : g) EXPECT_NEAR((points[std::size_t(j)] - points[i]).norm(), std::min(kth, (points[std::size_t(j)] - points[i]).norm()), 1e-6);
      for (int j : g) {
        if (!std::binary_search(t.begin(), t.end(), j)) {
          EXPECT_NEAR((points[std::size_t(j)] - points[i]).norm(), kth, 1e-6);
        }
      }
    }
    EXPECT_LT(differ, points.size() / 100) << "k " << k;
  }
  // The normals perceive gives are those of the kd-tree's neighbourhoods.
  const Cloud by_tree = estimate_normals(points, f.scene.world_T_camera.translation(), 30);
  const Cloud by_grid = detail::pca_normals(points, f.scene.world_T_camera.translation(), 30, *grid);
  double worst = 0;
  for (std::size_t i = 0; i < points.size(); ++i) worst = std::max(worst, angle_deg(by_tree.normals[i], by_grid.normals[i]));
  EXPECT_LT(worst, 1.0);
}
