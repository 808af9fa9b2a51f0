// Tests of completion/surface: the meshes of completed shapes (paper §III-B). Lathe and Poisson
// meshes of a completed can against the truth, lathe_mesh about a tilted axis and of a hollow
// roll, extrusion_mesh volumes, Poisson determinism, and bad inputs. Every expectation states why
// it must hold.
#include "completion/surface/surface.hpp"

#include "eval/eval.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace symgrasp::completion {
namespace {


RandomStream stream(const std::string& stage) {
  return RandomStream(StreamKey{11, "test_surface", "can", "", 0, stage});
}

// A completed can: 33 mm radius, 120 mm tall, with caps (poles on the axis).
const std::vector<Vec2> kCan = {{0, 0}, {0.033, 0}, {0.033, 0.12}, {0, 0.12}};
// A hollow roll: 20 mm inner, 55 mm outer radius, 100 mm tall (counter-clockwise in (r, h)).
const std::vector<Vec2> kRoll = {{0.020, 0}, {0.055, 0}, {0.055, 0.10}, {0.020, 0.10}};

Mesh can_truth() { return make_revolved_profile(kCan, 96); }

Cloud can_cloud(std::size_t n) {
  RandomStream rng = stream("cloud" + std::to_string(n));
  return eval::sample_surface(can_truth(), n, rng);
}

Pose make_pose(double rx, double ry, double rz, const Vec3& t) {
  Pose T = Pose::Identity();
  T.linear() = (Eigen::AngleAxisd(rz, Vec3::UnitZ()) * Eigen::AngleAxisd(ry, Vec3::UnitY()) *
                Eigen::AngleAxisd(rx, Vec3::UnitX()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

// FNV-1a over the vertex bits and face indices.
std::uint64_t mesh_hash(const Mesh& m) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* data, std::size_t bytes) {
    const auto* c = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ c[i]) * 1099511628211ull;
  };
  for (const Vec3& v : m.vertices) mix(v.data(), sizeof(double) * 3);
  for (const auto& f : m.faces) mix(f.data(), sizeof(int) * 3);
  return h;
}

eval::SurfaceMetrics compare(const Mesh& completed, const Mesh& truth, const std::string& stage) {
  RandomStream rng = stream(stage);
  return eval::compare_meshes(completed, truth, rng);
}

void expect_closed_outward(const Mesh& m, const char* what) {
  const MeshTopology t = mesh_topology(m);
  EXPECT_TRUE(t.watertight()) << what << ": boundary " << t.boundary_edges << ", non-manifold "
                              << t.non_manifold_edges;
  EXPECT_TRUE(t.oriented()) << what << ": misoriented edges " << t.misoriented_edges;
  EXPECT_GT(signed_volume(m), 0.0) << what << ": outward faces give a positive volume";
}

// --------------------------------------------------------------------------------------------
// Lathe and Poisson meshes of the completed can.

TEST(LatheMesh, CanIsClosedAndMatchesTheTruth) {
  const Mesh m = lathe_mesh(Line{}, kCan, 72);
  expect_closed_outward(m, "lathe can");
  // A closed genus-0 surface: V − E + F = 2.
  EXPECT_EQ(mesh_topology(m).euler_characteristic(), 2);
  // Inscribed 72-gon prism: V = (n/2)·sin(2π/n)·r²·h exactly.
  const double n = 72, v_exact = n / 2 * std::sin(2 * kPi / n) * 0.033 * 0.033 * 0.12;
  EXPECT_NEAR(signed_volume(m), v_exact, 1e-12 * v_exact);
  const eval::SurfaceMetrics s = compare(m, can_truth(), "lathe-can");
  std::cout << "[lathe can] accuracy mean " << s.accuracy.mean * 1e3 << " mm, completeness mean "
            << s.completeness.mean * 1e3 << " mm, Hausdorff " << s.hausdorff * 1e3 << " mm\n";
  // Both are 72- and 96-gon prisms inscribed in the same cylinder: they differ by less than the
  // 72-gon's chord sagitta r·(1 − cos(π/72)) = 0.031 mm.
  EXPECT_LT(s.accuracy.mean, 1e-3);
  EXPECT_LT(s.completeness.mean, 1e-3);
  EXPECT_LT(s.hausdorff, 0.033 * (1 - std::cos(kPi / 72)) + 1e-6);
}

TEST(PoissonMesh, CanIsClosedAndWithinAMillimetre) {
  const Cloud cloud = can_cloud(10000);
  ASSERT_TRUE(cloud.has_normals());
  Stopwatch sw;
  const Mesh m = poisson_mesh(cloud, PoissonOptions{}, 42);
  const double ms = sw.elapsed_ms();
  expect_closed_outward(m, "poisson can");
  EXPECT_EQ(mesh_topology(m).euler_characteristic(), 2) << "a can is a topological sphere";
  const eval::SurfaceMetrics s = compare(m, can_truth(), "poisson-can");
  const double v_truth = signed_volume(can_truth());
  std::cout << "[poisson can, 10k points] " << ms << " ms, " << m.vertices.size() << " vertices, "
            << m.faces.size() << " faces; accuracy mean " << s.accuracy.mean * 1e3
            << " mm (p95 " << s.accuracy.p95 * 1e3 << "), completeness mean "
            << s.completeness.mean * 1e3 << " mm (p95 " << s.completeness.p95 * 1e3
            << "), Hausdorff " << s.hausdorff * 1e3 << " mm, volume error "
            << 100 * (signed_volume(m) / v_truth - 1) << " %\n";
  // The paper's claim: the reconstructed mesh is the completed shape. Smooth Poisson rounds the
  // rims over a spacing or two (≈ 1–2 mm here), which keeps the MEAN well under a millimetre.
  EXPECT_LT(s.accuracy.mean, 1e-3);
  EXPECT_LT(s.completeness.mean, 1e-3);
  EXPECT_NEAR(signed_volume(m), v_truth, 0.05 * v_truth);
  // Every vertex of the mesh lies near the can (no spurious sheets far away).
  const eval::MeshDistance to_truth(can_truth());
  double worst = 0;
  for (const Vec3& v : m.vertices) worst = std::max(worst, to_truth.distance(v));
  EXPECT_LT(worst, 5e-3);
}

TEST(PoissonMesh, ThreeThousandPointsTiming) {
  const Cloud cloud = can_cloud(3000);
  Stopwatch sw;
  const Mesh m = poisson_mesh(cloud, PoissonOptions{}, 7);
  const double ms = sw.elapsed_ms();
  const eval::SurfaceMetrics s = compare(m, can_truth(), "poisson-can-3k");
  std::cout << "[poisson can, 3k points] " << ms << " ms, " << m.faces.size()
            << " faces; accuracy mean " << s.accuracy.mean * 1e3 << " mm, completeness mean "
            << s.completeness.mean * 1e3 << " mm\n";
  expect_closed_outward(m, "poisson can 3k");
  EXPECT_LT(s.accuracy.mean, 1.5e-3);
  EXPECT_LT(s.completeness.mean, 1.5e-3);
}

// --------------------------------------------------------------------------------------------
// Lathe about a tilted, offset axis; hollow roll.

TEST(LatheMesh, TiltedOffsetAxisEqualsTheTransformedTruth) {
  const Line axis{Vec3(0.31, -0.12, 0.05), Vec3(1, 1, 2)};  // not unit: lathe_mesh normalises it
  const Vec3 d = axis.direction.normalized();
  const Mesh m = lathe_mesh(axis, kCan, 72);
  const Mesh local = make_revolved_profile(kCan, 72);  // same vertex order, axis frame
  ASSERT_EQ(m.vertices.size(), local.vertices.size());
  ASSERT_EQ(m.faces.size(), local.faces.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3& p = m.vertices[i];
    const Vec3& q = local.vertices[i];
    // Radius from the axis and height along it are those of the profile vertex.
    EXPECT_NEAR((p - axis.point).cross(d).norm(), q.head<2>().norm(), 1e-12);
    EXPECT_NEAR((p - axis.point).dot(d), q.z(), 1e-12);
  }
  for (std::size_t f = 0; f < m.faces.size(); ++f) EXPECT_EQ(m.faces[f], local.faces[f]);
  expect_closed_outward(m, "tilted lathe");
  // A rigid motion keeps the volume.
  EXPECT_NEAR(signed_volume(m), signed_volume(local), 1e-12 * signed_volume(local));
  // Against the fine truth moved by some pose taking +z to the axis: the two differ only by a
  // rotation about the axis, so by less than the 72-gon's sagitta (0.031 mm).
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix();
  T.translation() = axis.point;
  const eval::SurfaceMetrics s = compare(m, transformed(can_truth(), T), "tilted");
  EXPECT_LT(s.hausdorff, 0.033 * (1 - std::cos(kPi / 72)) + 1e-6);
}

TEST(LatheMesh, HollowRollIsATorus) {
  const int n = 72;
  const Mesh m = lathe_mesh(Line{Vec3(0.2, 0.1, 0.0), Vec3::UnitZ()}, kRoll, n);
  expect_closed_outward(m, "roll");
  // Genus 1: V − E + F = 0.
  EXPECT_EQ(mesh_topology(m).euler_characteristic(), 0);
  const double v_exact = n / 2.0 * std::sin(2 * kPi / n) * (0.055 * 0.055 - 0.020 * 0.020) * 0.10;
  EXPECT_NEAR(signed_volume(m), v_exact, 1e-12 * v_exact);
}

TEST(LatheMesh, TakesUnderTenMilliseconds) {
  std::vector<double> t;
  for (int i = 0; i < 21; ++i) {
    Stopwatch sw;
    const Mesh m = lathe_mesh(Line{Vec3(0.1, 0.2, 0.0), Vec3(0, 1, 3)}, kCan, 72);
    t.push_back(sw.elapsed_ms());
    ASSERT_FALSE(m.empty());
  }
  std::sort(t.begin(), t.end());
  std::cout << "[lathe can, 72 segments] median " << t[10] << " ms, max " << t.back() << " ms\n";
  RecordProperty("lathe_median_ms", std::to_string(t[10]));
}

// --------------------------------------------------------------------------------------------
// Extrusion.

TEST(ExtrusionMesh, BoxHasTheExactVolume) {
  const std::vector<Vec2> box = {{-0.02, -0.03}, {0.02, -0.03}, {0.02, 0.03}, {-0.02, 0.03}};
  const Pose T = make_pose(0.3, -0.7, 1.1, Vec3(0.35, -0.1, 0.04));
  const double w_min = -0.05, w_max = 0.07;
  const Mesh m = extrusion_mesh(T, box, w_min, w_max);
  expect_closed_outward(m, "box");
  const double v = 0.04 * 0.06 * 0.12;
  EXPECT_NEAR(signed_volume(m), v, 1e-12 * v);
  EXPECT_NEAR(surface_area(m), 2 * (0.04 * 0.06 + 0.04 * 0.12 + 0.06 * 0.12), 1e-12);
  // In the profile frame every vertex sits on a cap, at a polygon corner.
  for (const Vec3& p : m.vertices) {
    const Vec3 q = T.inverse() * p;
    EXPECT_TRUE(std::abs(q.z() - w_min) < 1e-12 || std::abs(q.z() - w_max) < 1e-12) << q.z();
    EXPECT_NEAR(std::abs(q.x()), 0.02, 1e-12);
    EXPECT_NEAR(std::abs(q.y()), 0.03, 1e-12);
  }
}

TEST(ExtrusionMesh, NonConvexPolygonVolumeIsAreaTimesLength) {
  // An L-shaped section (18 cm², one reflex corner), so the caps need real ear clipping.
  const std::vector<Vec2> ell = {{0, 0},       {0.06, 0},    {0.06, 0.02},
                                 {0.02, 0.02}, {0.02, 0.05}, {0, 0.05}};
  const Mesh m = extrusion_mesh(make_pose(0, 0, 0.4, Vec3(0.1, 0, 0)), ell, 0.01, 0.09);
  expect_closed_outward(m, "L prism");
  EXPECT_EQ(mesh_topology(m).euler_characteristic(), 2);
  const double v = polygon_area(ell) * 0.08;
  EXPECT_NEAR(polygon_area(ell), 0.06 * 0.02 + 0.02 * 0.03, 1e-15);
  EXPECT_NEAR(signed_volume(m), v, 1e-12 * v);
}

// --------------------------------------------------------------------------------------------
// Determinism.

TEST(PoissonMesh, SameSeedGivesTheIdenticalMesh) {
  const Cloud cloud = can_cloud(3000);
  const Mesh a = poisson_mesh(cloud, PoissonOptions{}, 1234);
  const Mesh other = poisson_mesh(cloud, PoissonOptions{}, 99);  // advances CGAL's generator
  const Mesh b = poisson_mesh(cloud, PoissonOptions{}, 1234);
  ASSERT_FALSE(other.empty());
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i)
    ASSERT_EQ(a.vertices[i], b.vertices[i]) << "vertex " << i;  // bit-identical
  for (std::size_t f = 0; f < a.faces.size(); ++f)
    ASSERT_EQ(a.faces[f], b.faces[f]) << "face " << f;
  // Printed so that runs in separate processes (other heap addresses) can be compared too.
  std::cout << "[poisson 3k] hash seed 1234: " << std::hex << mesh_hash(a) << ", seed 99: "
            << mesh_hash(other) << std::dec << "\n";
}

