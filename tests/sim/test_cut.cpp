// Tests of sim::cut_view, the paper's synthetic partial view (§V-A). Every expectation below
// follows from geometry or probability; the comment beside it says why.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <string>
#include <vector>

#include "core/core.hpp"
#include "eval/eval.hpp"
#include "sim/sim.hpp"

using namespace symgrasp;
using namespace symgrasp::sim;

namespace {

RandomStream stream(std::int64_t trial, const std::string& stage = "cut") {
  return RandomStream(StreamKey{11, "test_sim_cut", "", "", trial, stage});
}

NoiseModel model(const std::string& name) {
  NoiseModel m;
  EXPECT_TRUE(StringToNoiseKind(name, &m.model)) << name;
  return m;
}

SensorOptions no_holes() {
  SensorOptions s;
  s.holes = false;
  return s;
}

Mesh sphere() { return make_icosphere(0.05, 4); }  // radius 50 mm, 5120 faces

// 100 × 35 × 150 mm box, centred in x-y on z = 0: 12 triangles, a long face is 32 % of the area.
Mesh box() {
  return make_extruded_polygon({{-0.05, -0.0175}, {0.05, -0.0175}, {0.05, 0.0175}, {-0.05, 0.0175}}, 0.15);
}

Mesh can() { return make_revolved_profile({{0.0, 0.0}, {0.033, 0.0}, {0.033, 0.12}, {0.0, 0.12}}, 48); }

CutView cut(const Mesh& mesh, const CutOptions& o, const std::string& noise, const SensorOptions& holes,
            std::int64_t trial) {
  RandomStream rng = stream(trial);
  return cut_view(mesh, o, model(noise), holes, KinectCamera{}, rng);
}

double spacing(const Mesh& mesh, std::size_t n) { return std::sqrt(surface_area(mesh) / double(n)); }

// Number of connected components of the graph linking points closer than `radius`, brute force.
std::size_t components(const std::vector<Vec3>& p, double radius) {
  std::vector<char> seen(p.size(), 0);
  std::size_t count = 0;
  for (std::size_t s = 0; s < p.size(); ++s) {
    if (seen[s]) continue;
    ++count;
    std::deque<std::size_t> queue{s};
    seen[s] = 1;
    while (!queue.empty()) {
      const std::size_t i = queue.front();
      queue.pop_front();
      for (std::size_t j = 0; j < p.size(); ++j)
        if (!seen[j] && (p[j] - p[i]).squaredNorm() <= radius * radius) {
          seen[j] = 1;
          queue.push_back(j);
        }
    }
  }
  return count;
}

// Whether `sub` is `full` with some entries left out, order kept (bitwise equal points).
bool is_ordered_subset(const std::vector<Vec3>& sub, const std::vector<Vec3>& full) {
  std::size_t j = 0;
  for (const Vec3& q : sub) {
    while (j < full.size() && full[j] != q) ++j;
    if (j == full.size()) return false;
    ++j;
  }
  return true;
}

double stddev(const std::vector<double>& v) {
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
  double s = 0;
  for (double x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / double(v.size() - 1));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The patch, noiseless.

TEST(CutView, NoiselessPatchIsThirtyPercentConnectedOnTheMeshAndFacesTheView) {
  CutOptions o;
  o.samples = 20000;
  const struct { const char* name; Mesh mesh; } shapes[] = {{"icosphere", sphere()}, {"box", box()}, {"can", can()}};
  ASSERT_GE(shapes[0].mesh.faces.size(), 5000u);
  ASSERT_EQ(shapes[1].mesh.faces.size(), 12u);  // low-poly: why samples are grown, not faces
  for (const auto& shape : shapes) {
    SCOPED_TRACE(shape.name);
    const CutView v = cut(shape.mesh, o, "none", no_holes(), 1);
    // The patch stops at round(0.3 N) samples of A/N each; every shape here is one component.
    EXPECT_EQ(v.patch_samples, std::size_t(std::llround(0.3 * double(o.samples))));
    EXPECT_NEAR(v.area_fraction, 0.30, 0.02);
    std::printf("[ measured ] %s: area_fraction %.4f\n", shape.name, v.area_fraction);
    // Holes off, no subsampling: every patch sample comes back, without normals.
    EXPECT_EQ(v.cloud.size(), v.patch_samples);
    EXPECT_EQ(v.hole_samples, 0u);
    EXPECT_TRUE(v.cloud.normals.empty());
    // No noise: the points are the surface samples themselves.
    const eval::MeshDistance on_mesh(shape.mesh);
    const std::vector<double> d = on_mesh.distances(v.cloud.points);
    EXPECT_LT(*std::max_element(d.begin(), d.end()), 1e-9);
    // Grown over the radius graph, the patch is one component of it (checked by brute force).
    const double s = spacing(shape.mesh, o.samples);
    EXPECT_EQ(components(v.cloud.points, 2.5 * s), 1u);
    // Viewpoint 1 m along the unit direction from the bounding-box centre.
    const Vec3 c = bounding_box(shape.mesh.vertices).center();
    EXPECT_NEAR(v.direction.norm(), 1.0, 1e-12);
    EXPECT_LT((v.viewpoint - (c + 1.0 * v.direction)).norm(), 1e-12);
    // The seed is in the patch and lies farthest along the direction of all its points...
    const double seed_h = (v.seed - c).dot(v.direction);
    double nearest_to_seed = 1e9;
    for (const Vec3& p : v.cloud.points) {
      EXPECT_LE((p - c).dot(v.direction), seed_h + 1e-12);
      nearest_to_seed = std::min(nearest_to_seed, (p - v.seed).norm());
    }
    EXPECT_EQ(nearest_to_seed, 0.0);
    // ...and of the whole surface up to the sampling: the support point over the vertices is
    // within a few spacings (P(no sample within 5 s of it) ~ e^-25 even at a box corner).
    double support = -1e9;
    for (const Vec3& q : shape.mesh.vertices) support = std::max(support, (q - c).dot(v.direction));
    EXPECT_GE(support, seed_h - 1e-12);
    EXPECT_LT(support - seed_h, 5 * s);
  }
}

TEST(CutView, PatchOnASphereIsACapAroundTheSeed) {
  // Dijkstra takes samples in order of graph-geodesic distance, which overestimates the true
  // geodesic by a bounded stretch: the patch is close to the cap of 30 % of the area, whose half
  // angle α satisfies (1 − cos α) / 2 = 0.3, α = 66.4°.
  CutOptions o;
  o.samples = 20000;
  const Mesh m = sphere();
  const CutView v = cut(m, o, "none", no_holes(), 2);
  const double alpha = std::acos(1.0 - 2.0 * 0.3);
  double max_angle = 0;
  for (const Vec3& p : v.cloud.points) max_angle = std::max(max_angle, std::acos(std::clamp(p.normalized().dot(v.seed.normalized()), -1.0, 1.0)));
  std::printf("[ measured ] cap half-angle %.2f deg (ideal %.2f)\n", max_angle * 180 / M_PI, alpha * 180 / M_PI);
  EXPECT_GT(max_angle, alpha);  // the cap must reach at least the ideal angle somewhere
  EXPECT_LT(max_angle, alpha + 10.0 * M_PI / 180);
}

TEST(CutView, WholeComponentWhenTheMeshIsDisconnected) {
  // Two equal spheres 0.3 m apart: the patch cannot leave the seed's sphere, so asking for 80 %
  // yields that sphere's samples, half of them (binomial std √(0.25 / N) = 0.0035).
  Mesh two = make_icosphere(0.05, 3);
  const std::size_t nv = two.vertices.size();
  Mesh other = transformed(two, Pose(Eigen::Translation3d(0.3, 0, 0)));
  for (const Vec3& p : other.vertices) two.vertices.push_back(p);
  for (const Eigen::Vector3i& f : other.faces) two.faces.push_back(f + Eigen::Vector3i::Constant(int(nv)));
  CutOptions o;
  o.samples = 20000;
  o.fraction = 0.8;
  const CutView v = cut(two, o, "none", no_holes(), 3);
  EXPECT_NEAR(v.area_fraction, 0.5, 0.02);
  EXPECT_EQ(v.cloud.size(), v.patch_samples);
  EXPECT_LT(v.patch_samples, std::size_t(0.8 * 20000));
  // All of it on the seed's sphere.
  const Vec3 centre = v.seed.x() < 0.15 ? Vec3(0, 0, 0) : Vec3(0.3, 0, 0);
  for (const Vec3& p : v.cloud.points) ASSERT_LT((p - centre).norm(), 0.0501);
}

TEST(CutView, NeverJumpsAcrossAThinWall) {
  // A tube with a 3.5 mm wall (a mug's): at 60k samples the graph radius 2.5 s ≈ 4 mm exceeds the
  // wall, so only the normal test (inner and outer normals are opposite) keeps the patch outside.
  // With the seed on the outer wall more than 100 mm from both rims, the 10 % patch (a disc of
  // ~70 mm geodesic radius) cannot reach the inner wall round a rim either.
  const double r_in = 0.0365, r_out = 0.04, h = 0.3;
  const Mesh tube = make_revolved_profile({{r_in, 0}, {r_out, 0}, {r_out, h}, {r_in, h}}, 96);
  CutOptions o;
  o.fraction = 0.10;
  o.elevation_max_deg = 0.0;  // seen from the side: the seed is on the outer wall
  ASSERT_GT(2.5 * spacing(tube, o.samples), r_out - r_in);
  int tried = 0;
  for (std::int64_t trial = 0; trial < 40; ++trial) {
    const CutView v = cut(tube, o, "none", no_holes(), 100 + trial);
    if (v.seed.z() < 0.1 || v.seed.z() > 0.2) continue;
    ++tried;
    for (const Vec3& p : v.cloud.points) ASSERT_GT(std::hypot(p.x(), p.y()), r_out - 1e-4) << "trial " << trial;
    if (tried == 3) break;
  }
  EXPECT_EQ(tried, 3);
}

TEST(CutView, ViewDirectionsCoverTheElevationRangeAndAllAzimuths) {
  CutOptions o;
  o.samples = 2000;
  const Mesh m = make_icosphere(0.05, 2);
  int low = 0, high = 0, quadrant[4] = {0, 0, 0, 0};
  for (std::int64_t trial = 0; trial < 50; ++trial) {
    const CutView v = cut(m, o, "none", no_holes(), 1000 + trial);
    const double el = std::asin(v.direction.z()) * 180 / M_PI;
    EXPECT_GE(el, -1e-9);
    EXPECT_LE(el, 45.0 + 1e-9);
    (el < 22.5 ? low : high)++;
    const double az = std::atan2(v.direction.y(), v.direction.x());
    quadrant[az >= 0 ? (az < M_PI / 2 ? 0 : 1) : (az < -M_PI / 2 ? 2 : 3)]++;
  }
  // Uniform draws: 25 expected per half, 12.5 per quadrant.
  EXPECT_GE(low, 10);
  EXPECT_GE(high, 10);
  for (int q : quadrant) EXPECT_GE(q, 4);
}

// ---------------------------------------------------------------------------------------------
// Noise. The samples, the direction and the patch do not depend on the noise model or the holes,
// so the same stream key pairs each noisy point with its clean one, in order.

TEST(CutView, DisparityNoiseMovesPointsAlongTheirRaysWithKhoshelhamSigma) {
  CutOptions o;
  o.elevation_min_deg = o.elevation_max_deg = 0.0;  // horizontal view, random azimuth
  const Mesh m = box();
  const CutView clean = cut(m, o, "none", no_holes(), 5);
  const CutView noisy = cut(m, o, "disparity", no_holes(), 5);
  ASSERT_EQ(clean.direction, noisy.direction);
  ASSERT_EQ(clean.cloud.size(), noisy.cloud.size());
  const Vec3 d = noisy.direction, eye = noisy.viewpoint;
  const NoiseModel nm = model("disparity");
  const KinectCamera cam;
  const double fb = cam.disparity_focal * cam.baseline;
  // The vertical face facing the view: outward normal ±x or ±y with the largest dot with d.
  const Vec3 normals[4] = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY()};
  const double offsets[4] = {0.05, 0.05, 0.0175, 0.0175};
  int face = 0;
  for (int f = 1; f < 4; ++f)
    if (normals[f].dot(d) > normals[face].dot(d)) face = f;
  std::vector<double> normalized, raw, zs;
  for (std::size_t i = 0; i < clean.cloud.size(); ++i) {
    const Vec3 p = clean.cloud.points[i], q = noisy.cloud.points[i];
    const Vec3 u = (p - eye).normalized();
    // Along the same ray (both within rounding of 1 m-scale coordinates).
    ASSERT_LT((q - eye).cross(u).norm(), 1e-9) << i;
    ASSERT_GT((q - eye).dot(u), 0.0);
    // Depth rounded to whole subpixels of disparity.
    const double zq = -(q - eye).dot(d);
    const double steps = fb / zq / nm.subpixel;
    ASSERT_NEAR(steps, std::round(steps), 1e-6) << i;
    if (std::abs(normals[face].dot(p) - offsets[face]) > 1e-9) continue;  // not on the front face
    const double z = -(p - eye).dot(d);
    normalized.push_back((zq - z) / expected_axial_sigma(nm, cam, z, 0.0));
    raw.push_back(zq - z);
    zs.push_back(z);
  }
  ASSERT_GT(normalized.size(), 3000u);
  // Many depths spread over many 1/8-px steps: the rounding phase is uniform, so the total std
  // (Gaussian + rounding) is k z² by construction of σ_g (±10 % covers the estimate's ~1 %).
  const double ratio = stddev(normalized);
  const double z_mean = std::accumulate(zs.begin(), zs.end(), 0.0) / double(zs.size());
  std::printf("[ measured ] disparity: %zu front-face points, z ≈ %.4f m, std/expected %.4f (raw %.3f mm vs %.3f mm)\n",
              normalized.size(), z_mean, ratio, stddev(raw) * 1e3, expected_axial_sigma(nm, cam, z_mean, 0) * 1e3);
  EXPECT_NEAR(ratio, 1.0, 0.10);
}

TEST(CutView, NguyenNoiseHasItsAxialAndLateralSigma) {
  CutOptions o;
  o.elevation_min_deg = o.elevation_max_deg = 0.0;
  const Mesh m = can();
  const CutView clean = cut(m, o, "none", no_holes(), 6);
  const CutView noisy = cut(m, o, "nguyen", no_holes(), 6);
  ASSERT_EQ(clean.cloud.size(), noisy.cloud.size());
  const Vec3 d = noisy.direction, eye = noisy.viewpoint;
  const NoiseModel nm = model("nguyen");
  const KinectCamera cam;
  std::vector<double> axial, lateral2;
  for (std::size_t i = 0; i < clean.cloud.size(); ++i) {
    const Vec3 p = clean.cloud.points[i];
    const Vec2 rxy(p.x(), p.y());
    if (rxy.norm() < 0.033 - 1e-3 || p.z() < 1e-3 || p.z() > 0.12 - 1e-3) continue;  // side wall only
    // The facet normal of the 48-gon is within 3.75° of the radial direction: close enough for θ.
    const Vec3 n(rxy.x() / rxy.norm(), rxy.y() / rxy.norm(), 0.0);
    const Vec3 ray = p - eye;
    const Vec3 u = ray.normalized();
    const double theta = std::acos(std::min(1.0, std::abs(n.dot(u))));
    if (theta > 50 * M_PI / 180) continue;  // away from the θ > 60° term and the facet error
    const Vec3 delta = noisy.cloud.points[i] - p;
    const double z = -ray.dot(d);
    axial.push_back(delta.dot(u) * z / ray.norm() / expected_axial_sigma(nm, cam, z, theta));
    const double sigma_m = expected_lateral_sigma_px(nm, theta) * z / cam.intrinsics.fx;
    lateral2.push_back((delta - delta.dot(u) * u).squaredNorm() / (2 * sigma_m * sigma_m));
  }
  ASSERT_GT(axial.size(), 3000u);
  const double lateral = std::accumulate(lateral2.begin(), lateral2.end(), 0.0) / double(lateral2.size());
  std::printf("[ measured ] nguyen: %zu points, axial std/expected %.4f, lateral E|l|²/(2σ²) %.4f\n", axial.size(),
              stddev(axial), lateral);
  EXPECT_NEAR(stddev(axial), 1.0, 0.10);
  EXPECT_NEAR(lateral, 1.0, 0.10);  // |l|²/σ² is χ² with 2 degrees of freedom: mean 2
}

// ---------------------------------------------------------------------------------------------
// Holes, subsampling, determinism, validation.

TEST(CutView, HolesRemoveBlobsAfterTheCut) {
  CutOptions o;
  const Mesh m = box();
  SensorOptions holes;  // defaults: on, 20 blobs of 1.5–5 px
  const CutView off = cut(m, o, "none", no_holes(), 7);
  const CutView on = cut(m, o, "none", holes, 7);
  EXPECT_EQ(off.cloud.size(), off.patch_samples);
  EXPECT_EQ(on.patch_samples, off.patch_samples);  // holes come after the cut
  EXPECT_GT(on.hole_samples, 0u);
  EXPECT_EQ(on.cloud.size() + on.hole_samples, on.patch_samples);
  EXPECT_TRUE(is_ordered_subset(on.cloud.points, off.cloud.points));
  // Each blob is a ball of at most r_max · z / fx, z below 1 m + the box's bounding radius; it
  // cuts at most ~π R² of a convex surface (2 π R² allows for fluctuation and edges).
  const double reach = 0.5 * bounding_box(m.vertices).extents().norm();
  const double R = holes.hole_radius_max * (1.0 + reach) / KinectCamera{}.intrinsics.fx;
  const double per_sample = surface_area(m) / double(o.samples);
  EXPECT_LT(double(on.hole_samples), holes.hole_count * 2 * M_PI * R * R / per_sample);
  std::printf("[ measured ] holes removed %zu of %zu patch samples\n", on.hole_samples, on.patch_samples);
  // No blobs asked for: nothing removed.
  holes.hole_count = 0;
  const CutView none = cut(m, o, "none", holes, 7);
  EXPECT_EQ(none.hole_samples, 0u);
  EXPECT_EQ(none.cloud.points, off.cloud.points);
}

TEST(CutView, OutputPointsSubsamplesWithoutReplacement) {
  CutOptions o;
  o.samples = 20000;
  const Mesh m = can();
  const CutView full = cut(m, o, "disparity", SensorOptions{}, 8);
  o.output_points = 1000;
  const CutView sub = cut(m, o, "disparity", SensorOptions{}, 8);
  EXPECT_EQ(sub.cloud.size(), 1000u);
  EXPECT_TRUE(is_ordered_subset(sub.cloud.points, full.cloud.points));  // distinct, from the cloud
  EXPECT_EQ(sub.patch_samples, full.patch_samples);
  o.output_points = 1000000;  // more than there are: everything
  EXPECT_EQ(cut(m, o, "disparity", SensorOptions{}, 8).cloud.points, full.cloud.points);
}

TEST(CutView, SameKeySameCloudOtherKeyOtherCloud) {
  CutOptions o;
  o.samples = 20000;
  const Mesh m = box();
  const CutView a = cut(m, o, "disparity", SensorOptions{}, 9);
  const CutView b = cut(m, o, "disparity", SensorOptions{}, 9);
  const CutView c = cut(m, o, "disparity", SensorOptions{}, 10);
  EXPECT_EQ(a.cloud.points, b.cloud.points);
  EXPECT_EQ(a.direction, b.direction);
  EXPECT_EQ(a.hole_samples, b.hole_samples);
  EXPECT_NE(a.cloud.points, c.cloud.points);
  EXPECT_NE(a.direction, c.direction);
  // Two cuts from one stream differ too (the stream advances).
  RandomStream rng = stream(9);
  const CutView first = cut_view(m, o, model("disparity"), SensorOptions{}, KinectCamera{}, rng);
  const CutView second = cut_view(m, o, model("disparity"), SensorOptions{}, KinectCamera{}, rng);
  EXPECT_EQ(first.cloud.points, a.cloud.points);
  EXPECT_NE(second.cloud.points, first.cloud.points);
}

TEST(CutView, BadOptionsThrow) {
  const Mesh m = make_icosphere(0.05, 1);
  const auto call = [&](const Mesh& mesh, CutOptions o, const std::string& noise = "none") {
    RandomStream rng = stream(0);
    return cut_view(mesh, o, model(noise), no_holes(), KinectCamera{}, rng);
  };
  CutOptions o;
  o.samples = 500;
  EXPECT_THROW(call(Mesh{}, o), std::invalid_argument);
  for (double f : {0.0, -0.1, 1.5, std::nan("")}) {
    CutOptions b = o;
    b.fraction = f;
    EXPECT_THROW(call(m, b), std::invalid_argument) << f;
  }
  {
    CutOptions b = o;
    b.fraction = 1.0;  // the upper end is allowed: the whole (connected) surface
    EXPECT_NEAR(call(m, b).area_fraction, 1.0, 1e-12);
  }
  {
    CutOptions b = o;
    b.samples = 0;
    EXPECT_THROW(call(m, b), std::invalid_argument);
  }
  {
    CutOptions b = o;
    b.elevation_min_deg = 30;
    b.elevation_max_deg = 10;
    EXPECT_THROW(call(m, b), std::invalid_argument);
  }
  for (double dist : {0.0, -1.0, 0.05}) {  // 0.05: inside the sphere's bounding sphere
    CutOptions b = o;
    b.distance = dist;
    EXPECT_THROW(call(m, b), std::invalid_argument) << dist;
  }
  NoiseKind unknown;  // a bad model name is refused where it is read (the config's choices), not here
  EXPECT_FALSE(StringToNoiseKind("gaussian", &unknown));
  try {
    CutOptions b = o;
    b.fraction = 2;
    call(m, b);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected fraction in (0, 1]"), std::string::npos) << e.what();
  }
}
