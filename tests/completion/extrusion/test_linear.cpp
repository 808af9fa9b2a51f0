// Linear extrusion (completion/extrusion; paper §III-B last paragraphs, Fig. 6): face
// normals of a box seen on three faces, the extrusion axis and cross-section of prisms whose caps
// are barely seen, completion accuracy against the true mesh, determinism, failure reasons.
// Views: dense area-weighted samples of the object's mesh (object frame: z up, resting on z = 0)
// kept where the face points toward the viewpoint (the objects are convex, so back-face culling
// is exact visibility) and not grazing (< 80°), 1 mm Gaussian noise along the ray, normals
// re-estimated (k = 20) toward the viewpoint. Measured numbers are printed. Then each step of
// fit_linear (linear_steps.hpp) on inputs whose answer is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "completion/extrusion/extrusion.hpp"
#include "completion/extrusion/linear_steps.hpp"
#include "core/core.hpp"
#include "eval/eval.hpp"
#include "io/io.hpp"
#include "perception/perception.hpp"
#include "sim/sim.hpp"

using namespace symgrasp;
using namespace symgrasp::completion;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = kPi / 180.0;
constexpr double kSpacing = 0.004;  // m
constexpr int kNeighbours = 40;

const io::ObjectSpec& household(const std::string& name) {
  static const std::vector<io::ObjectSpec> specs =
      io::load_household_dataset(fs::path(SYMGRASP_SOURCE_DIR) / "datasets/household.yaml");
  for (const io::ObjectSpec& s : specs)
    if (s.name == name) return s;
  throw std::runtime_error("no household object " + name);
}

RandomStream stream(const std::string& object, std::int64_t trial, const std::string& stage) {
  return RandomStream(StreamKey{2015, "test_extrusion_linear", object, "", trial, stage});
}

/// Angle between two directions up to sign (degrees, 0..90).
double line_angle_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) / kDeg;
}

/// The object seen from `elevation_deg` above the table and `azimuth_deg` about +z (from +x),
/// 0.9 m from the bounding-box centre; see the file comment.
Cloud view_of(const Mesh& mesh, double elevation_deg, double azimuth_deg, double noise_sigma,
              const std::string& object) {
  RandomStream rng = stream(object, 0, "view");
  // One sample per (4 mm)² of surface on average; normals from 40 neighbours (a ~14 mm patch, as
  // PCL users estimate Kinect normals over 1–2 cm): with 1 mm noise a smaller patch gives normals
  // tens of degrees off, which no 5° agreement test survives.
  const std::size_t n = static_cast<std::size_t>(surface_area(mesh) / (kSpacing * kSpacing));
  const Cloud all = eval::sample_surface(mesh, n, rng);
  const Vec3 centre = bounding_box(mesh.vertices).center();
  const double e = elevation_deg * kDeg, a = azimuth_deg * kDeg;
  const Vec3 vp = centre + 0.9 * Vec3(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Vec3 ray = (vp - all.points[i]).normalized();
    if (all.normals[i].dot(ray) > std::cos(80.0 * kDeg))
      pts.push_back(all.points[i] - noise_sigma * rng.gaussian() * ray);
  }
  return perception::estimate_normals(pts, vp, kNeighbours);
}

LinearOptions options_on_table() {
  LinearOptions o;
  o.table = Plane{Vec3::UnitZ(), 0.0};
  return o;
}

}  // namespace