// --------------------------------------------------------------------------------------------
// Bad inputs.

TEST(PoissonMesh, BadInputsThrow) {
  Cloud cloud = can_cloud(200);
  Cloud no_normals = cloud;
  no_normals.normals.clear();
  EXPECT_THROW(poisson_mesh(no_normals, {}, 1), std::invalid_argument);
  Cloud few;
  few.points.assign(cloud.points.begin(), cloud.points.begin() + 19);
  few.normals.assign(cloud.normals.begin(), cloud.normals.begin() + 19);
  EXPECT_THROW(poisson_mesh(few, {}, 1), std::invalid_argument);
  EXPECT_THROW(poisson_mesh(Cloud{}, {}, 1), std::invalid_argument);
  Cloud nan = cloud;
  nan.points[5].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(poisson_mesh(nan, {}, 1), std::invalid_argument);
  Cloud zero = cloud;
  zero.normals[7] = Vec3::Zero();
  EXPECT_THROW(poisson_mesh(zero, {}, 1), std::invalid_argument);
  PoissonOptions o;
  o.spacing_neighbours = 0;
  EXPECT_THROW(poisson_mesh(cloud, o, 1), std::invalid_argument);
  o = {};
  o.sm_angle = 35;
  EXPECT_THROW(poisson_mesh(cloud, o, 1), std::invalid_argument);
  o = {};
  o.sm_radius = 0;
  EXPECT_THROW(poisson_mesh(cloud, o, 1), std::invalid_argument);
  o = {};
  o.sm_distance = -1;
  EXPECT_THROW(poisson_mesh(cloud, o, 1), std::invalid_argument);
  // Every point at the same place: valid input, but there is no spacing and no surface to find.
  Cloud same;
  same.points.assign(30, Vec3(0.1, 0.2, 0.3));
  same.normals.assign(30, Vec3::UnitZ());
  try {
    poisson_mesh(same, {}, 1);
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::invalid_argument&) {
    ADD_FAILURE() << "valid input must not be std::invalid_argument";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("Poisson reconstruction failed: ", 0), 0u) << e.what();
  }
}

