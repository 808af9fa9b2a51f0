// Tests of the eval module: every expected value below follows from geometry or probability, and
// the comment beside it says why.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/core.hpp"
#include "eval/eval.hpp"

using namespace symgrasp;
using namespace symgrasp::eval;

namespace {

constexpr double kMm = 1e-3;

RandomStream stream(const std::string& stage) { return RandomStream(StreamKey{7, "test_eval", "", "", 0, stage}); }

Mesh single_triangle() {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}};
  return m;
}

// Axis-aligned square [0, side]² in the plane z = 0, two faces, normal +z, moved by `offset`.
Mesh square(double side, const Vec3& offset = Vec3::Zero()) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {side, 0, 0}, {side, side, 0}, {0, side, 0}};
  for (Vec3& v : m.vertices) v += offset;
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

std::vector<Vec3> points_on_sphere(double radius, std::size_t n, RandomStream rng) {
  std::vector<Vec3> points(n);
  for (Vec3& p : points) p = radius * rng.unit_vector();
  return points;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// distance_stats

TEST(DistanceStats, PercentilesInterpolateLinearlyBetweenOrderStatistics) {
  // Sorted {1, 2, 3, 4}: median at h = 1.5 -> 2.5; p95 at h = 3·0.95 = 2.85 -> 3 + 0.85·1 = 3.85.
  const DistanceStats s = distance_stats({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.p95, 3.85);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  // 0, 1, ..., 100: h = 95 lands on an order statistic exactly.
  std::vector<double> ramp(101);
  std::iota(ramp.begin(), ramp.end(), 0.0);
  const DistanceStats r = distance_stats(ramp);
  EXPECT_DOUBLE_EQ(r.median, 50.0);
  EXPECT_DOUBLE_EQ(r.p95, 95.0);
  const DistanceStats one = distance_stats({0.25});
  EXPECT_EQ(one.mean, 0.25);
  EXPECT_EQ(one.median, 0.25);
  EXPECT_EQ(one.p95, 0.25);
  EXPECT_EQ(one.max, 0.25);
}

TEST(DistanceStats, RejectsEmptyAndNaN) {
  EXPECT_THROW(distance_stats({}), std::invalid_argument);
  EXPECT_THROW(distance_stats({1.0, std::nan("")}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// MeshDistance and PointDistance

TEST(MeshDistance, PointToTriangleRegionsHaveExactAnswers) {
  const MeshDistance d(single_triangle());  // (0,0,0), (1,0,0), (0,1,0)
  // Above the interior: the foot of the perpendicular is inside, distance = height.
  EXPECT_NEAR(d.distance({0.25, 0.25, 0.7}), 0.7, 1e-15);
  EXPECT_NEAR(d.distance({0.25, 0.25, -0.7}), 0.7, 1e-15);  // unsigned: the back side too
  // Beside edge y = 0: closest point (0.5, 0, 0), distance √(0.3² + 0.4²) = 0.5.
  EXPECT_NEAR(d.distance({0.5, -0.3, 0.4}), 0.5, 1e-15);
  // Beside the hypotenuse x + y = 1 in the plane: closest point (0.5, 0.5, 0), distance √0.5.
  EXPECT_NEAR(d.distance({1.0, 1.0, 0.0}), std::sqrt(0.5), 1e-15);
  // Beyond vertex (1,0,0): p − v = (0.3, −0.4, 1.2) has negative dot products with both edges
  // leaving the vertex ((−1,0,0) and (−1,1,0)), so the vertex is closest: √(0.09+0.16+1.44) = 1.3.
  EXPECT_NEAR(d.distance({1.3, -0.4, 1.2}), 1.3, 1e-15);
  // On the triangle.
  EXPECT_NEAR(d.distance({0.2, 0.3, 0.0}), 0.0, 1e-15);
}

TEST(MeshDistance, ParallelDistancesEqualSingleQueriesAndSurviveAMove) {
  MeshDistance original(make_icosphere(0.05, 3));
  const MeshDistance d(std::move(original));
  const std::vector<Vec3> points = points_on_sphere(0.06, 2000, stream("parallel"));
  const std::vector<double> all = d.distances(points);
  ASSERT_EQ(all.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) ASSERT_EQ(all[i], d.distance(points[i])) << i;
}

// The BVH culls faces in single precision: the answer must still be the nearest face's exact
// distance. Brute force over every face, each face's distance found independently (the plane's
// foot when it lies inside the face, else the nearest of its three edges), on a sphere placed
// 2 m from the origin (float rounding of coordinates there is about 0.1 µm) with points inside,
// on and outside it.
namespace {
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + t * (b - a))).norm();
}
double brute_force_distance(const Mesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& f : m.faces) {
    const Vec3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    const Vec3 q = p - n.dot(p - a) * n;  // foot on the face's plane
    const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                        (a - c).cross(q - c).dot(n) >= 0;
    best = std::min(best, inside ? (p - q).norm()
                                 : std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)}));
  }
  return best;
}
}  // namespace