TEST(FitLinear, BoxSeenOnThreeFacesGivesItsFaceNormals) {
  for (const std::string name : {"raisins_box", "cereal_box"}) {
    const Mesh mesh = io::build_procedural_mesh(household(name));
    const Cloud cloud = view_of(mesh, 35, 35, 0.001, name);
    RandomStream rng = stream(name, 0, "fit");
    const LinearFit fit = fit_linear(cloud, options_on_table(), rng);
    ASSERT_TRUE(fit.found) << fit.reason;
    ASSERT_GE(fit.face_normals.size(), 3u);
    // Each box axis is matched by a face normal within 2° (up to sign), and vice versa for the
    // first three clusters (the three visible faces).
    const Vec3 axes[3] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    for (const Vec3& ax : axes) {
      double best = 90;
      for (const Vec3& f : fit.face_normals) best = std::min(best, line_angle_deg(f, ax));
      std::printf("[linear] %s: %zu points, face normal nearest (%g %g %g): %.3f deg\n", name.c_str(),
                  cloud.size(), ax.x(), ax.y(), ax.z(), best);
      EXPECT_LT(best, 2.0) << name;
    }
    for (std::size_t k = 0; k < 3; ++k) {
      double best = 90;
      for (const Vec3& ax : axes) best = std::min(best, line_angle_deg(fit.face_normals[k], ax));
      EXPECT_LT(best, 2.0) << name << " cluster " << k;
    }
    // With the table, the box's axis is its up face normal.
    EXPECT_LT(line_angle_deg(fit.axis, Vec3::UnitZ()), 2.0) << name;
    std::printf("[linear] %s: %zu clusters, votes %d, axis tilt from z %.3f deg, quality %.3f, %.1f ms\n",
                name.c_str(), fit.face_normals.size(), fit.votes, line_angle_deg(fit.axis, Vec3::UnitZ()),
                fit.quality, fit.analysis_ms);
  }
}

TEST(FitLinear, CompletedBoxLiesOnTheTrueMesh) {
  for (const std::string name : {"raisins_box", "cereal_box"}) {
    const Mesh mesh = io::build_procedural_mesh(household(name));
    const Cloud cloud = view_of(mesh, 35, 35, 0.001, name);
    RandomStream rng = stream(name, 0, "fit");
    const LinearFit fit = fit_linear(cloud, options_on_table(), rng);
    ASSERT_TRUE(fit.found) << fit.reason;
    ASSERT_GT(fit.completed.size(), 100u);
    ASSERT_TRUE(fit.completed.has_normals());
    const eval::MeshDistance md(mesh);
    const std::vector<double> d = md.distances(fit.completed.points);
    double mean = 0, mx = 0;
    for (double x : d) { mean += x; mx = std::max(mx, x); }
    mean /= d.size();
    // Extent and cross-section against the box's size.
    const Vec3 ext = bounding_box(mesh.vertices).extents();
    const double area = polygon_area(fit.polygon);
    std::printf("[linear] %s completed: %zu points, mean %.2f mm, max %.2f mm; profile area %.2f cm2 "
                "(true %.2f), length %.1f mm (true %.1f)\n",
                name.c_str(), fit.completed.size(), mean * 1e3, mx * 1e3, area * 1e4, ext.x() * ext.y() * 1e4,
                (fit.w_max - fit.w_min) * 1e3, ext.z() * 1e3);
    EXPECT_LT(mean, 0.002) << name;
    EXPECT_NEAR(area, ext.x() * ext.y(), 0.10 * ext.x() * ext.y()) << name;
    // Outward normals: the completed normals point away from the box centre.
    const Vec3 c = bounding_box(mesh.vertices).center();
    std::size_t outward = 0;
    for (std::size_t i = 0; i < fit.completed.size(); ++i)
      if (fit.completed.normals[i].dot(fit.completed.points[i] - c) > 0) ++outward;
    EXPECT_EQ(outward, fit.completed.size()) << name;
  }
}

