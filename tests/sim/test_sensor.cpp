// Known answers of the ray caster and the Kinect sensor model.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <set>

#include "sim/sim.hpp"

using namespace symgrasp;
using namespace symgrasp::sim;

namespace {

// Camera at the origin looking along world +x: camera z = world x, camera x = world -y,
// camera y = world -z. The projector (camera +x) is at world (0, -0.075, 0).
KinectCamera forward_camera() {
  KinectCamera cam;
  cam.world_T_camera = look_at(Vec3::Zero(), Vec3::UnitX());
  return cam;
}

// A square wall of half-size h at world x = d, turned by `yaw` about the world z axis.
Mesh wall(double d, double h = 5.0, double yaw = 0.0) {
  Mesh m;
  m.vertices = {{0, -h, -h}, {0, h, -h}, {0, h, h}, {0, -h, h}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  for (Vec3& v : m.vertices) v = R * v + Vec3(d, 0, 0);
  return m;
}

Scene bare(std::vector<Mesh> meshes) {
  Scene s;
  s.has_table = false;
  for (auto& m : meshes) s.objects.push_back({"m", std::move(m), Pose::Identity(), false});
  return s;
}

SensorOptions noise_only(const std::string& model) {
  SensorOptions o;
  EXPECT_TRUE(StringToNoiseKind(model, &o.noise.model)) << model;
  o.shadow = o.edges = o.grazing = o.holes = false;
  return o;
}

RandomStream stream(std::uint64_t seed = 1) { return RandomStream(StreamKey{seed, "test", "wall", "-", 0, "noise"}); }

}  // namespace

TEST(RayCaster, FrontoParallelPlaneAtOneMetre) {
  const RayCaster caster(bare({wall(1.0)}));
  const KinectCamera cam = forward_camera();
  const Render r = caster.render(cam.intrinsics, cam.world_T_camera);
  for (int v = 0; v < 480; v += 7)
    for (int u = 0; u < 640; u += 7) {
      ASSERT_NEAR(r.depth.at(u, v), 1.0, 1e-5) << u << "," << v;
      ASSERT_EQ(r.object_id.at(u, v), 1);
      ASSERT_NEAR(r.normal.at(u, v).x(), -1.0f, 1e-6);  // faces the camera
    }
}

TEST(RayCaster, SphereSilhouetteMatchesTheAnalyticArea) {
  // A sphere of radius r at distance D on the optical axis is seen as a disc of angular radius
  // asin(r/D): radius ρ = f tan(asin(r/D)) px. Icosphere of 5120 faces (≥ 5k).
  const double r = 0.1, D = 1.0;
  Mesh s = make_icosphere(r, 4);
  ASSERT_GE(s.faces.size(), 5000u);
  for (Vec3& v : s.vertices) v += Vec3(D, 0, 0);
  const RayCaster caster(bare({s}));
  const KinectCamera cam = forward_camera();
  const Render render = caster.render(cam.intrinsics, cam.world_T_camera);
  std::size_t pixels = 0;
  for (int id : render.object_id.pixels) pixels += id == 1;
  const double rho = cam.intrinsics.fx * std::tan(std::asin(r / D));
  EXPECT_NEAR(double(pixels) / (M_PI * rho * rho), 1.0, 0.01);
}

TEST(RayCaster, ThreadCountDoesNotChangeTheRender) {
  const RayCaster caster(bare({wall(1.2, 5.0, 0.3), make_icosphere(0.1, 3)}));
  const KinectCamera cam = forward_camera();
  Render one, two;
  tbb::task_arena(1).execute([&] { one = caster.render(cam.intrinsics, cam.world_T_camera); });
  tbb::task_arena(2).execute([&] { two = caster.render(cam.intrinsics, cam.world_T_camera); });
  EXPECT_EQ(one.depth.pixels, two.depth.pixels);
  EXPECT_EQ(one.object_id.pixels, two.object_id.pixels);
}

namespace {
// Std of (noisy − clean) over the central window, and the RMS of the model's σ there.
std::pair<double, double> measured_and_expected(const std::string& model, double d, double yaw) {
  const RayCaster caster(bare({wall(d, 10.0, yaw)}));
  const KinectCamera cam = forward_camera();
  const SensorOptions o = noise_only(model);
  const SensorFrame f = simulate_frame(caster, cam, o, stream());
  double s2 = 0, e2 = 0;
  std::size_t n = 0;
  const double theta = std::abs(yaw);  // incidence on the wall, nearly constant near the centre
  for (int v = 140; v < 340; ++v)
    for (int u = 220; u < 420; ++u) {
      const double z0 = f.clean.depth.at(u, v), z = f.depth.at(u, v);
      if (!(z > 0)) continue;
      s2 += (z - z0) * (z - z0);
      const double s = expected_axial_sigma(o.noise, cam, z0, theta);
      e2 += s * s;
      ++n;
    }
  return {std::sqrt(s2 / n), std::sqrt(e2 / n)};
}
}  // namespace

TEST(Sensor, DisparityNoiseMatchesKhoshelhamOnPlanes) {
  // A plane turned 25° makes the disparity's rounding phase vary from pixel to pixel, as on real
  // surfaces; the total (Gaussian + rounding) std is then the fitted σ_z = 1.425e-3 z².
  for (double d : {0.8, 1.5, 3.0}) {
    const auto [measured, expected] = measured_and_expected("disparity", d, 25.0 * M_PI / 180);
    EXPECT_NEAR(measured / expected, 1.0, 0.10) << "plane at " << d << " m";
  }
}

TEST(Sensor, NguyenAxialNoiseMatchesTheModelOnFrontoParallelPlanes) {
  for (double d : {0.8, 1.5, 3.0}) {
    const auto [measured, expected] = measured_and_expected("nguyen", d, 0.0);
    EXPECT_NEAR(measured / expected, 1.0, 0.10) << "plane at " << d << " m";
  }
}

TEST(Sensor, DisparityDepthLevelsAreOneEighthPixelApart) {
  // Fronto-parallel plane: every pixel has the same true disparity, so the returned depths take
  // a few discrete levels, z_k = f b / (k / 8), spaced by Δz ≈ z² / (f b) / 8.
  const KinectCamera cam = forward_camera();
  for (const auto& [d, step_mm] : std::vector<std::pair<double, double>>{{0.8, 1.84}, {1.5, 6.47}, {3.0, 25.9}}) {
    const RayCaster caster(bare({wall(d)}));
    const SensorFrame f = simulate_frame(caster, cam, noise_only("disparity"), stream());
    std::set<float> levels;
    for (float z : f.depth.pixels)
      if (z > 0) levels.insert(z);
    ASSERT_GE(levels.size(), 2u) << d;
    // The two levels that straddle the true depth are one step apart (the step varies as z²,
    // so levels farther out are spaced differently).
    const auto above = levels.upper_bound(float(d));
    ASSERT_TRUE(above != levels.end() && above != levels.begin()) << d;
    const double spacing = double(*above - *std::prev(above));
    EXPECT_NEAR(spacing * 1000.0, step_mm, 0.02 * step_mm) << d;
    EXPECT_NEAR(disparity_depth_step(NoiseModel{}, cam, d) * 1000.0, step_mm, 0.01 * step_mm);
  }
}

TEST(Sensor, ProjectorShadowHasTheWidthTheBaselinePredicts) {
  // A box face at 1.0 m in front of a wall at 1.5 m. The projector sits 7.5 cm to the camera's
  // right (+x), so the wall strip it cannot light lies just left of the box in the image, of
  // width fx·b·(1/z1 − 1/z2) = 525 · 0.075 · (1 − 1/1.5) = 13.1 px.
  Mesh box = make_extruded_polygon({{1.0, -0.1}, {1.05, -0.1}, {1.05, 0.1}, {1.0, 0.1}}, 0.2);
  for (Vec3& v : box.vertices) v.z() -= 0.1;
  const RayCaster caster(bare({wall(1.5), box}));
  const KinectCamera cam = forward_camera();
  SensorOptions o = noise_only("none");
  o.shadow = true;
  const SensorFrame f = simulate_frame(caster, cam, o, stream());
  const int v = 240;
  int left = -1, right = -1;  // box columns in this row
  for (int u = 0; u < 640; ++u)
    if (f.clean.object_id.at(u, v) == 2) { if (left < 0) left = u; right = u; }
  ASSERT_GT(left, 0);
  int shadow_left = 0, shadow_right = 0;
  for (int u = left - 1; u >= 0 && f.depth.at(u, v) == 0 && f.clean.object_id.at(u, v) == 1; --u) ++shadow_left;
  for (int u = right + 1; u < 640 && f.depth.at(u, v) == 0 && f.clean.object_id.at(u, v) == 1; ++u) ++shadow_right;
  const double predicted = cam.intrinsics.fx * cam.baseline * (1.0 / 1.0 - 1.0 / 1.5);
  EXPECT_NEAR(shadow_left, predicted, 1.0);
  EXPECT_EQ(shadow_right, 0);
  EXPECT_GT(f.shadowed, 0u);
}

TEST(Sensor, EdgesGrazingAndHolesRemovePixels) {
  Mesh s = make_icosphere(0.1, 4);
  for (Vec3& v : s.vertices) v += Vec3(1.0, 0, 0);
  const RayCaster caster(bare({wall(1.5), s}));
  const KinectCamera cam = forward_camera();
  SensorOptions o;  // defaults: every effect on
  const SensorFrame f = simulate_frame(caster, cam, o, stream());
  EXPECT_GT(f.edge_pixels, 0u);     // the sphere's silhouette against the wall
  EXPECT_GT(f.grazing_pixels, 0u);  // the sphere's rim
  EXPECT_GT(f.hole_pixels, 0u);
  EXPECT_GT(f.shadowed, 0u);
  EXPECT_LT(f.valid_pixels, std::size_t(640 * 480));
}

TEST(Sensor, SameSeedSameFrameAcrossThreadsAndDifferentSeedDifferentFrame) {
  const RayCaster caster(bare({wall(1.2, 5.0, 0.4)}));
  const KinectCamera cam = forward_camera();
  const SensorOptions o;
  SensorFrame a, b;
  tbb::task_arena(1).execute([&] { a = simulate_frame(caster, cam, o, stream(3)); });
  tbb::task_arena(2).execute([&] { b = simulate_frame(caster, cam, o, stream(3)); });
  EXPECT_EQ(a.depth.pixels, b.depth.pixels);
  const SensorFrame c = simulate_frame(caster, cam, o, stream(4));
  EXPECT_NE(a.depth.pixels, c.depth.pixels);
}

// Every noise model's name (the config's `sensor.noise` values) parses back to it.
TEST(NoiseKind, EveryValueParsesBackFromItsString) {
  for (const NoiseKind k : {NoiseKind::kDisparity, NoiseKind::kNguyen, NoiseKind::kNone}) {
    NoiseKind parsed = k == NoiseKind::kNone ? NoiseKind::kDisparity : NoiseKind::kNone;
    ASSERT_TRUE(StringToNoiseKind(NoiseKindToString(k), &parsed)) << NoiseKindToString(k);
    EXPECT_EQ(parsed, k);
  }
  NoiseKind untouched = NoiseKind::kNguyen;
  EXPECT_FALSE(StringToNoiseKind("gaussian", &untouched));
  EXPECT_EQ(untouched, NoiseKind::kNguyen);
}
