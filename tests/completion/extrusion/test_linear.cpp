// Linear extrusion (completion/extrusion; paper §III-B last paragraphs, Fig. 6): face
// normals of a box seen on three faces, the extrusion axis and cross-section of prisms whose caps
// are barely seen, completion accuracy against the true mesh, determinism, failure reasons.
// Views: dense area-weighted samples of the object's mesh (object frame: z up, resting on z = 0)
// kept where the face points toward the viewpoint (the objects are convex, so back-face culling
// is exact visibility) and not grazing (< 80°), 1 mm Gaussian noise along the ray, normals
// re-estimated (k = 20) toward the viewpoint. Measured numbers are printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "completion/extrusion/extrusion.hpp"
#include "core/core.hpp"
#include "eval/eval.hpp"
#include "io/io.hpp"
#include "perception/perception.hpp"
#include "sim/sim.hpp"
#include "perception/perception.hpp"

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