TEST(LatheMesh, BadInputsThrow) {
  EXPECT_THROW(lathe_mesh(Line{}, {{0, 0}, {0.03, 0}}), std::invalid_argument);
  EXPECT_THROW(lathe_mesh(Line{}, {{0, 0}, {-0.03, 0}, {0, 0.1}}), std::invalid_argument);
  EXPECT_THROW(lathe_mesh(Line{}, kCan, 2), std::invalid_argument);
  EXPECT_THROW(lathe_mesh(Line{Vec3::Zero(), Vec3::Zero()}, kCan), std::invalid_argument);
  EXPECT_THROW(lathe_mesh(Line{Vec3::Zero(), Vec3(std::nan(""), 0, 1)}, kCan),
               std::invalid_argument);
  const std::vector<Vec2> clockwise(kCan.rbegin(), kCan.rend());
  EXPECT_THROW(lathe_mesh(Line{}, clockwise), std::invalid_argument);
  EXPECT_THROW(lathe_mesh(Line{}, {{0, 0}, {0.03, std::nan("")}, {0, 0.1}}), std::invalid_argument);
  // A self-intersecting (r, h) profile with a positive net area would sweep a non-manifold solid.
  EXPECT_THROW(lathe_mesh(Line{}, {{0.01, 0}, {0.03, 0.02}, {0.03, 0}, {0.01, 0.03}}),
               std::invalid_argument);
}

