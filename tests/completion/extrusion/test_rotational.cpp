// Rotational extrusion (completion/extrusion; paper §III-B): the sign of eq. 3 on exact
// solids of revolution, axis accuracy on the paper's 30 % cut protocol with Kinect-like noise,
// completion accuracy, profiles with inner walls, determinism; then each step of fit_rotational
// (rotational_steps.hpp) on inputs whose answer is known. Ground truth: the household objects'
// axis is z through the origin of the object frame. Measured numbers are printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "completion/extrusion/extrusion.hpp"
#include "completion/extrusion/rotational_steps.hpp"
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

const io::ObjectSpec& household(const std::string& name) {
  static const std::vector<io::ObjectSpec> specs =
      io::load_household_dataset(fs::path(SYMGRASP_SOURCE_DIR) / "datasets/household.yaml");
  for (const io::ObjectSpec& s : specs)
    if (s.name == name) return s;
  throw std::runtime_error("no household object " + name);
}

RandomStream stream(const std::string& object, std::int64_t trial, const std::string& stage) {
  return RandomStream(StreamKey{2015, "test_extrusion", object, "", trial, stage});
}

double height_of(const Mesh& m) { return bounding_box(m.vertices).extents().z(); }

/// Angle between two lines (degrees, 0..90).
double angle_deg(const Line& a, const Line& b) {
  return std::acos(std::min(1.0, std::abs(a.direction.normalized().dot(b.direction.normalized())))) / kDeg;
}

/// Distance between the fitted axis and the true axis (z through the origin) at height z0: where
/// the fitted axis crosses the plane z = z0, its distance from (0, 0, z0).
double offset_at(const Line& fitted, double z0) {
  const Vec3 d = fitted.direction.normalized();
  const double t = (z0 - fitted.point.z()) / d.z();
  const Vec3 p = fitted.point + t * d;
  return Vec2(p.x(), p.y()).norm();
}

/// Arc of the side wall the points cover around the true axis (degrees): 360 minus the largest
/// angular gap among the points at least 1 cm from the axis and 1 cm from the top and bottom
/// (the caps would cover every angle).
double arc_seen_deg(const std::vector<Vec3>& pts, double height) {
  std::vector<double> a;
  a.reserve(pts.size());
  for (const Vec3& p : pts)
    if (p.z() > 0.01 && p.z() < height - 0.01 && Vec2(p.x(), p.y()).norm() > 0.01)
      a.push_back(std::atan2(p.y(), p.x()));
  if (a.size() < 2) return 0.0;
  std::sort(a.begin(), a.end());
  double gap = a.front() + 2 * kPi - a.back();
  for (std::size_t i = 1; i < a.size(); ++i) gap = std::max(gap, a[i] - a[i - 1]);
  return 360.0 - gap / kDeg;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double h = (v.size() - 1) * q;
  const std::size_t i = static_cast<std::size_t>(h);
  return i + 1 < v.size() ? v[i] + (h - i) * (v[i + 1] - v[i]) : v[i];
}