TEST(FitLinear, PrismAxisAndCrossSectionWithCapsBarelySeen) {
  struct Case {
    std::string name;
    double elevation_deg;
    bool check_area;
  };
  // Triangular prism from +x at 80°: both slanted faces (the far one at 70° incidence), caps at
  // grazing incidence (unseen).
  // Milk carton from +x at 30°: the +x wall and one gable slope (half the cross-section: axis
  // only); at 60°: wall and both gable slopes (the table closes the rest).
  const Case cases[] = {{"triangular_prism", 80, true}, {"milk_carton", 30, false}, {"milk_carton", 60, true}};
  for (const Case& cs : cases) {
    const io::ObjectSpec& spec = household(cs.name);
    const Mesh mesh = io::build_procedural_mesh(spec);
    const Cloud cloud = view_of(mesh, cs.elevation_deg, 0, 0.001, cs.name);
    RandomStream rng = stream(cs.name, 0, "fit");
    const LinearFit fit = fit_linear(cloud, options_on_table(), rng);
    ASSERT_TRUE(fit.found) << cs.name << ": " << fit.reason;
    const double tilt = line_angle_deg(fit.axis, Vec3::UnitY());
    const double area = polygon_area(fit.polygon);
    const double true_area = std::abs(polygon_area(spec.truth.profile));
    std::printf("[linear] %s at %g deg: %zu points, %zu clusters, axis %.3f deg from y, quality %.3f, "
                "area %.2f cm2 (true %.2f, %+.1f %%), %.1f ms\n",
                cs.name.c_str(), cs.elevation_deg, cloud.size(), fit.face_normals.size(), tilt, fit.quality,
                area * 1e4, true_area * 1e4, 100 * (area / true_area - 1), fit.analysis_ms);
    EXPECT_LT(tilt, 2.0) << cs.name;
    if (cs.check_area) {
      ASSERT_GT(true_area, 0) << cs.name;
      EXPECT_NEAR(area, true_area, 0.15 * true_area) << cs.name;
    }
  }
}

TEST(FitLinear, MirrorProfileCompletesALShape) {
  // Seen from 5° above the table, the box's top is culled (85° incidence) and only two walls
  // remain: along the vertical axis they project to an L, whose hull is about half the rectangle;
  // reflecting it about a wall's bisector (the best symmetry line) closes the rectangle.
  const Mesh mesh = io::build_procedural_mesh(household("raisins_box"));
  const Cloud cloud = view_of(mesh, 5, 35, 0.0, "raisins_box_mirror");
  const double true_area = 0.065 * 0.030;
  double areas[2];
  for (int k = 0; k < 2; ++k) {
    LinearOptions o;
    o.up = Vec3::UnitZ();
    o.profile = k == 0 ? "hull" : "mirror";
    RandomStream rng = stream("raisins_box", 0, "mirror");
    const LinearFit fit = fit_linear(cloud, o, rng);
    ASSERT_TRUE(fit.found) << fit.reason;
    EXPECT_LT(line_angle_deg(fit.axis, Vec3::UnitZ()), 2.0);
    areas[k] = polygon_area(fit.polygon);
    std::printf("[linear] raisins_box walls only, %s profile: area %.2f cm2 (true %.2f), %.1f ms\n",
                o.profile.c_str(), areas[k] * 1e4, true_area * 1e4, fit.analysis_ms);
  }
  EXPECT_LT(areas[0], 0.7 * true_area);
  EXPECT_NEAR(areas[1], true_area, 0.10 * true_area);
}

TEST(FitLinear, SameStreamKeySameResult) {
  const Mesh mesh = io::build_procedural_mesh(household("milk_carton"));
  const Cloud cloud = view_of(mesh, 60, 0, 0.001, "milk_carton");
  RandomStream a = stream("milk_carton", 3, "fit"), b = stream("milk_carton", 3, "fit");
  const LinearFit fa = fit_linear(cloud, options_on_table(), a);
  const LinearFit fb = fit_linear(cloud, options_on_table(), b);
  ASSERT_TRUE(fa.found);
  EXPECT_EQ(fa.axis, fb.axis);
  EXPECT_EQ(fa.votes, fb.votes);
  ASSERT_EQ(fa.polygon.size(), fb.polygon.size());
  for (std::size_t i = 0; i < fa.polygon.size(); ++i) EXPECT_EQ(fa.polygon[i], fb.polygon[i]);
  ASSERT_EQ(fa.completed.size(), fb.completed.size());
  for (std::size_t i = 0; i < fa.completed.size(); ++i) ASSERT_EQ(fa.completed.points[i], fb.completed.points[i]);
  EXPECT_EQ(fa.w_min, fb.w_min);
  EXPECT_EQ(fa.w_max, fb.w_max);
}