TEST(MeshDistance, EqualsTheNearestFaceByBruteForceFarFromTheOrigin) {
  Mesh sphere = make_icosphere(0.05, 3);
  const Vec3 centre(1.5, -1.2, 0.4);
  for (Vec3& v : sphere.vertices) v += centre;
  const MeshDistance d(sphere);
  RandomStream rng = stream("far");
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = centre + (0.02 + 0.06 * rng.uniform()) * rng.unit_vector();
    EXPECT_NEAR(d.distance(p), brute_force_distance(sphere, p), 1e-12) << i;
  }
}

TEST(PointDistance, NearestNeighbourDistancesAreExact) {
  PointDistance original({{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {1, 0, 0}});  // a duplicate is fine
  const PointDistance d(std::move(original));
  EXPECT_NEAR(d.distance({0.3, 0.4, 0.0}), 0.5, 1e-15);    // nearest (0,0,0)
  EXPECT_NEAR(d.distance({1.0, 0.0, 0.75}), 0.75, 1e-15);  // nearest (1,0,0)
  EXPECT_NEAR(d.distance({0.0, 3.0, 0.0}), 1.0, 1e-15);    // nearest (0,2,0)
  EXPECT_EQ(d.distance({1.0, 0.0, 0.0}), 0.0);
  const std::vector<Vec3> queries = {{0.3, 0.4, 0}, {0, 3, 0}};
  const std::vector<double> all = d.distances(queries);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0], d.distance(queries[0]));
  EXPECT_EQ(all[1], d.distance(queries[1]));
}

// ---------------------------------------------------------------------------------------------
// sample_surface

TEST(SampleSurface, SamplesLieOnTheMeshWithOutwardUnitFaceNormals) {
  const Mesh sphere = make_icosphere(0.05, 3);
  RandomStream rng = stream("on-mesh");
  const Cloud c = sample_surface(sphere, 5000, rng);
  ASSERT_EQ(c.size(), 5000u);
  ASSERT_TRUE(c.has_normals());
  const MeshDistance to_mesh(sphere);
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_LT(to_mesh.distance(c.points[i]), 1e-9) << i;
    ASSERT_NEAR(c.normals[i].norm(), 1.0, 1e-12) << i;
    // Outward: a facet normal of a convex mesh centred at the origin points away from it.
    ASSERT_GT(c.normals[i].dot(c.points[i]), 0.0) << i;
  }
}

TEST(SampleSurface, SameStreamKeyGivesIdenticalSamples) {
  const Mesh sphere = make_icosphere(0.05, 2);
  RandomStream a = stream("repeat"), b = stream("repeat"), other = stream("other");
  const Cloud ca = sample_surface(sphere, 1000, a), cb = sample_surface(sphere, 1000, b);
  const Cloud cother = sample_surface(sphere, 1000, other);
  EXPECT_EQ(ca.points, cb.points);
  EXPECT_EQ(ca.normals, cb.normals);
  EXPECT_NE(ca.points, cother.points);
}