/// The paper's protocol: a 30 % connected patch of the mesh, disparity noise as seen from
/// 0.85 m (σ_z = 1.425e-3 · 0.85² ≈ 1.0 mm), holes on or off, normals re-estimated (k = 20)
/// toward the viewpoint.
struct CutCloud {
  Cloud cloud;
  Vec3 viewpoint;
};
CutCloud cut_cloud(const Mesh& mesh, bool holes, RandomStream& rng, int normal_neighbours = 20) {
  sim::CutOptions co;
  co.samples = 20000;
  co.output_points = 4000;
  co.distance = 0.85;
  sim::NoiseModel noise;  // "disparity"
  sim::SensorOptions so;
  so.holes = holes;
  const sim::CutView cut = sim::cut_view(mesh, co, noise, so, sim::KinectCamera{}, rng);
  CutCloud out;
  out.cloud = perception::estimate_normals(cut.cloud.points, cut.viewpoint, normal_neighbours);
  out.viewpoint = cut.viewpoint;
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The fast energy is eq. 3 as written, to the last bit: the definition below (the points' (r, h)
// with Eigen, bilinear mass into two padded grids staggered by half a cell, the ring dropped, the
// four-neighbour contrast of every inner cell in row-major order) gives the same double for an
// odd number of points (the vector loop's tail) at axes tilted and moved off the grid's own.
namespace {
double plain_rotational_energy(const std::vector<Vec3>& points, const Line& axis, const EnergyGrid& g) {
  const int W = g.r_cells + 2, H = g.h_cells + 2;
  const Vec3 d = axis.direction.normalized();
  const double w = 1.0 / static_cast<double>(points.size());
  double contrast_sum[2] = {0.0, 0.0};
  for (int phase = 0; phase < 2; ++phase) {
    const double shift = 0.5 * phase;
    std::vector<double> c(static_cast<std::size_t>(W) * H, 0.0);
    for (const Vec3& p : points) {
      const Vec3 v = p - axis.point;
      const double h = v.dot(d), r = std::sqrt(std::max(0.0, v.squaredNorm() - h * h));
      const double gr = r / g.r_cell - 0.5 + shift + 1.0, gh = (h - g.h_min) / g.h_cell - 0.5 + shift + 1.0;
      const double fr = std::floor(gr), fh = std::floor(gh);
      if (!(fr >= 0.0 && fh >= 0.0 && fr < W - 1 && fh < H - 1)) continue;
      const std::size_t i = static_cast<std::size_t>(fr), j = static_cast<std::size_t>(fh);
      const double tr = gr - fr, th = gh - fh;
      c[j * W + i] += w * (1 - tr) * (1 - th);
      c[j * W + i + 1] += w * tr * (1 - th);
      c[(j + 1) * W + i] += w * (1 - tr) * th;
      c[(j + 1) * W + i + 1] += w * tr * th;
    }
    auto at = [&](int x, int y) { return (x == 0 || y == 0 || x == W - 1 || y == H - 1) ? 0.0 : c[y * W + x]; };
    for (int y = 1; y < H - 1; ++y)
      for (int x = 1; x < W - 1; ++x) {
        const double v = at(x, y);
        contrast_sum[phase] += std::abs(v - at(x - 1, y)) + std::abs(v - at(x + 1, y)) + std::abs(v - at(x, y - 1)) +
                               std::abs(v - at(x, y + 1));
      }
  }
  return -(0.5 * (contrast_sum[0] + contrast_sum[1])) / (static_cast<double>(g.r_cells) * g.h_cells * 4.0);
}
}  // namespace

TEST(RotationalEnergy, IsTheDefinitionToTheLastBit) {
  const Mesh mesh = io::build_procedural_mesh(household("jam_jar"));
  RandomStream rng = stream("jam_jar", 0, "bitwise");
  const Cloud all = eval::sample_surface(mesh, 3001, rng);
  const double H = height_of(mesh);
  const Line start{Vec3(0.001, 0, H / 2), Vec3(std::sin(kDeg), 0, std::cos(kDeg))};
  const EnergyGrid grid = make_energy_grid(all.points, start, RotationalOptions{}.grid_cells);
  for (int k = 0; k < 6; ++k) {
    const Line axis{Vec3(0.002 * k - 0.005, 0.001 * k, H / 2), (Vec3::UnitZ() + 0.03 * (k - 3) * Vec3::UnitX()).normalized()};
    EXPECT_EQ(rotational_energy(all.points, axis, grid), plain_rotational_energy(all.points, axis, grid)) << "axis " << k;
  }
}

// ---------------------------------------------------------------------------------------------
// The sign of eq. 3: on exact samples of solids of revolution, the TRUE axis gives the lowest
// −E (highest contrast) against axes tilted by 0.5° or moved by 1 mm. The grid is fixed from an
// axis 1° and 1 mm off, as fit_rotational fixes it from its (imperfect) initial axis.
TEST(RotationalEnergy, TrueAxisBeatsHalfDegreeAndOneMillimetrePerturbations) {
  for (const std::string name : {"soda_can", "jam_jar", "creamer_bottle"}) {
    const Mesh mesh = io::build_procedural_mesh(household(name));
    const double H = height_of(mesh);
    RandomStream rng = stream(name, 0, "samples");
    const Cloud all = eval::sample_surface(mesh, 12000, rng);
    std::vector<Vec3> half;  // a partial view: the x > 0 half (180° of arc)
    for (const Vec3& p : all.points)
      if (p.x() > 0) half.push_back(p);
    for (const std::vector<Vec3>* pts : std::vector<const std::vector<Vec3>*>{&all.points, &half}) {
      const Line truth{Vec3(0, 0, H / 2), Vec3::UnitZ()};
      const Line init{Vec3(0.001, 0, H / 2), Vec3(std::sin(kDeg), 0, std::cos(kDeg))};
      const EnergyGrid grid = make_energy_grid(*pts, init, RotationalOptions{}.grid_cells);
      const double e_true = rotational_energy(*pts, truth, grid);
      double best_perturbed = 1e300;  // lowest −E among the perturbed axes
      for (int k = 0; k < 8; ++k) {
        const double phi = k * kPi / 4;
        const Vec3 u(std::cos(phi), std::sin(phi), 0);
        const Line tilted{truth.point, (Vec3::UnitZ() + std::tan(0.5 * kDeg) * u).normalized()};
        const Line moved{truth.point + 0.001 * u, Vec3::UnitZ()};
        const double et = rotational_energy(*pts, tilted, grid), em = rotational_energy(*pts, moved, grid);
        EXPECT_LT(e_true, et) << name << " tilt 0.5° toward " << k * 45 << "°";
        EXPECT_LT(e_true, em) << name << " offset 1 mm toward " << k * 45 << "°";
        best_perturbed = std::min(best_perturbed, std::min(et, em));
      }
      std::printf("%s (%s): -E true axis %.6g, best perturbed axis %.6g (%.1f %% higher)\n", name.c_str(),
                  pts == &half ? "half" : "full", e_true, best_perturbed,
                  100.0 * (best_perturbed - e_true) / std::abs(e_true));
      // The exact kernel density (the paper's reference objective) agrees on the sign.
      std::vector<Vec3> sub;
      for (std::size_t i = 0; i < pts->size(); i += pts->size() / 600 + 1) sub.push_back((*pts)[i]);
      const double k_true = rotational_kde_energy(sub, truth, 0.002);
      const double k_tilt = rotational_kde_energy(sub, {truth.point, (Vec3::UnitZ() + std::tan(0.5 * kDeg) * Vec3::UnitX()).normalized()}, 0.002);
      const double k_move = rotational_kde_energy(sub, {truth.point + Vec3(0.001, 0, 0), Vec3::UnitZ()}, 0.002);
      EXPECT_LT(k_true, k_tilt) << name;
      EXPECT_LT(k_true, k_move) << name;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Axis accuracy on the paper's protocol (30 % cut, ~1 mm noise, holes alternately off/on).
TEST(FitRotational, AxisAccuracyOnThirtyPercentCuts) {
  std::vector<double> all_ms;
  for (const std::string name : {"soda_can", "soup_can", "creamer_bottle", "jam_jar"}) {
    const Mesh mesh = io::build_procedural_mesh(household(name));
    const double H = height_of(mesh);
    std::vector<double> ang, off;
    int attempts = 0;
    for (int trial = 0; ang.size() < 10 && trial < 40; ++trial) {
      ++attempts;
      RandomStream cut_rng = stream(name, trial, "cut");
      const CutCloud cc = cut_cloud(mesh, trial % 2 == 1, cut_rng);
      if (arc_seen_deg(cc.cloud.points, H) < 120.0) continue;
      RandomStream rng = stream(name, trial, "ransac");
      const RotationalFit fit = fit_rotational(cc.cloud, {}, rng);
      ASSERT_TRUE(fit.found) << name << " trial " << trial << ": " << fit.reason;
      ang.push_back(angle_deg(fit.axis, {Vec3::Zero(), Vec3::UnitZ()}));
      off.push_back(offset_at(fit.axis, H / 2) * 1000.0);
      all_ms.push_back(fit.total_ms());
      std::printf("  %s trial %d: %zu pts, arc %.0f°, axis %.2f° %.2f mm (initial %.2f° %.2f mm), "
                  "E %.4g -> %.4g, %d evals, %.1f ms\n",
                  name.c_str(), trial, cc.cloud.size(), arc_seen_deg(cc.cloud.points, H), ang.back(), off.back(),
                  angle_deg(fit.initial_axis, {Vec3::Zero(), Vec3::UnitZ()}), offset_at(fit.initial_axis, H / 2) * 1000,
                  fit.initial_energy, fit.energy, fit.evaluations, fit.total_ms());
    }
    ASSERT_GE(ang.size(), 10u) << name << ": too few views see 120° of arc in " << attempts << " cuts";
    const double am = quantile(ang, 0.5), a90 = quantile(ang, 0.9), om = quantile(off, 0.5), o90 = quantile(off, 0.9);
    std::printf("%s: %zu views (of %d cuts): axis angle median %.2f° p90 %.2f°, offset median %.2f mm p90 %.2f mm\n",
                name.c_str(), ang.size(), attempts, am, a90, om, o90);
    EXPECT_LE(am, 2.0) << name;
    EXPECT_LE(a90, 5.0) << name;
    EXPECT_LE(om, 2.0) << name;
  }
  std::printf("analysis time (hypotheses + axis + refine + revolve): median %.1f ms, p90 %.1f ms\n",
              quantile(all_ms, 0.5), quantile(all_ms, 0.9));
}

// The apple (a spheroid, nearly a sphere) has no well-defined axis direction from a patch; every
// normal line passes near its centre, so the axis must pass near the centre.
TEST(FitRotational, SpheroidAxisPassesThroughTheCentre) {
  const Mesh mesh = io::build_procedural_mesh(household("apple"));
  const Vec3 centre = bounding_box(mesh.vertices).center();
  std::vector<double> dist;
  for (int trial = 0; trial < 10; ++trial) {
    RandomStream cut_rng = stream("apple", trial, "cut");
    const CutCloud cc = cut_cloud(mesh, trial % 2 == 1, cut_rng);
    RandomStream rng = stream("apple", trial, "ransac");
    const RotationalFit fit = fit_rotational(cc.cloud, {}, rng);
    ASSERT_TRUE(fit.found) << fit.reason;
    dist.push_back(fit.axis.distance(centre) * 1000.0);
  }
  std::printf("apple: axis distance to centre median %.2f mm, max %.2f mm\n", quantile(dist, 0.5),
              quantile(dist, 1.0));
  EXPECT_LE(quantile(dist, 0.5), 2.0);
  EXPECT_LE(quantile(dist, 0.9), 3.0);
}

// ---------------------------------------------------------------------------------------------
// The completed (revolved) cloud of a can lies on the true mesh within ~2 mm on average.
TEST(FitRotational, CompletedCanLiesOnTheTrueMesh) {
  for (const std::string name : {"soda_can", "soup_can"}) {
    const Mesh mesh = io::build_procedural_mesh(household(name));
    const eval::MeshDistance md(mesh);
    for (int trial = 0; trial < 3; ++trial) {
      RandomStream cut_rng = stream(name, 100 + trial, "cut");
      const CutCloud cc = cut_cloud(mesh, true, cut_rng);
      RandomStream rng = stream(name, 100 + trial, "ransac");
      const RotationalFit fit = fit_rotational(cc.cloud, {}, rng);
      ASSERT_TRUE(fit.found) << fit.reason;
      ASSERT_TRUE(fit.completed.has_normals());
      const eval::DistanceStats s = eval::distance_stats(md.distances(fit.completed.points));
      const eval::DistanceStats s_obs = eval::distance_stats(md.distances(cc.cloud.points));
      std::printf("%s trial %d: completed %zu pts, distance to mesh mean %.2f mm median %.2f p95 %.2f "
                  "(observed points: mean %.2f mm); arc %.0f°\n",
                  name.c_str(), trial, fit.completed.size(), s.mean * 1000, s.median * 1000, s.p95 * 1000,
                  s_obs.mean * 1000, arc_seen_deg(cc.cloud.points, height_of(mesh)));
      EXPECT_LE(s.mean, 0.002) << name << " trial " << trial;
      // The completion covers the whole circumference: points on every side of the axis.
      EXPECT_GT(arc_seen_deg(fit.completed.points, height_of(mesh)), 350.0);
      // Revolved normals point outward like the input's: away from the axis on the side wall.
      int outward = 0, side = 0;
      for (std::size_t i = 0; i < fit.completed.size(); ++i) {
        const Vec3& p = fit.completed.points[i];
        if (p.z() < 0.02 || p.z() > height_of(mesh) - 0.02) continue;
        ++side;
        outward += fit.completed.normals[i].dot(Vec3(p.x(), p.y(), 0)) > 0;
      }
      EXPECT_GT(outward, 0.95 * side);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Profiles: a solid can closes along the axis; a roll and a mug seen from above keep their inner
// walls. Exact samples, "visible" = facing the viewpoint (back faces culled; no occlusion test),
// normals oriented toward the viewpoint as the sensor's would be.
TEST(FitRotational, ProfileKeepsInnerWallsWhereSeen) {
  struct Case { std::string name; Vec3 view; bool hollow; };
  for (const Case& c : {Case{"soup_can", Vec3(0.6, 0.0, 0.5), false},
                        Case{"toilet_paper_roll", Vec3(0.35, 0.0, 0.8), true},
                        Case{"mug_body", Vec3(0.3, 0.0, 0.8), true}}) {
    const Mesh mesh = io::build_procedural_mesh(household(c.name));
    RandomStream srng = stream(c.name, 0, "samples");
    const Cloud all = eval::sample_surface(mesh, 20000, srng);
    Cloud seen;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all.normals[i].dot(c.view - all.points[i]) > 0) {
        seen.points.push_back(all.points[i]);
        seen.normals.push_back(all.normals[i]);
      }
    RandomStream rng = stream(c.name, 0, "ransac");
    const RotationalFit fit = fit_rotational(seen, {}, rng);
    ASSERT_TRUE(fit.found) << c.name << ": " << fit.reason;
    std::printf("%s: %zu pts, axis %.2f°, hollow %d, profile %zu vertices\n", c.name.c_str(), seen.size(),
                angle_deg(fit.axis, {Vec3::Zero(), Vec3::UnitZ()}), fit.hollow, fit.profile.size());
    std::printf("  axis offset at mid-height %.2f mm\n", offset_at(fit.axis, height_of(mesh) / 2) * 1000);
    EXPECT_EQ(fit.hollow, c.hollow) << c.name;
    ASSERT_GE(fit.profile.size(), 4u);
    // The closed curve encloses the true profile's area (ccw, positive) within 15 %.
    const double area = polygon_area(fit.profile), true_area = polygon_area(household(c.name).truth.profile);
    std::printf("  profile area %.2f cm², true %.2f cm²\n", area * 1e4, true_area * 1e4);
    EXPECT_NEAR(area, true_area, 0.15 * true_area) << c.name;
  }
}

// ---------------------------------------------------------------------------------------------
// A known table: a can and a roll seen only above half their height continue down to the table.
// Without the table the profile ends where the points end; with it, the profile's area and the
// completed cloud's reach match the whole object.
TEST(FitRotational, WallsContinueDownToAKnownTable) {
  for (const std::string name : {"soup_can", "toilet_paper_roll"}) {
    const Mesh mesh = io::build_procedural_mesh(household(name));
    const double H = height_of(mesh);
    RandomStream srng = stream(name, 0, "samples");
    const Cloud all = eval::sample_surface(mesh, 20000, srng);
    const Vec3 view(0.3, 0.0, 0.8);
    Cloud seen;  // facing the viewpoint and above half the height
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all.points[i].z() > 0.5 * H && all.normals[i].dot(view - all.points[i]) > 0) {
        seen.points.push_back(all.points[i]);
        seen.normals.push_back(all.normals[i]);
      }
    RotationalOptions with_table;
    with_table.table = Plane{Vec3::UnitZ(), 0.0};
    RandomStream r1 = stream(name, 0, "ransac"), r2 = stream(name, 0, "ransac");
    const RotationalFit plain = fit_rotational(seen, {}, r1);
    const RotationalFit tabled = fit_rotational(seen, with_table, r2);
    ASSERT_TRUE(plain.found && tabled.found) << name;
    const double true_area = polygon_area(household(name).truth.profile);
    std::printf("%s: profile area without table %.2f cm², with %.2f cm², true %.2f cm²\n", name.c_str(),
                polygon_area(plain.profile) * 1e4, polygon_area(tabled.profile) * 1e4, true_area * 1e4);
    EXPECT_LT(polygon_area(plain.profile), 0.6 * true_area) << name;
    EXPECT_NEAR(polygon_area(tabled.profile), true_area, 0.1 * true_area) << name;
    EXPECT_EQ(tabled.hollow, household(name).truth.hollow) << name;
    // The completed cloud reaches the table and covers the lower half.
    double z_min = 1.0;
    for (const Vec3& p : tabled.completed.points) z_min = std::min(z_min, p.z());
    EXPECT_NEAR(z_min, 0.0, 0.003) << name;
    const eval::MeshDistance md(mesh);
    const eval::DistanceStats s = eval::distance_stats(md.distances(tabled.completed.points));
    EXPECT_LE(s.mean, 0.002) << name;
  }
}

// The same in a camera-like frame, where up is -y (a capture's frame): the bins still start at
// the table, so the walls continue down to it (the axis was oriented to +z before, which put the
// table at the top end of the bins and left the lower half out).
TEST(FitRotational, WallsContinueDownToATableInAnyFrame) {
  const Mesh mesh = io::build_procedural_mesh(household("soup_can"));
  const double H = height_of(mesh);
  RandomStream srng = stream("soup_can", 0, "samples");
  const Cloud all = eval::sample_surface(mesh, 20000, srng);
  Pose camera_T_world = Pose::Identity();
  camera_T_world.linear() = Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()).toRotationMatrix();  // +z -> -y
  camera_T_world.translation() = Vec3(0.05, 0.2, 1.0);
  const Vec3 view(0.3, 0.0, 0.8);
  Cloud seen;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all.points[i].z() > 0.5 * H && all.normals[i].dot(view - all.points[i]) > 0) {
      seen.points.push_back(camera_T_world * all.points[i]);
      seen.normals.push_back(camera_T_world.linear() * all.normals[i]);
    }
  const Vec3 up = camera_T_world.linear() * Vec3::UnitZ();
  RotationalOptions o;
  o.table = Plane{up, -up.dot(camera_T_world.translation())};
  RandomStream rng = stream("soup_can", 0, "ransac");
  const RotationalFit fit = fit_rotational(seen, o, rng);
  ASSERT_TRUE(fit.found) << fit.reason;
  double lowest = 1.0;
  for (const Vec3& p : fit.completed.points) lowest = std::min(lowest, o.table->signed_distance(p));
  EXPECT_NEAR(lowest, 0.0, 0.003);
  const double true_area = polygon_area(household("soup_can").truth.profile);
  EXPECT_NEAR(polygon_area(fit.profile), true_area, 0.1 * true_area);
}

// A bowl seen from straight above shows only its inside (the outer wall faces down and away) and
// the segmenter's 10 mm above the table are gone: no outward-facing point at any height. The
// outside is taken at the inside seen (the thinnest wall the view allows), a solid continued to
// the table, instead of no profile at all.
TEST(FitRotational, ABowlSeenOnlyFromInsideIsCompletedDownToTheTable) {
  const Mesh mesh = io::build_procedural_mesh(household("bowl"));
  RandomStream srng = stream("bowl", 0, "samples");
  const Cloud all = eval::sample_surface(mesh, 20000, srng);
  const Vec3 view(0.0, 0.0, 0.9);
  Cloud seen;
  double r_max = 0.0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Vec3& p = all.points[i];
    r_max = std::max(r_max, Vec2(p.x(), p.y()).norm());
    const Vec3 radial(p.x(), p.y(), 0.0);
    const bool outward = all.normals[i].dot(radial) > 0.3 * radial.norm();
    if (p.z() > 0.01 && !outward && all.normals[i].dot(view - p) > 0) {
      seen.points.push_back(p);
      seen.normals.push_back(all.normals[i]);
    }
  }
  ASSERT_GT(seen.size(), 1000u);
  RotationalOptions o;
  o.table = Plane{Vec3::UnitZ(), 0.0};
  RandomStream rng = stream("bowl", 0, "ransac");
  const RotationalFit fit = fit_rotational(seen, o, rng);
  ASSERT_TRUE(fit.found) << fit.reason;
  ASSERT_GE(fit.profile.size(), 3u);
  EXPECT_FALSE(fit.hollow);
  double z_min = 1.0, r_fit = 0.0;
  for (const Vec3& p : fit.completed.points) {
    z_min = std::min(z_min, p.z());
    r_fit = std::max(r_fit, (p - fit.axis.point - (p - fit.axis.point).dot(fit.axis.direction) * fit.axis.direction).norm());
  }
  EXPECT_NEAR(z_min, 0.0, 0.003);
  // Its radius is the rim's inside: the true outer radius less a wall, within a few millimetres.
  std::printf("bowl seen from inside: radius %.1f mm, true outer %.1f mm\n", r_fit * 1e3, r_max * 1e3);
  EXPECT_LE(r_fit, r_max + 0.002);
  EXPECT_GE(r_fit, r_max - 0.010);
}

// A roll whose inner wall is seen from 2.5 mm higher up than its outer wall (a through hole within
// the 4 mm tolerance): both walls continue down to the table and every profile vertex is finite
// (the inner bins between the two lowest observed heights were left undefined before).
TEST(FitRotational, InnerWallContinuesFromItsOwnLowestBin) {
  const Mesh mesh = io::build_procedural_mesh(household("toilet_paper_roll"));
  const double H = height_of(mesh);
  RandomStream srng = stream("toilet_paper_roll", 1, "samples");
  const Cloud all = eval::sample_surface(mesh, 20000, srng);
  const Vec3 view(0.3, 0.0, 0.8);
  Cloud seen;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Vec3& p = all.points[i];
    const bool inner = all.normals[i].dot(Vec3(p.x(), p.y(), 0)) < 0;
    if (p.z() > 0.5 * H + (inner ? 0.0025 : 0.0) && all.normals[i].dot(view - p) > 0) {
      seen.points.push_back(p);
      seen.normals.push_back(all.normals[i]);
    }
  }
  RotationalOptions o;
  o.table = Plane{Vec3::UnitZ(), 0.0};
  RandomStream rng = stream("toilet_paper_roll", 1, "ransac");
  const RotationalFit fit = fit_rotational(seen, o, rng);
  ASSERT_TRUE(fit.found) << fit.reason;
  for (const Vec2& q : fit.profile) ASSERT_TRUE(q.allFinite()) << "profile vertex " << q.transpose();
  const double true_area = polygon_area(household("toilet_paper_roll").truth.profile);
  std::printf("roll, inner wall seen from 2.5 mm higher: profile area %.2f cm², true %.2f cm²\n",
              polygon_area(fit.profile) * 1e4, true_area * 1e4);
  EXPECT_TRUE(fit.hollow);
  EXPECT_NEAR(polygon_area(fit.profile), true_area, 0.1 * true_area);
}

// ---------------------------------------------------------------------------------------------
// The axis point for a known direction: exact samples of half a cylinder whose axis is vertical
// at (12, -7) mm give that point (every normal line passes through it); a single flat face gives
// none (its normal lines are parallel: the point is undetermined along the face).
TEST(AxisPointForDirection, FindsTheCylinderAxisAndRefusesAFlatFace) {
  Cloud half;
  const Vec2 c(0.012, -0.007);
  for (int i = 0; i < 400; ++i) {
    const double a = kPi * i / 400.0, z = 0.1 * ((i * 37) % 400) / 400.0;
    const Vec3 radial(std::cos(a), std::sin(a), 0.0);
    half.points.push_back(Vec3(c.x(), c.y(), 0) + 0.033 * radial + Vec3(0, 0, z));
    half.normals.push_back(radial);
  }
  const std::optional<Vec3> p = axis_point_for_direction(half, Vec3::UnitZ());
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), c.x(), 1e-9);
  EXPECT_NEAR(p->y(), c.y(), 1e-9);
  EXPECT_NEAR(p->z(), 0.0, 1e-12);  // in the plane through the origin perpendicular to the direction

  Cloud face;
  for (int i = 0; i < 100; ++i) {
    face.points.push_back(Vec3(0.001 * i, 0.02, 0.001 * (i % 10)));
    face.normals.push_back(Vec3::UnitY());
  }
  EXPECT_FALSE(axis_point_for_direction(face, Vec3::UnitZ()).has_value());
}