TEST(FitLinear, ReportsWhyNothingWasFound) {
  RandomStream rng = stream("none", 0, "fit");
  Cloud few;
  for (int i = 0; i < 10; ++i) {
    few.points.emplace_back(0.01 * i, 0, 0);
    few.normals.emplace_back(0, 0, 1);
  }
  LinearFit f = fit_linear(few, LinearOptions{}, rng);
  EXPECT_FALSE(f.found);
  EXPECT_NE(f.reason.find("too few points"), std::string::npos) << f.reason;

  Cloud no_normals;
  for (int i = 0; i < 100; ++i) no_normals.points.emplace_back(0.001 * i, 0.002 * (i % 7), 0);
  f = fit_linear(no_normals, LinearOptions{}, rng);
  EXPECT_FALSE(f.found);
  EXPECT_NE(f.reason.find("normals"), std::string::npos) << f.reason;

  LinearOptions bad;
  bad.profile = "spline";
  EXPECT_THROW(fit_linear(few, bad, rng), std::invalid_argument);
}

// The choice between rotational, linear and no extrusion, on exact surface samples seen from one
// side: a can is a surface of revolution (and also a prism: rotational must win the tie), a box
// only a prism, and a sphere explains every axis through its centre.
TEST(ExtrusionChoice, CansAreRotationalBoxesLinear) {
  using namespace symgrasp;
  auto front = [](const Mesh& m, const std::string& key) {
    RandomStream rng(StreamKey{5, "test", key, "-", 0, "samples"});
    const Cloud all = eval::sample_surface(m, 12000, rng);
    const Vec3 eye(0.6, 0.35, 0.45);
    Cloud out;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all.normals[i].dot((eye - all.points[i]).normalized()) > 0.17) {  // within 80° of the view
        out.points.push_back(all.points[i]);
        out.normals.push_back(all.normals[i]);
      }
    return out;
  };
  const Mesh can = make_revolved_profile({{0, 0}, {0.033, 0}, {0.033, 0.12}, {0, 0.12}}, 96);
  const Mesh box = make_extruded_polygon({{-0.05, -0.02}, {0.05, -0.02}, {0.05, 0.02}, {-0.05, 0.02}}, 0.15);
  completion::RotationalOptions ro;
  completion::LinearOptions lo;
  lo.table = Plane{Vec3::UnitZ(), 0.0};
  const completion::ExtrusionChoiceOptions co;
  RandomStream r1(StreamKey{5, "test", "can", "-", 0, "choice"}), r2(StreamKey{5, "test", "box", "-", 0, "choice"});
  const auto c_can = completion::choose_extrusion(front(can, "can"), ro, lo, co, r1);
  const auto c_box = completion::choose_extrusion(front(box, "box"), ro, lo, co, r2);
  EXPECT_EQ(c_can.kind, "rotational") << c_can.rotational_score << " vs " << c_can.linear_score;
  EXPECT_EQ(c_box.kind, "linear") << c_box.rotational_score << " vs " << c_box.linear_score;
  EXPECT_GT(c_can.rotational_score, 0.9);  // exact samples: every normal lies in its meridian plane
  EXPECT_LT(c_box.rotational_score, c_box.linear_score);
}