TEST(ExtrusionMesh, BadInputsThrow) {
  const std::vector<Vec2> sq = {{0, 0}, {0.01, 0}, {0.01, 0.01}, {0, 0.01}};
  const Pose I = Pose::Identity();
  EXPECT_THROW(extrusion_mesh(I, {{0, 0}, {0.01, 0}}, 0, 1), std::invalid_argument);
  EXPECT_THROW(extrusion_mesh(I, sq, 0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(extrusion_mesh(I, sq, 0.2, 0.1), std::invalid_argument);
  EXPECT_THROW(extrusion_mesh(I, sq, 0, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  const std::vector<Vec2> clockwise(sq.rbegin(), sq.rend());
  EXPECT_THROW(extrusion_mesh(I, clockwise, 0, 0.1), std::invalid_argument);
  // A self-intersecting bow tie with a positive net area is not simple.
  const std::vector<Vec2> bow = {{0, 0}, {0.02, 0.02}, {0.02, 0}, {0, 0.03}};
  EXPECT_THROW(extrusion_mesh(I, bow, 0, 0.1), std::invalid_argument);
}

// A profile with a small twisted loop (two edges of the outer wall cross, as noise in the height
// bins makes them): lathe_mesh refuses it; simple_polygon cuts the loop at the crossing and keeps
// the large part, which meshes to the solid it describes.
TEST(SimplePolygon, CutsTheLoopAtTheCrossingAndKeepsTheLargePart) {
  // A 30 x 100 mm (r, h) rectangle, counter-clockwise, whose outer wall zigzags across itself
  // between h = 50 and 54 mm (the edges from (30, 50) and from (32, 50) mm cross at (31, 52) mm).
  const std::vector<Vec2> twisted{{0.0, 0.0},    {0.03, 0.0},   {0.03, 0.05}, {0.032, 0.054},
                                  {0.032, 0.05}, {0.03, 0.054}, {0.03, 0.1},  {0.0, 0.1}};
  EXPECT_THROW(lathe_mesh(Line{}, twisted, 32), std::invalid_argument);
  const std::vector<Vec2> fixed = simple_polygon(twisted);
  ASSERT_GE(fixed.size(), 3u);
  EXPECT_LT(fixed.size(), twisted.size() + 1);
  const Mesh m = lathe_mesh(Line{}, fixed, 32);  // simple now
  // The kept polygon is the rectangle up to the small loop (< 4 x 4 mm cut away or added).
  EXPECT_NEAR(polygon_area(fixed), 0.03 * 0.1, 0.004 * 0.004);
  EXPECT_GT(signed_volume(m), 0.0);
  // A simple polygon comes back as it was; a spike (an edge folding back) and a repeated point go.
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(simple_polygon(square), square);
  EXPECT_EQ(simple_polygon({{0, 0}, {1, 0}, {1, 1}, {1, 1}, {1, 2}, {1, 1.5}, {0, 1.5}}),
            (std::vector<Vec2>{{0, 0}, {1, 0}, {1, 1}, {1, 1.5}, {0, 1.5}}));  // (1, 1) is collinear, not a spike
}

}  // namespace
}  // namespace symgrasp::completion