/// Mean completeness (m) of a fit's completed cloud against `mesh`.
double completeness_of(const RotationalFit& fit, const Mesh& mesh, RandomStream& rng) {
  eval::SurfaceMetricsOptions eo;
  eo.ground_truth_samples = 5000;
  return eval::compare_to_mesh(fit.completed.points, mesh, rng, eo).completeness.mean;
}

// A near-sphere (the apple: 75 × 72 mm) is explained by every axis through its centre, and the
// density energy prefers the one through the middle of the patch (the patch revolves onto a
// short arc): revolving a side view about it rebuilds only a band. A wide shallow bowl's normals
// leave the RANSAC direction loose as well. With the table known, the table-normal start is
// refined too and kept unless the other axis explains more normals by the margin, so the
// completion covers the whole object. Cuts with the accuracy configs' k = 120 normals.
TEST(FitRotational, TableStartCompletesNearSpheresAndShallowBowls) {
  for (const std::string name : {"apple", "bowl"}) {
    const Mesh mesh = io::build_procedural_mesh(household(name));
    std::vector<double> with, without;
    int upright = 0;
    for (int trial = 0; trial < 8; ++trial) {
      RandomStream cut_rng = stream(name, 300 + trial, "cut");
      const CutCloud cc = cut_cloud(mesh, trial % 2 == 1, cut_rng, 120);
      RotationalOptions on, off;
      on.table = off.table = Plane{Vec3::UnitZ(), 0.0};
      off.table_start = false;
      RandomStream r1 = stream(name, 300 + trial, "ransac"), r2 = stream(name, 300 + trial, "ransac");
      const RotationalFit a = fit_rotational(cc.cloud, on, r1), b = fit_rotational(cc.cloud, off, r2);
      ASSERT_TRUE(a.found && b.found) << name << " trial " << trial;
      RandomStream e1 = stream(name, trial, "eval"), e2 = stream(name, trial, "eval");
      with.push_back(completeness_of(a, mesh, e1) * 1e3);
      without.push_back(completeness_of(b, mesh, e2) * 1e3);
      upright += a.start == "table";
      std::printf("  %s trial %d: start %s (explained %.3f upright vs %.3f), axis %.1f° -> completeness %.2f mm; "
                  "without the table start %.1f°, %.2f mm\n",
                  name.c_str(), trial, a.start.c_str(), a.table_start_explained, a.ransac_start_explained,
                  angle_deg(a.axis, {Vec3::Zero(), Vec3::UnitZ()}), with.back(),
                  angle_deg(b.axis, {Vec3::Zero(), Vec3::UnitZ()}), without.back());
    }
    std::printf("%s: completeness median %.2f mm with the table start, %.2f mm without; upright kept %d/8\n",
                name.c_str(), quantile(with, 0.5), quantile(without, 0.5), upright);
    EXPECT_LE(quantile(with, 0.5), 3.0) << name;
    EXPECT_LE(quantile(with, 0.5), quantile(without, 0.5)) << name;
  }
}