// The table-normal start of the rotational analysis must not turn a flat linear object into a
// disc: the Dove-like soap bar (90 x 60 x 30 mm, vertical edges rounded 15 mm) in simulated
// Kinect frames at the paper's three Table II cells, table known to both analyses as in table2.
// Seen from above it is mostly its top face, which any vertical axis explains; the upright
// rotational axis then explains more normals than the linear one, but the RANSAC-start
// rotational axis explains fewer than the linear extrusion, so the linear extrusion is chosen.
TEST(ExtrusionChoice, SoapBarOnTheTableStaysLinear) {
  using namespace symgrasp;
  const auto specs = io::load_household_dataset(fs::path(SYMGRASP_SOURCE_DIR) / "datasets/household.yaml");
  const auto it = std::find_if(specs.begin(), specs.end(), [](const io::ObjectSpec& o) { return o.name == "soap_bar"; });
  ASSERT_NE(it, specs.end());
  const Mesh soap = io::build_procedural_mesh(*it);
  for (const std::string location : {"B4", "C3", "C4"}) {
    sim::Scene scene;
    scene.add("soap_bar", soap, table_location(location));
    const sim::RayCaster caster(scene);
    const sim::KinectCamera camera;
    const sim::SensorFrame frame =
        sim::simulate_frame(caster, camera, sim::SensorOptions{}, RandomStream(StreamKey{1, "test", "soap_bar", location, 0, "sensor"}));
    const perception::Perception seen = perception::perceive(frame.depth, camera.intrinsics, camera.world_T_camera);
    ASSERT_EQ(seen.objects.size(), 1u) << location;
    const View& view = seen.objects[0].view;
    completion::RotationalOptions ro;
    ro.table = view.table;
    completion::LinearOptions lo;
    lo.table = view.table;
    RandomStream rng(StreamKey{1, "test", "soap_bar", location, 0, "extrusion"});
    const auto c = completion::choose_extrusion(view.cloud, ro, lo, completion::ExtrusionChoiceOptions{}, rng);
    std::printf("soap bar at %s: %s (rotational start %s, %.3f; linear %.3f)\n", location.c_str(), c.kind.c_str(),
                c.rotational.start.c_str(), c.rotational_score, c.linear_score);
    EXPECT_EQ(c.kind, "linear") << location;
  }
}

// =============================================================================================
// The steps of fit_linear (linear_steps.hpp), each on inputs whose answer is known.
namespace {

/// `count` copies of each of `dirs[k]` (counts[k] of them), in blocks.
std::vector<Vec3> repeated(const std::vector<Vec3>& dirs, const std::vector<int>& counts) {
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < dirs.size(); ++k) out.insert(out.end(), std::size_t(counts[k]), dirs[k]);
  return out;
}

std::vector<std::size_t> all_indices(std::size_t n) {
  std::vector<std::size_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = i;
  return out;
}

}  // namespace

// Step 1. Pairs of equal normals vote for that normal exactly; pairs of perpendicular normals do
// not vote.
TEST(LinearSteps, SimilarNormalsVoteForTheirDirection) {
  const std::vector<Vec3> normals = repeated({Vec3::UnitZ(), Vec3::UnitX()}, {50, 50});
  RandomStream rng = stream("votes", 0, "pairs");
  const std::vector<Vec3> votes =
      detail::similar_normal_votes(normals, all_indices(normals.size()), 400, std::cos(5 * kDeg), rng);
  EXPECT_GT(votes.size(), 120u);  // about half of the pairs
  EXPECT_LT(votes.size(), 280u);
  for (const Vec3& v : votes) ASSERT_TRUE(v == Vec3::UnitZ() || v == Vec3::UnitX()) << v.transpose();
  // Only the remaining points vote: the z block alone gives a vote per pair.
  std::vector<std::size_t> z_only(50);
  for (std::size_t i = 0; i < 50; ++i) z_only[i] = i;
  RandomStream r2 = stream("votes", 0, "pairs");
  EXPECT_EQ(detail::similar_normal_votes(normals, z_only, 100, std::cos(5 * kDeg), r2).size(), 100u);
}