TEST(SampleSurface, SamplesAreAreaProportionalAndUniformInsideATriangle) {
  // Two disjoint triangles in z = 0: T1 = (0,0),(1,0),(0,1), area 0.5; T2 = (2,0),(5,0),(2,1),
  // area 1.5. T1 should get p = 0.25 of the samples.
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {5, 0, 0}, {2, 1, 0}};
  m.faces = {{0, 1, 2}, {3, 4, 5}};
  const std::size_t n = 40000;
  RandomStream rng = stream("area");
  const Cloud c = sample_surface(m, n, rng);
  std::size_t in_t1 = 0, in_corner = 0;
  for (const Vec3& p : c.points) {
    if (p.x() >= 1.5) continue;
    ++in_t1;
    if (p.x() + p.y() < 0.5) ++in_corner;  // sub-triangle with legs 0.5: a quarter of T1's area
  }
  // Binomial counts: n·p ± 5σ with σ = √(n·p·(1 − p)) (≈ 86.6 for n = 40000, p = 0.25).
  const double sigma_t1 = std::sqrt(n * 0.25 * 0.75);
  EXPECT_NEAR(double(in_t1), 0.25 * n, 5 * sigma_t1);
  // Inside T1 the √r1 construction is uniform: a quarter of T1's samples fall in the corner.
  const double sigma_corner = std::sqrt(in_t1 * 0.25 * 0.75);
  EXPECT_NEAR(double(in_corner), 0.25 * in_t1, 5 * sigma_corner);
  for (const Vec3& normal : c.normals) ASSERT_EQ(normal, Vec3::UnitZ());
}

// ---------------------------------------------------------------------------------------------
// Surface metrics