// The table start must not stand a lying can up: a soda can on its side (axis along x, resting on
// the table) keeps the RANSAC axis, whose normals the upright one cannot explain.
TEST(FitRotational, LyingCanKeepsItsHorizontalAxis) {
  const Mesh upright = io::build_procedural_mesh(household("soda_can"));
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix();  // z -> x
  T.translation() = Vec3(-0.06, 0.0, 0.033);                                   // resting on z = 0
  const Mesh lying = transformed(upright, T);
  int kept = 0, n = 0;
  for (int trial = 0; trial < 6; ++trial) {
    RandomStream cut_rng = stream("lying_can", trial, "cut");
    const CutCloud cc = cut_cloud(lying, false, cut_rng, 120);
    RotationalOptions o;
    o.table = Plane{Vec3::UnitZ(), 0.0};
    RandomStream rng = stream("lying_can", trial, "ransac");
    const RotationalFit fit = fit_rotational(cc.cloud, o, rng);
    ASSERT_TRUE(fit.found) << fit.reason;
    const double ang = angle_deg(fit.axis, {Vec3::Zero(), Vec3::UnitX()});
    std::printf("  lying can trial %d: start %s (explained %.3f upright vs %.3f), axis %.2f° from x\n", trial,
                fit.start.c_str(), fit.table_start_explained, fit.ransac_start_explained, ang);
    ++n;
    kept += fit.start == "ransac";
    EXPECT_LE(ang, 5.0) << "trial " << trial;
  }
  EXPECT_EQ(kept, n);
}