// Step 2. The mean normal near a direction, antipodes identified, signed toward the majority; the
// rounds of a box's normals (three faces of 300, 200 and 100 points) give its three face normals.
TEST(LinearSteps, FaceDirectionsOfABoxAreItsFaceNormals) {
  const Vec3 tilted(std::sin(2 * kDeg), 0, std::cos(2 * kDeg));
  const std::vector<Vec3> near_z{Vec3::UnitZ(), Vec3::UnitZ(), -Vec3::UnitZ(), tilted, Vec3::UnitX()};
  const Vec3 c = detail::mean_normal_direction(near_z, all_indices(near_z.size()), -Vec3::UnitZ(), std::cos(5 * kDeg));
  EXPECT_GT(c.z(), 0.999);  // three of four point up
  EXPECT_NEAR(c.y(), 0.0, 1e-15);

  const std::vector<Vec3> normals = repeated({Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()}, {300, 200, 100});
  LinearFit fit;
  RandomStream rng = stream("box_normals", 0, "rounds");
  ASSERT_TRUE(detail::face_directions(normals, LinearOptions{}, rng, fit));
  ASSERT_EQ(fit.face_normals.size(), 3u);
  EXPECT_EQ(fit.face_normals[0], Vec3::UnitX());
  EXPECT_EQ(fit.face_normals[1], Vec3::UnitY());
  EXPECT_EQ(fit.face_normals[2], Vec3::UnitZ());
  EXPECT_EQ(fit.cluster_points, (std::vector<int>{300, 200, 100}));
  EXPECT_GT(fit.votes, 0);

  std::vector<Vec3> spread;  // no two normals within 5°: no votes in the first round
  for (int i = 0; i < 60; ++i) spread.push_back(Vec3(std::cos(i * 6 * kDeg), std::sin(i * 6 * kDeg), 0));
  LinearFit none;
  RandomStream r2 = stream("spread", 0, "rounds");
  EXPECT_FALSE(detail::face_directions(spread, LinearOptions{}, r2, none));
  EXPECT_EQ(none.votes, 0);
}

// Step 3. A prism seen only on its walls (normals ±x, ±y): the candidates are the two face
// directions and their cross product, which explains every point as a wall and wins without an
// up hint; with up = y the candidate closest to up wins among the equally explaining ones. The
// refinement turns a candidate 3° off onto the walls' true axis.
TEST(LinearSteps, ExtrusionDirectionOfAPrismSeenOnItsWalls) {
  const std::vector<Vec3> walls = repeated({Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY()}, {40, 40, 30, 30});
  const double tol = 10 * kDeg;
  const std::vector<Vec3> cand = detail::axis_candidates({Vec3::UnitX(), Vec3::UnitY()});
  ASSERT_EQ(cand.size(), 3u);
  EXPECT_EQ(cand[2], Vec3::UnitZ());
  EXPECT_EQ(detail::axis_candidates({Vec3::UnitX(), Vec3(std::cos(10 * kDeg), std::sin(10 * kDeg), 0)}).size(), 2u);
  const detail::AxisScore z = detail::score_axis(walls, Vec3::UnitZ(), tol), x = detail::score_axis(walls, Vec3::UnitX(), tol);
  EXPECT_EQ(z.perpendicular, 1.0);
  EXPECT_EQ(x.perpendicular, 60.0 / 140.0);
  EXPECT_EQ(x.parallel, 80.0 / 140.0);
  EXPECT_EQ(detail::choose_axis_candidate(cand, walls, std::nullopt, tol), 2);
  EXPECT_EQ(detail::choose_axis_candidate(cand, walls, Vec3::UnitY(), tol), 1);
  const std::optional<Vec3> axis = detail::extrusion_direction(walls, {Vec3::UnitX(), Vec3::UnitY()}, std::nullopt, tol);
  ASSERT_TRUE(axis.has_value());
  EXPECT_NEAR(axis->z(), 1.0, 1e-12);

  const Vec3 a(std::sin(3 * kDeg), 0, std::cos(3 * kDeg));  // the true axis
  const auto [e1, e2] = perpendicular_basis(a);
  std::vector<Vec3> tilted_walls;
  for (int i = 0; i < 36; ++i) tilted_walls.push_back(std::cos(i * 10 * kDeg) * e1 + std::sin(i * 10 * kDeg) * e2);
  EXPECT_GT(detail::refine_axis(tilted_walls, Vec3::UnitZ(), tol).dot(a), 1.0 - 1e-12);

  EXPECT_EQ(detail::signed_axis(Vec3(0, 0, -1), std::nullopt), Vec3::UnitZ());
  EXPECT_EQ(detail::signed_axis(Vec3(0.1, 0, -1), Vec3(1, 0, 0)), Vec3(0.1, 0, -1));  // toward up
  EXPECT_EQ(detail::signed_axis(Vec3(-1, 0, 0), Vec3::UnitZ()), Vec3::UnitX());       // perpendicular to up
  LinearOptions o;
  EXPECT_FALSE(detail::up_direction(o).has_value());
  o.up = Vec3(0, 0, 2);
  EXPECT_EQ(*detail::up_direction(o), Vec3::UnitZ());
  o.table = Plane{Vec3(0, -3, 0), 0.0};
  EXPECT_EQ(*detail::up_direction(o), -Vec3::UnitY());
}