TEST(SurfaceMetrics, SphereShellAccuracyIsTheRadialGap) {
  // Points on a sphere of radius R = 53 mm against an icosphere of r = 50 mm (20480 faces). The
  // facets lie inside the 50 mm ball, so every distance is >= R − r = 3 mm; and the ray from the
  // centre to a point crosses a facet no nearer to the centre than the closest facet plane, so
  // every distance is <= 3 mm + (r − min plane distance) = 3 mm + the largest sagitta.
  const double r = 0.05;
  const Mesh sphere = make_icosphere(r, 5);
  ASSERT_EQ(sphere.faces.size(), 20480u);
  double max_sagitta = 0.0;
  for (const auto& f : sphere.faces) {
    const Vec3 &a = sphere.vertices[f[0]], &b = sphere.vertices[f[1]], &c = sphere.vertices[f[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    max_sagitta = std::max(max_sagitta, r - std::abs(n.dot(a)));
  }
  // ≈ ℓ²/(6r) for the largest facets (edge ℓ ≈ 2.1 mm): 14 µm, not negligible next to 0.01 mm.
  ASSERT_LT(max_sagitta, 0.015 * kMm);

  const std::vector<Vec3> points = points_on_sphere(0.053, 20000, stream("shell"));
  const std::vector<double> d = MeshDistance(sphere).distances(points);
  for (std::size_t i = 0; i < d.size(); ++i) {
    ASSERT_GE(d[i], 3 * kMm - 1e-9) << i;
    ASSERT_LE(d[i], 3 * kMm + max_sagitta + 1e-9) << i;
  }
  RandomStream rng = stream("shell-ground-truth");
  const SurfaceMetrics m = compare_to_mesh(points, sphere, rng);
  EXPECT_EQ(m.accuracy.count, points.size());
  EXPECT_NEAR(m.accuracy.mean, 3 * kMm, 0.01 * kMm);
  EXPECT_LE(m.accuracy.max, 3 * kMm + max_sagitta + 1e-9);
  // Sharper: over uniform directions the mean radial gap between ball and mesh is
  // (V_ball − V_mesh)/(4πr²) to first order in gap/r (≈ 9.0 µm here). The distance to a facet
  // along its normal is shorter than the radial one by ≈ 3 mm·θ²/2 <= 0.9 µm, θ being the angle
  // between direction and facet normal (<= circumradius/r ≈ 0.024). The Monte-Carlo error of the
  // mean over 20000 directions is ≈ 0.03 µm.
  const double mean_gap = (4.0 / 3.0 * M_PI * r * r * r - signed_volume(sphere)) / (4.0 * M_PI * r * r);
  EXPECT_GE(m.accuracy.mean, 3 * kMm + mean_gap - 1e-6);
  EXPECT_LE(m.accuracy.mean, 3 * kMm + mean_gap + 1e-7);
  // Every accuracy distance is in [3, 3.015] mm: none below 2 mm, all below 5 mm.
  EXPECT_EQ(m.precision[0], 0.0);
  EXPECT_EQ(m.precision[1], 1.0);
}

TEST(SurfaceMetrics, IdenticalMeshesScorePerfectly) {
  // Both directions measure samples of m to the mesh m itself: the distances are rounding only
  // (≈ 1e-17 m), far below the 1e-12 m asserted.
  const Mesh m = make_icosphere(0.05, 5);
  RandomStream rng = stream("identical");
  const SurfaceMetrics s = compare_meshes(m, m, rng);
  EXPECT_LT(s.chamfer_l1, 1e-12);
  EXPECT_LT(s.hausdorff, 1e-12);
  EXPECT_EQ(s.accuracy.count, 20000u);
  EXPECT_EQ(s.completeness.count, 20000u);
  EXPECT_EQ(s.fscore_at(0.002), 1.0);
  EXPECT_EQ(s.fscore_at(0.005), 1.0);
}

TEST(SurfaceMetrics, PointCompletenessHasTheClarkEvansSamplingFloor) {
  // The completion is N = 20000 samples of m itself: accuracy is rounding only, while completeness
  // measures independent ground-truth samples to the nearest completed point. For uniform points
  // of density λ = N/A on a surface, the distance from an independent point to the nearest one is
  // Rayleigh distributed with mean 0.5/√λ = 0.5·√(A/N) (Clark & Evans 1954); curvature at a
  // 1.25 mm spacing on a 50 mm sphere is negligible and a closed surface has no border effect.
  const Mesh m = make_icosphere(0.05, 5);
  RandomStream completion_rng = stream("completion");  // a stream other than the metrics' own
  const std::vector<Vec3> points = sample_surface(m, 20000, completion_rng).points;
  RandomStream rng = stream("floor-ground-truth");
  const SurfaceMetrics s = compare_to_mesh(points, m, rng);
  EXPECT_LT(s.accuracy.max, 1e-12);
  const double floor = 0.5 * std::sqrt(surface_area(m) / double(points.size()));  // ≈ 0.63 mm
  EXPECT_NEAR(s.completeness.mean, floor, 0.25 * floor) << "ratio " << s.completeness.mean / floor;
  EXPECT_NEAR(s.chamfer_l1, 0.5 * s.completeness.mean, 1e-12);
  // P(no completed point within r) = exp(−λπr²) = exp(−8.0) ≈ 3.4e-4 at r = 2 mm: recall ≈ 1.
  EXPECT_EQ(s.precision[0], 1.0);
  EXPECT_GT(s.recall[0], 0.99);
  EXPECT_GT(s.fscore_at(0.002), 0.99);
}

TEST(SurfaceMetrics, OffsetParallelSquaresSeparateTheThresholds) {
  // Two 200 mm squares, B = A moved by (1 mm, 0, 3 mm). A point of B above A is exactly 3 mm from A
  // (its foot is inside A); a point of B in the 1 mm strip x > 200 mm beyond A's edge is
  // √(t² + 3²) mm from A's edge, t <= 1 mm. The same holds from A to B. So every distance lies in
  // [3, √10 ≈ 3.16] mm: nothing is within 2 mm (P = R = F = 0) and everything within 5 mm
  // (P = R = F = 1). The strip holds 1 mm / 200 mm = 0.5 % of the area, so the median and the
  // 95th percentile are exactly 3 mm.
  const double side = 0.2;
  const Mesh a = square(side), b = square(side, Vec3(1 * kMm, 0, 3 * kMm));
  RandomStream rng = stream("squares");
  const SurfaceMetrics s = compare_meshes(b, a, rng);
  const double eps = 1e-12;
  for (const DistanceStats* d : {&s.accuracy, &s.completeness}) {
    EXPECT_NEAR(d->median, 3 * kMm, eps);
    EXPECT_NEAR(d->p95, 3 * kMm, eps);
    EXPECT_GE(d->mean, 3 * kMm - eps);
    EXPECT_LE(d->mean, 3 * kMm + 0.005 * (std::sqrt(10.0) - 3) * kMm * 1.5);  // strip share, +50 %
    EXPECT_LE(d->max, std::sqrt(10.0) * kMm + eps);
  }
  // ≈ 100 samples per direction fall in the strip; P(all have t < 0.55 mm, i.e. d < 3.05 mm) ≈ 0.55^100.
  EXPECT_GT(s.hausdorff, 3.05 * kMm);
  EXPECT_NEAR(s.hausdorff_p95, 3 * kMm, eps);
  ASSERT_EQ(s.thresholds, (std::vector<double>{0.002, 0.005}));
  EXPECT_EQ(s.precision, (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(s.recall, (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(s.fscore_at(0.002), 0.0);
  EXPECT_EQ(s.fscore_at(0.005), 1.0);
  EXPECT_GE(s.chamfer_l1, 3 * kMm - eps);
  EXPECT_LE(s.chamfer_l1, std::sqrt(10.0) * kMm);
}

TEST(SurfaceMetrics, FscoreAtAnUnevaluatedThresholdThrows) {
  const Mesh m = square(0.1);
  RandomStream rng = stream("unknown-threshold");
  SurfaceMetricsOptions options;
  options.ground_truth_samples = 100;
  const SurfaceMetrics s = compare_meshes(m, m, rng, options);
  EXPECT_EQ(s.fscore_at(0.005 * (1 + 1e-12)), 1.0);  // within the relative tolerance
  EXPECT_THROW(s.fscore_at(0.01), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Bad inputs

TEST(EvalInputs, EmptyOrInvalidInputsThrowInvalidArgument) {
  const Mesh m = square(0.1);
  const std::vector<Vec3> points = {{0.01, 0.01, 0.0}};
  RandomStream rng = stream("bad-inputs");
  EXPECT_THROW(sample_surface(Mesh{}, 10, rng), std::invalid_argument);
  EXPECT_THROW(sample_surface(m, 0, rng), std::invalid_argument);
  EXPECT_THROW(MeshDistance{Mesh{}}, std::invalid_argument);
  EXPECT_THROW(PointDistance{std::vector<Vec3>{}}, std::invalid_argument);
  EXPECT_THROW(compare_to_mesh({}, m, rng), std::invalid_argument);
  EXPECT_THROW(compare_to_mesh(points, Mesh{}, rng), std::invalid_argument);
  EXPECT_THROW(compare_meshes(Mesh{}, m, rng), std::invalid_argument);
  EXPECT_THROW(compare_meshes(m, Mesh{}, rng), std::invalid_argument);

  Mesh bad_index = m;
  bad_index.faces.push_back({0, 1, 7});  // only 4 vertices
  EXPECT_THROW(MeshDistance{bad_index}, std::invalid_argument);
  EXPECT_THROW(sample_surface(bad_index, 10, rng), std::invalid_argument);
  Mesh flat;  // one face whose corners are collinear: no area to sample or measure
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.faces = {{0, 1, 2}};
  EXPECT_THROW(sample_surface(flat, 10, rng), std::invalid_argument);
  EXPECT_THROW(MeshDistance{flat}, std::invalid_argument);

  SurfaceMetricsOptions no_samples;
  no_samples.ground_truth_samples = 0;
  EXPECT_THROW(compare_meshes(m, m, rng, no_samples), std::invalid_argument);
  SurfaceMetricsOptions negative_threshold;
  negative_threshold.fscore_thresholds = {0.002, -0.001};
  EXPECT_THROW(compare_to_mesh(points, m, rng, negative_threshold), std::invalid_argument);

  // Messages say what was expected.
  try {
    compare_to_mesh({}, m, rng);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected at least one completed point"), std::string::npos) << e.what();
  }
}