// ---------------------------------------------------------------------------------------------
TEST(FitRotational, SameStreamKeySameResult) {
  const Mesh mesh = io::build_procedural_mesh(household("jam_jar"));
  RandomStream cut_rng = stream("jam_jar", 7, "cut");
  const CutCloud cc = cut_cloud(mesh, true, cut_rng);
  RandomStream a = stream("jam_jar", 7, "ransac"), b = stream("jam_jar", 7, "ransac");
  const RotationalFit fa = fit_rotational(cc.cloud, {}, a), fb = fit_rotational(cc.cloud, {}, b);
  ASSERT_TRUE(fa.found);
  EXPECT_EQ(fa.axis.point, fb.axis.point);
  EXPECT_EQ(fa.axis.direction, fb.axis.direction);
  EXPECT_EQ(fa.energy, fb.energy);
  EXPECT_EQ(fa.evaluations, fb.evaluations);
  EXPECT_EQ(fa.profile, fb.profile);
  EXPECT_EQ(fa.completed.points, fb.completed.points);
  RandomStream c = stream("jam_jar", 8, "ransac");
  const RotationalFit fc = fit_rotational(cc.cloud, {}, c);
  EXPECT_NE(fa.axis.direction, fc.axis.direction);  // another stream, other draws
}

// The slow reference objective (exact kernel density) finds the same axis as the grid.
TEST(FitRotational, KernelDensityReferenceAgreesWithTheGrid) {
  const Mesh mesh = io::build_procedural_mesh(household("soup_can"));
  const double H = height_of(mesh);
  RandomStream cut_rng = stream("soup_can", 3, "cut");
  const CutCloud cc = cut_cloud(mesh, false, cut_rng);
  RotationalOptions kde;
  kde.energy = RotationalEnergy::kKde;
  RandomStream a = stream("soup_can", 3, "ransac"), b = stream("soup_can", 3, "ransac");
  const RotationalFit fg = fit_rotational(cc.cloud, {}, a), fk = fit_rotational(cc.cloud, kde, b);
  ASSERT_TRUE(fg.found && fk.found);
  const Line z{Vec3::Zero(), Vec3::UnitZ()};
  std::printf("grid: %.2f° %.2f mm in %.1f ms; kde: %.2f° %.2f mm in %.1f ms\n", angle_deg(fg.axis, z),
              offset_at(fg.axis, H / 2) * 1000, fg.refine_ms, angle_deg(fk.axis, z), offset_at(fk.axis, H / 2) * 1000,
              fk.refine_ms);
  EXPECT_LE(angle_deg(fk.axis, z), 1.0);
  EXPECT_LE(offset_at(fk.axis, H / 2), 0.001);
  EXPECT_LE(angle_deg(fg.axis, fk.axis), 1.0);
}

TEST(FitRotational, ReportsWhyNothingWasFound) {
  RandomStream rng = stream("none", 0, "ransac");
  Cloud few;
  for (int i = 0; i < 5; ++i) { few.points.push_back(Vec3(i, 0, 0)); few.normals.push_back(Vec3::UnitZ()); }
  RotationalFit f = fit_rotational(few, {}, rng);
  EXPECT_FALSE(f.found);
  EXPECT_NE(f.reason.find("too few points"), std::string::npos);
  Cloud no_normals;
  for (int i = 0; i < 100; ++i) no_normals.points.push_back(Vec3(0.001 * i, 0, 0));
  f = fit_rotational(no_normals, {}, rng);
  EXPECT_FALSE(f.found);
  EXPECT_NE(f.reason.find("normals"), std::string::npos);
  Cloud plane;  // parallel normals: no hypotheses
  for (int i = 0; i < 400; ++i) { plane.points.push_back(Vec3(0.001 * (i % 20), 0.001 * (i / 20), 0)); plane.normals.push_back(Vec3::UnitZ()); }
  f = fit_rotational(plane, {}, rng);
  EXPECT_FALSE(f.found);
  EXPECT_NE(f.reason.find("hypotheses"), std::string::npos);
  RotationalOptions bad;
  bad.energy = RotationalEnergy(7);
  EXPECT_THROW(fit_rotational(plane, bad, rng), std::invalid_argument);
}

// The Fig. 4 figure's inputs: the trace holds the best axis after every evaluation, and the
// density grid conserves mass (bilinear weights of each point sum to 1 inside the grid), with all
// of it in one column at the true axis of a cylinder wall (every point at the same radius).
TEST(RotationalDensity, TraceFollowsEvaluationsAndGridConservesPoints) {
  const Mesh can = make_revolved_profile({{0, 0}, {0.033, 0}, {0.033, 0.12}, {0, 0.12}}, 96);
  RandomStream rng(StreamKey{3, "test", "can", "-", 0, "samples"});
  const Cloud all = eval::sample_surface(can, 6000, rng);
  Cloud wall;  // the side wall seen from +x
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all.normals[i].x() > 0.3 && std::abs(all.normals[i].z()) < 1e-6) {
      wall.points.push_back(all.points[i]);
      wall.normals.push_back(all.normals[i]);
    }
  RotationalOptions o;
  o.record_trace = true;
  RandomStream fit_rng(StreamKey{3, "test", "can", "-", 0, "fit"});
  const RotationalFit fit = fit_rotational(wall, o, fit_rng);
  ASSERT_TRUE(fit.found) << fit.reason;
  EXPECT_EQ(int(fit.trace.size()), fit.evaluations);
  const Line truth{Vec3::Zero(), Vec3::UnitZ()};
  const EnergyGrid grid = make_energy_grid(wall.points, truth, 30);
  const Image<float> d = rotational_density(wall.points, truth, grid);
  double total = 0;
  std::vector<double> column(std::size_t(d.width), 0.0);
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u) total += d.at(u, v), column[std::size_t(u)] += d.at(u, v);
  EXPECT_NEAR(total, double(wall.size()), 1e-3 * double(wall.size()));  // a few points at the h edges
  // Radius 33 mm falls between two columns at most: they hold all the mass.
  std::sort(column.begin(), column.end(), std::greater<>());
  EXPECT_NEAR(column[0] + column[1], total, 1e-6 * total);
}