// Step 4. A lying prism (axis x, on the table z = 0): the frame's y is up and its origin on the
// table; an upright one takes y from a face direction and its extent reaches down to the table.
TEST(LinearSteps, ProfileFrameAndExtentRestOnTheTable) {
  const std::vector<Vec3> pts{Vec3(0, 0, 0.02), Vec3(0.1, 0, 0.04), Vec3(0.05, 0.01, 0.03)};
  const Plane table{Vec3::UnitZ(), 0.0};
  const double tol = 10 * kDeg;
  const detail::ProfileFrame lying = detail::profile_frame(pts, Vec3::UnitX(), {}, Vec3::UnitZ(), table, tol);
  EXPECT_TRUE(lying.horizontal);
  EXPECT_FALSE(lying.vertical);
  EXPECT_EQ(Vec3(lying.R.col(1)), Vec3::UnitZ());
  EXPECT_EQ(Vec3(lying.R.col(0)), Vec3::UnitY());
  EXPECT_NEAR(lying.origin.z(), 0.0, 1e-15);
  EXPECT_NEAR(lying.R.determinant(), 1.0, 1e-12);

  const detail::ProfileFrame upright = detail::profile_frame(pts, Vec3::UnitZ(), {Vec3::UnitY()}, Vec3::UnitZ(), table, tol);
  EXPECT_TRUE(upright.vertical);
  EXPECT_EQ(Vec3(upright.R.col(1)), Vec3::UnitY());
  EXPECT_NEAR(upright.origin.z(), 0.03, 1e-15);
  std::vector<Vec2> uv;
  std::vector<double> w;
  detail::project_to_profile(pts, upright, uv, w);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NEAR(w[0], -0.01, 1e-15);
  EXPECT_NEAR(uv[1].x(), 0.1 - 0.05, 1e-15);  // x = y × axis = x (world)
  LinearOptions o;
  o.trim_share = 0;
  const auto [lo, hi] = detail::trimmed_extent(w, o, upright);
  EXPECT_EQ(lo, w[0]);
  EXPECT_EQ(hi, w[1]);
  o.table = table;
  EXPECT_NEAR(detail::trimmed_extent(w, o, upright).first, -0.03, 1e-15);  // down to the table
}