// =============================================================================================
// The steps of fit_rotational (rotational_steps.hpp), each on inputs whose answer is known.
namespace {

/// Exact samples of the side wall of a vertical cylinder: axis through (c, 0), `radius`, heights
/// [0, height), the arc [0, arc) about +x; normals radial (outward).
Cloud cylinder_wall(const Vec2& c, double radius, double height, double arc, int count) {
  Cloud out;
  for (int i = 0; i < count; ++i) {
    const double a = arc * i / count, z = height * ((i * 37) % count) / count;
    const Vec3 radial(std::cos(a), std::sin(a), 0.0);
    out.points.push_back(Vec3(c.x(), c.y(), 0) + radius * radial + Vec3(0, 0, z));
    out.normals.push_back(radial);
  }
  return out;
}

/// (r, h) samples of a wall at radius r over [h_lo, h_hi) every `step`, radial normal component nr.
std::vector<detail::RhSample> wall_samples(double r, double h_lo, double h_hi, double step, double nr) {
  std::vector<detail::RhSample> out;
  for (double h = h_lo + 0.5 * step; h < h_hi; h += step) out.push_back({r, h, nr, 0.0});
  return out;
}

}  // namespace

// Step 1. Two normal lines that pass 0.5 apart meet at the midpoint of their common
// perpendicular; near-parallel lines, lines meeting too far away and long segments give nothing.
TEST(RotationalSteps, NormalLinesMeetAtTheMidpointOfTheirShortestSegment) {
  const double cos_min = std::cos(10 * kDeg), cos_max = std::cos(170 * kDeg);
  const std::optional<Vec3> q = detail::normal_line_intersection(Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 2, 0.5),
                                                                 Vec3(0, -1, 0), cos_min, cos_max, 10.0, 1.0);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR((*q - Vec3(0, 0, 0.25)).norm(), 0.0, 1e-15);
  EXPECT_FALSE(detail::normal_line_intersection(Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 2, 0.5), Vec3(0, -1, 0),
                                                cos_min, cos_max, 10.0, 0.1));  // segment 0.5 > 0.1
  EXPECT_FALSE(detail::normal_line_intersection(Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 2, 0.5), Vec3(0, -1, 0),
                                                cos_min, cos_max, 1.5, 1.0));  // 2 along the second line
  EXPECT_FALSE(detail::normal_line_intersection(Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0),
                                                cos_min, cos_max, 10.0, 1.0));  // parallel
  EXPECT_FALSE(detail::normal_line_intersection(Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(-1, 0, 0), Vec3(1, 0, 0),
                                                cos_min, cos_max, 10.0, 1.0));  // anti-parallel
}

// Step 1 on a cylinder: every normal line crosses the axis horizontally, so every kept
// intersection lies on the axis.
TEST(RotationalSteps, HypothesesOfACylinderLieOnItsAxis) {
  const Cloud wall = cylinder_wall(Vec2(0.012, -0.007), 0.033, 0.1, kPi, 400);
  RotationalOptions o;
  o.pairs = 300;
  RandomStream rng = stream("cylinder", 0, "hypotheses");
  const std::vector<Vec3> hyp = detail::axis_hypotheses(wall, o, rng);
  EXPECT_GT(hyp.size(), 100u);
  EXPECT_LE(hyp.size(), 300u);
  const Line axis{Vec3(0.012, -0.007, 0), Vec3::UnitZ()};
  for (const Vec3& q : hyp) ASSERT_LT(axis.distance(q), 1e-9) << q.transpose();
}

// Step 2. RANSAC finds the line among 30 % outliers, every on-line point its inlier; a blob that
// no draw can span gets its principal direction through its first point.
TEST(RotationalSteps, RansacLineFindsTheLineAmongOutliers) {
  const Vec3 d = Vec3(1, 2, 3).normalized(), a(0.01, -0.02, 0.3);
  std::vector<Vec3> pts;
  for (int i = 0; i < 100; ++i) pts.push_back(a + (0.001 * i - 0.05) * d);
  RandomStream noise = stream("line", 0, "outliers");
  for (int i = 0; i < 30; ++i) pts.push_back(a + 0.05 * Vec3(noise.uniform(-1, 1), noise.uniform(-1, 1), noise.uniform(-1, 1)));
  RandomStream rng = stream("line", 0, "ransac");
  const Line l = detail::ransac_line(pts, 200, 0.001, rng);
  EXPECT_GT(std::abs(l.direction.dot(d)), 1.0 - 1e-9);
  const Line truth{a, d};
  EXPECT_LT(truth.distance(l.point), 1e-9);
  EXPECT_GE(detail::line_inliers(pts, l, 0.001).size(), 100u);
  EXPECT_LT(detail::line_inliers(pts, l, 0.001).size(), 110u);

  std::vector<Vec3> blob;
  for (int i = 0; i < 50; ++i) blob.push_back(Vec3(1e-4 * (i % 5), 2e-4 * (i % 3), 0.5));
  RandomStream rb = stream("blob", 0, "ransac");
  const Line lb = detail::ransac_line(blob, 50, 0.005, rb);
  EXPECT_EQ(lb.point, blob[0]);
  EXPECT_EQ(lb.direction, detail::pca_line(blob).direction);
}

// Step 2 on a cylinder's hypotheses: the least-squares line is the axis, its point the foot of
// the centroid; asking for more support than there are hypotheses reports the inliers found.
TEST(RotationalSteps, InitialAxisOfACylinderIsItsAxisAtTheCentroid) {
  const Cloud wall = cylinder_wall(Vec2(0.012, -0.007), 0.033, 0.1, kPi, 400);
  RandomStream rng = stream("cylinder", 0, "hypotheses");
  const std::vector<Vec3> hyp = detail::axis_hypotheses(wall, RotationalOptions{}, rng);
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : wall.points) centroid += p / double(wall.size());
  RandomStream r2 = stream("cylinder", 0, "ransac");
  const detail::InitialAxis init = detail::initial_axis(hyp, RotationalOptions{}, 20, centroid, r2);
  ASSERT_TRUE(init.found);
  EXPECT_EQ(init.inliers, hyp.size());
  EXPECT_GT(init.axis.direction.z(), 1.0 - 1e-12);
  EXPECT_NEAR(init.axis.point.x(), 0.012, 1e-9);
  EXPECT_NEAR(init.axis.point.y(), -0.007, 1e-9);
  EXPECT_NEAR(init.axis.point.z(), centroid.z(), 1e-9);
  RandomStream r3 = stream("cylinder", 0, "ransac");
  const detail::InitialAxis none = detail::initial_axis(hyp, RotationalOptions{}, hyp.size() + 1, centroid, r3);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.inliers, hyp.size());
}

// Step 3. From an axis 2° and 2 mm off, the hill climbing on eq. 3 returns to the true axis of a
// can seen from one side, and never to a worse energy than its start's; without evaluations it
// keeps the start.
TEST(RotationalSteps, HillClimbingOnEqThreeReturnsToTheTrueAxis) {
  const Mesh can = make_revolved_profile({{0, 0}, {0.033, 0}, {0.033, 0.12}, {0, 0.12}}, 96);
  RandomStream srng(StreamKey{3, "test", "can", "-", 0, "samples"});
  const Cloud all = eval::sample_surface(can, 6000, srng);
  std::vector<Vec3> half;
  for (const Vec3& p : all.points)
    if (p.x() > 0) half.push_back(p);
  const Line truth{Vec3(0, 0, 0.06), Vec3::UnitZ()};
  const Line start{Vec3(0.002, 0, 0.06), Vec3(std::sin(2 * kDeg), 0, std::cos(2 * kDeg))};
  RandomStream rng = stream("can", 0, "refine");
  const detail::RefinedAxis r = detail::refine_by_hill_climbing(half, start, RotationalOptions{}, rng);
  std::printf("refined from 2° 2 mm: %.3f° %.3f mm, -E %.6g -> %.6g in %d evaluations\n", angle_deg(r.axis, truth),
              offset_at(r.axis, 0.06) * 1e3, r.start_energy, r.energy, r.evaluations);
  EXPECT_EQ(r.start.point, start.point);
  EXPECT_LE(r.energy, r.start_energy);
  EXPECT_LE(angle_deg(r.axis, truth), 0.5);
  EXPECT_LE(offset_at(r.axis, 0.06), 0.0005);
  EXPECT_LE(r.evaluations, RotationalOptions{}.hill_climbing.max_evaluations);
  RotationalOptions none;
  none.hill_climbing.max_evaluations = 0;
  RandomStream r2 = stream("can", 0, "refine");
  const detail::RefinedAxis kept = detail::refine_by_hill_climbing(half, start, none, r2);
  EXPECT_EQ(kept.axis.point, start.point);
  EXPECT_EQ(kept.axis.direction, start.direction);
  EXPECT_EQ(kept.energy, kept.start_energy);
  EXPECT_EQ(kept.evaluations, 0);
}

// Step 3's second start and arbiter: the table normal through the cylinder's axis point; on an
// upright cylinder the upright axis explains every normal and wins, on a lying one (axis x) the
// RANSAC axis does.
TEST(RotationalSteps, TableStartAndTheArbiterByExplainedNormals) {
  const Cloud wall = cylinder_wall(Vec2(0.012, -0.007), 0.033, 0.1, kPi, 400);
  const Vec3 centroid(0.02, 0.0, 0.05);
  const std::optional<Line> start = detail::table_normal_start(wall, Vec3::UnitZ(), centroid);
  ASSERT_TRUE(start.has_value());
  EXPECT_EQ(start->direction, Vec3::UnitZ());
  EXPECT_NEAR((start->point - Vec3(0.012, -0.007, 0.05)).norm(), 0.0, 1e-9);

  const Line upright{Vec3(0.012, -0.007, 0.05), Vec3::UnitZ()};
  const Line tilted{upright.point, Vec3(std::sin(20 * kDeg), 0, std::cos(20 * kDeg))};
  const RotationalOptions o;
  const detail::StartVerdict v = detail::arbitrate_starts(wall, tilted, upright, o);
  EXPECT_NEAR(v.table_explained, 1.0, 1e-12);
  EXPECT_LT(v.ransac_explained, v.table_explained - o.table_start_margin);
  EXPECT_TRUE(v.table_wins);
  Cloud lying;  // the same wall turned onto its side: axis along x
  const Eigen::Matrix3d R = Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix();
  for (std::size_t i = 0; i < wall.size(); ++i) {
    lying.points.push_back(R * wall.points[i]);
    lying.normals.push_back(R * wall.normals[i]);
  }
  const Line lying_axis{R * upright.point, R * upright.direction};
  const detail::StartVerdict w = detail::arbitrate_starts(lying, lying_axis, Line{R * upright.point, Vec3::UnitZ()}, o);
  EXPECT_NEAR(w.ransac_explained, 1.0, 1e-12);
  EXPECT_FALSE(w.table_wins);
}

// The reported axis points away from a table in any frame (here up = −y) and passes through the
// foot of the centroid; without a table it is oriented to +z, +x, +y.
TEST(RotationalSteps, ReportedAxisPointsAwayFromTheTable) {
  const Line refined{Vec3(0.1, 0.0, 0.2), Vec3(0, 2, 0)};
  const Vec3 centroid(0.3, 0.5, 0.1);
  const Line plain = detail::reported_axis(refined, std::nullopt, centroid);
  EXPECT_EQ(plain.direction, Vec3::UnitY());
  EXPECT_EQ(plain.point, Vec3(0.1, 0.5, 0.2));
  const Line tabled = detail::reported_axis(refined, Plane{-Vec3::UnitY(), 0.0}, centroid);
  EXPECT_EQ(tabled.direction, -Vec3::UnitY());
  EXPECT_EQ(tabled.point, Vec3(0.1, 0.5, 0.2));
  EXPECT_EQ(detail::oriented(Vec3(0, 0, -3)), Vec3::UnitZ());
  EXPECT_EQ(detail::oriented(Vec3(-1, 0, 0)), Vec3::UnitX());
}

// Step 4's pieces on a mug-like profile: a 40 mm outer wall over 100 mm, a 36 mm inner wall from
// 10 mm up (a 10 mm base). The bins give both radii, the gaps close, the inner wall is kept, and
// the curve (closed along the axis at the bottom, open at the top) has the area of the outer
// rectangle less the inner one between the bin centres.
TEST(RotationalSteps, ProfileBinsAndTheClosedCurveOfAMug) {
  const double bin = 0.002;
  EXPECT_EQ(detail::hole_tolerance_bins(0.002), 2);
  EXPECT_EQ(detail::hole_tolerance_bins(0.001), 4);
  EXPECT_EQ(detail::hole_tolerance_bins(0.01), 1);
  EXPECT_DOUBLE_EQ(detail::bin_centre(0.1, 0.002, 3), 0.107);
  std::vector<double> gaps{NAN, 1.0, NAN, NAN, 4.0, NAN};
  EXPECT_EQ(detail::fill_gaps(gaps), std::make_pair(1, 4));
  EXPECT_DOUBLE_EQ(gaps[2], 2.0);
  EXPECT_DOUBLE_EQ(gaps[3], 3.0);
  EXPECT_TRUE(std::isnan(gaps[5]));
  std::vector<double> empty(3, NAN);
  EXPECT_EQ(detail::fill_gaps(empty), std::make_pair(-1, -1));

  std::vector<detail::RhSample> s = wall_samples(0.04, 0.0, 0.1, 0.0005, 1.0);
  const std::vector<detail::RhSample> inner = wall_samples(0.036, 0.01, 0.1, 0.0005, -1.0);
  s.insert(s.end(), inner.begin(), inner.end());
  const double h_hi = s.back().h;  // the highest sample
  detail::ProfileWalls w = detail::wall_radii(s, 0.0, h_hi, bin);
  ASSERT_EQ(w.r_out.size(), 50u);
  for (double r : w.r_out) EXPECT_DOUBLE_EQ(r, 0.04);
  EXPECT_TRUE(std::isnan(w.r_in[4]));
  EXPECT_DOUBLE_EQ(w.r_in[5], 0.036);
  EXPECT_EQ(w.outer_bins, 50);
  EXPECT_EQ(w.inner_bins, 45);
  detail::close_gaps(w);
  EXPECT_TRUE(w.hollow);
  EXPECT_EQ(w.o_first, 0);
  EXPECT_EQ(w.o_last, 49);
  EXPECT_EQ(w.i_first, 5);
  EXPECT_EQ(w.i_last, 49);
  const detail::ProfileCurve c = detail::closed_profile(w);
  EXPECT_TRUE(c.hollow);
  const double hb = detail::bin_centre(0, bin, 0), ht = detail::bin_centre(0, bin, 49),
               hi = detail::bin_centre(0, bin, 5);
  EXPECT_EQ(c.polygon.front(), Vec2(0.0, hb));
  EXPECT_EQ(c.polygon.back(), Vec2(0.0, hi));
  EXPECT_NEAR(polygon_area(c.polygon), 0.04 * (ht - hb) - 0.036 * (ht - hi), 1e-12);

  // Seen only from inside, the inside becomes the outside: a solid.
  detail::ProfileWalls from_inside = detail::wall_radii(inner, 0.0, h_hi, bin);
  EXPECT_EQ(from_inside.inner_bins, 0);
  EXPECT_EQ(from_inside.outer_bins, 45);
  EXPECT_DOUBLE_EQ(from_inside.r_out[5], 0.036);
}