// Step 5. Trimming drops a far outlier only; the hull of two walls of a rectangle (an L) is half
// of it, and the mirrored profile (about the x = 0 line, the rectangle's symmetry) all of it; on a
// table, a lying profile reaches down to v = 0.
TEST(LinearSteps, CrossSectionOfAnLIsCompletedByItsMirrorImage) {
  std::vector<Vec2> grid;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) grid.emplace_back(0.001 * i, 0.001 * j);
  grid.emplace_back(0.5, 0.5);
  EXPECT_EQ(detail::trimmed_profile_points(grid, 0.0).size(), grid.size());
  const std::vector<Vec2> trimmed = detail::trimmed_profile_points(grid, 0.0005);
  EXPECT_EQ(std::count(trimmed.begin(), trimmed.end(), Vec2(0.5, 0.5)), 0);
  EXPECT_GT(trimmed.size(), grid.size() - 40);

  const double a = 0.04, b = 0.02;  // half sizes
  std::vector<Vec2> l_shape;
  for (int i = 0; i <= 160; ++i) l_shape.emplace_back(-a + 2 * a * i / 160, -b);  // bottom wall
  for (int i = 0; i <= 80; ++i) l_shape.emplace_back(a, -b + 2 * b * i / 80);      // right wall
  detail::ProfileFrame frame;
  frame.R = Eigen::Matrix3d::Identity();
  frame.origin = Vec3::Zero();
  LinearOptions hull;
  const std::vector<Vec2> h = detail::cross_section(l_shape, hull, {}, frame);
  LinearOptions mirror;
  mirror.profile = "mirror";
  const std::vector<Vec2> m = detail::cross_section(l_shape, mirror, {}, frame);
  std::printf("[linear] L of %g x %g mm: hull %.2f cm2, mirrored %.2f cm2\n", 2e3 * a, 2e3 * b, polygon_area(h) * 1e4,
              polygon_area(m) * 1e4);
  EXPECT_NEAR(polygon_area(h), 2 * a * b, 0.02 * a * b);
  EXPECT_NEAR(polygon_area(m), 4 * a * b, 0.1 * 4 * a * b);
  EXPECT_GT(polygon_area(m), 0.0);  // counter-clockwise

  std::vector<Vec2> raised;  // a square 10 mm above the table
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) raised.emplace_back(-0.02 + 0.002 * i, 0.01 + 0.001 * j);
  LinearOptions on_table;
  on_table.table = Plane{Vec3::UnitZ(), 0.0};
  frame.horizontal = true;
  EXPECT_NEAR(polygon_area(detail::cross_section(raised, on_table, {}, frame)), 0.04 * 0.03, 1e-8);
}

// Step 6. The sampled prism of a 40 mm square over 100 mm: every point on a wall with its outward
// normal or on a cap with ±axis, as many points on each cap, in the frame's world position.
TEST(LinearSteps, SampledPrismLiesOnItsWallsAndCaps) {
  const std::vector<Vec2> square{{-0.02, -0.02}, {0.02, -0.02}, {0.02, 0.02}, {-0.02, 0.02}};
  Pose T = Pose::Identity();
  T.translation() = Vec3(0.5, 0.0, 0.1);
  const Cloud c = detail::sample_prism(square, 0.0, 0.1, T, 0.004);
  ASSERT_GT(c.size(), 0u);
  int bottom = 0, top = 0, wall = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec3 p = c.points[i] - T.translation();
    const Vec3& n = c.normals[i];
    if (n == Vec3(0, 0, -1)) { ++bottom; EXPECT_NEAR(p.z(), 0.0, 1e-15); continue; }
    if (n == Vec3(0, 0, 1)) { ++top; EXPECT_NEAR(p.z(), 0.1, 1e-15); continue; }
    ++wall;
    EXPECT_NEAR(std::max(std::abs(p.x()), std::abs(p.y())), 0.02, 1e-15);
    EXPECT_NEAR(n.dot(Vec3(p.x(), p.y(), 0)), 0.02, 1e-15);  // outward, unit
    EXPECT_GT(p.z(), 0.0);
    EXPECT_LT(p.z(), 0.1);
  }
  EXPECT_EQ(bottom, top);
  EXPECT_EQ(bottom, 100);  // (40 mm / 4 mm)² cells
  EXPECT_GE(wall, 4 * 10 * 25);  // 10 samples along each edge, 25 along the axis (one more on rounding)
  EXPECT_LE(wall, 4 * 11 * 26);
}