// Step 4 with a table: a roll (60 mm outside, 20 mm inside) seen only from 50 mm up continues
// both walls down to the table at h = 0 (a through hole) with a base between them, and its curve
// is the ring's rectangle. table_height finds the table only under an upright enough axis.
TEST(RotationalSteps, WallsOfARollContinueDownToTheTable) {
  RotationalOptions o;
  o.table = Plane{Vec3::UnitZ(), 0.0};
  const Line up{Vec3(0, 0, 0.05), Vec3::UnitZ()};
  EXPECT_DOUBLE_EQ(detail::table_height(o, up, 0.01), -0.05);
  EXPECT_TRUE(std::isnan(detail::table_height(o, {up.point, -Vec3::UnitZ()}, 0.01)));  // table above
  EXPECT_TRUE(std::isnan(detail::table_height(o, {up.point, Vec3(std::sin(30 * kDeg), 0, std::cos(30 * kDeg))}, 0.01)));
  EXPECT_TRUE(std::isnan(detail::table_height(o, up, -0.049)));  // within a bin of the lowest point
  EXPECT_TRUE(std::isnan(detail::table_height(RotationalOptions{}, up, 0.01)));

  const double bin = 0.002;
  std::vector<detail::RhSample> s = wall_samples(0.06, 0.05, 0.1, 0.0005, 1.0);
  const std::vector<detail::RhSample> inner = wall_samples(0.02, 0.05, 0.1, 0.0005, -1.0);
  s.insert(s.end(), inner.begin(), inner.end());
  detail::ProfileWalls w = detail::wall_radii(s, 0.0, s.back().h, bin);
  detail::close_gaps(w);
  ASSERT_EQ(w.r_out.size(), 50u);
  ASSERT_EQ(w.o_first, 25);
  ASSERT_TRUE(w.hollow);
  const std::vector<detail::RhSample> added = detail::continue_to_table(w, 0.001);
  EXPECT_EQ(w.o_first, 0);
  EXPECT_EQ(w.i_first, 0);
  int outer = 0, inner_wall = 0, base = 0;
  for (const detail::RhSample& a : added) {
    if (a.nr == 1.0) {
      ++outer;
      EXPECT_DOUBLE_EQ(a.r, 0.06);
      EXPECT_LT(a.h, 0.05);
    }
    if (a.nr == -1.0) {
      ++inner_wall;
      EXPECT_DOUBLE_EQ(a.r, 0.02);
    }
    if (a.nh == -1.0) {
      ++base;
      EXPECT_EQ(a.h, 0.0);
      EXPECT_GT(a.r, 0.02);
      EXPECT_LT(a.r, 0.06);
    }
  }
  EXPECT_EQ(outer, 25);
  EXPECT_EQ(inner_wall, 25);
  EXPECT_EQ(base, 40);
  for (int b = 0; b < 25; ++b) EXPECT_DOUBLE_EQ(w.r_in[b], 0.02);
  const detail::ProfileCurve c = detail::closed_profile(w);
  EXPECT_TRUE(c.hollow);
  const double hb = detail::bin_centre(0, bin, 0), ht = detail::bin_centre(0, bin, 49);
  EXPECT_NEAR(polygon_area(c.polygon), (0.06 - 0.02) * (ht - hb), 1e-12);
  EXPECT_TRUE(detail::continue_to_table(w, 0.001).empty());  // already at the table

  // The whole step on a cylinder wall seen from 60 mm up, axis 50 mm above the table: the curve
  // reaches the table's bin and closes along the axis.
  Cloud wall = cylinder_wall(Vec2(0, 0), 0.033, 0.06, 2 * kPi, 2000);
  for (Vec3& p : wall.points) p.z() += 0.06;
  const detail::Profile p = detail::profile_curve(detail::rh_samples(wall, up), up, o);
  ASSERT_FALSE(p.curve.polygon.empty());
  EXPECT_FALSE(p.curve.hollow);
  EXPECT_EQ(p.curve.polygon.front(), Vec2(0.0, detail::bin_centre(-0.05, o.profile_bin, 0)));
  EXPECT_FALSE(p.continued.empty());
}

// (r, h) of a point about an axis with its normal's components; step 5 merges samples per cell
// and revolves them into copies at the same radius and height, normals unit.
TEST(RotationalSteps, RevolvedSamplesKeepTheirRadiusAndHeight) {
  Cloud c;
  c.points = {Vec3(0.03, 0.04, 0.25), Vec3(0.0, 0.0, 0.1)};
  c.normals = {Vec3(0.6, 0.8, 0.0), Vec3(0.0, 0.0, 2.0)};
  const Line axis{Vec3(0, 0, 0.05), Vec3::UnitZ()};
  const std::vector<detail::RhSample> s = detail::rh_samples(c, axis);
  EXPECT_DOUBLE_EQ(s[0].r, 0.05);
  EXPECT_DOUBLE_EQ(s[0].h, 0.2);
  EXPECT_DOUBLE_EQ(s[0].nr, 1.0);
  EXPECT_DOUBLE_EQ(s[0].nh, 0.0);
  EXPECT_EQ(s[1].nr, 0.0);  // on the axis
  EXPECT_DOUBLE_EQ(s[1].nh, 1.0);

  const std::vector<detail::RhSample> pair{{0.0101, 0.0201, 1.0, 0.0}, {0.0109, 0.0209, 0.0, 1.0}, {0.03, 0.0, 0.0, 0.0}};
  const std::vector<detail::RhSample> merged = detail::merged_cells(pair, 0.001);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_DOUBLE_EQ(merged[0].r, 0.0105);
  EXPECT_DOUBLE_EQ(merged[0].nr, 0.5);
  EXPECT_DOUBLE_EQ(merged[0].nh, 0.5);
  EXPECT_EQ(detail::merged_cells(pair, 0.0).size(), 3u);

  const Line tilted{Vec3(0.1, 0.2, 0.3), Vec3(1, 1, 1).normalized()};
  const Cloud rev = detail::revolve(pair, tilted, 12);
  ASSERT_EQ(rev.size(), 36u);
  for (std::size_t i = 0; i < rev.size(); ++i) {
    const detail::RhSample& o = pair[i % 3];
    EXPECT_NEAR(tilted.distance(rev.points[i]), o.r, 1e-12);
    EXPECT_NEAR((rev.points[i] - tilted.point).dot(tilted.direction), o.h, 1e-12);
    EXPECT_NEAR(rev.normals[i].norm(), 1.0, 1e-12);
  }
  // A vanishing normal becomes the radial direction.
  EXPECT_NEAR(rev.normals[2].dot(rev.points[2] - tilted.point), 0.03, 1e-12);
}

// Every refinement objective's name (the config's `extrusion.energy` values) parses back to it.
TEST(RotationalEnergyNames, EveryValueParsesBackFromItsString) {
  for (const RotationalEnergy e : {RotationalEnergy::kGrid, RotationalEnergy::kKde}) {
    RotationalEnergy parsed = e == RotationalEnergy::kGrid ? RotationalEnergy::kKde : RotationalEnergy::kGrid;
    ASSERT_TRUE(StringToRotationalEnergy(RotationalEnergyToString(e), &parsed)) << RotationalEnergyToString(e);
    EXPECT_EQ(parsed, e);
  }
  RotationalEnergy untouched = RotationalEnergy::kKde;
  EXPECT_FALSE(StringToRotationalEnergy("parzen", &untouched));
  EXPECT_EQ(untouched, RotationalEnergy::kKde);
}
