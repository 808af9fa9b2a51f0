// Known answers of the symmetry-plane search (completion/symmetry): household boxes rendered by
// the simulated Kinect (sim), perceived (perception) and mirrored. A box's true mirror planes are
// known from its pose; each test says which of its two vertical mid-planes the search must pick
// and why. Measured numbers are printed (and quoted in the comments) so that a change shows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "completion/symmetry/symmetry.hpp"
#include "completion/symmetry/symmetry_search.hpp"
#include "core/core.hpp"
#include "io/io.hpp"
#include "perception/perception.hpp"
#include "sim/sim.hpp"

using namespace symgrasp;
using namespace symgrasp::completion;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = kPi / 180.0;
const Vec2 kC3(0.35, 0.0);  // the camera's horizontal viewing direction at C3 is +x

Mesh household_mesh(const std::string& name) {
  static const std::vector<io::ObjectSpec> specs =
      io::load_household_dataset(fs::path(SYMGRASP_SOURCE_DIR) / "datasets/household.yaml");
  for (const io::ObjectSpec& s : specs)
    if (s.name == name) return io::build_procedural_mesh(s);
  ADD_FAILURE() << "no household object " << name;
  return {};
}

/// An asymmetric L-shaped prism, 10 cm tall: a 14 × 3 cm arm along x and a 3 × 9 cm arm along y
/// at its −x end (footprint bounding box centred at the origin). No mirror plane maps it onto
/// itself.
Mesh l_shape() {
  std::vector<Vec2> poly{{0, 0}, {0.14, 0}, {0.14, 0.03}, {0.03, 0.03}, {0.03, 0.09}, {0, 0.09}};
  for (Vec2& q : poly) q -= Vec2(0.07, 0.045);
  return make_extruded_polygon(poly, 0.10);
}

/// One object on the table, seen by the default Kinect (every sensor effect on), perceived.
struct Seen {
  Mesh world_mesh;  // ground truth, for checks only
  Pose world_T_object;
  Vec3 centre;      // true centre of the footprint, on the table
  double height = 0;
  sim::KinectCamera camera;
  View view;        // the perceived View of the cluster nearest the placed object
};

Seen see(const Mesh& mesh, const Vec2& xy, double yaw_deg, const std::string& noise) {
  Seen s;
  sim::Scene scene;
  const std::size_t i = scene.add("object", mesh, TableLocation{"test", xy, yaw_deg * kDeg});
  s.world_T_object = scene.objects[i].world_T_object;
  s.world_mesh = transformed(mesh, s.world_T_object);
  s.centre = Vec3(xy.x(), xy.y(), 0.0);
  s.height = bounding_box(mesh.vertices).extents().z();
  const sim::RayCaster caster(scene);
  sim::SensorOptions sensor;  // shadow, edges, grazing (80°), holes: all on
  EXPECT_TRUE(sim::StringToNoiseKind(noise, &sensor.noise.model)) << noise;
  const RandomStream rng(StreamKey{7, "test_symmetry", "object", "test", 0, "noise"});
  const sim::SensorFrame frame = sim::simulate_frame(caster, s.camera, sensor, rng);
  const perception::Perception p =
      perception::perceive(frame.depth, s.camera.intrinsics, s.camera.world_T_camera);
  double best = std::numeric_limits<double>::infinity();
  for (const perception::PerceivedObject& o : p.objects) {
    const double d = (o.centroid.head<2>() - xy).norm();
    if (d < best) best = d, s.view = o.view;
  }
  EXPECT_LT(best, 0.10) << "no cluster near the placed object";  // visible centroid vs true centre
  return s;
}

/// The vertical plane through the object's centre whose normal is object-frame `axis`.
Plane true_plane(const Seen& s, const Vec3& axis_object) {
  Plane p;
  p.normal = (s.world_T_object.linear() * axis_object).normalized();
  p.offset = -p.normal.dot(s.centre);
  return p;
}

/// Horizontal unit direction from the camera to the object's true centre.
Vec3 view_direction(const Seen& s) {
  Vec3 d = s.centre - s.camera.world_T_camera.translation();
  d.z() = 0.0;
  return d.normalized();
}

/// Extent along `dir` of the points with height in [lo, hi] (metres above the table).
double band_extent(const std::vector<Vec3>& points, const Vec3& dir, double lo, double hi) {
  double mn = std::numeric_limits<double>::infinity(), mx = -mn;
  for (const Vec3& p : points)
    if (p.z() >= lo && p.z() <= hi) mn = std::min(mn, p.dot(dir)), mx = std::max(mx, p.dot(dir));
  return mx >= mn ? mx - mn : 0.0;
}

/// Angle between the normals (modulo sign) and the offset difference at the object's true
/// centre (the true plane passes through it, so that is the found plane's distance to it).
struct PlaneError {
  double angle_deg, offset_mm;
};
PlaneError plane_error(const Plane& found, const Plane& truth, const Vec3& centre) {
  const double c = std::abs(found.normal.normalized().dot(truth.normal.normalized()));
  return {std::acos(std::min(1.0, c)) / kDeg, std::abs(found.signed_distance(centre)) * 1e3};
}

PlaneError report(const std::string& what, const SymmetryResult& r, const Plane& truth,
                  const Vec3& centre, std::size_t points) {
  const PlaneError e = plane_error(r.plane, truth, centre);
  const PlaneError g = plane_error(r.grid_plane, truth, centre);
  const PlaneError i = plane_error(r.initial_plane, truth, centre);
  std::printf(
      "[%s, %zu pts] found %d: %.2f deg %.2f mm (d1 %.2f px, d2 %.2f mm) | grid %.2f deg %.2f mm "
      "(d1 %.2f px, d2 %.2f mm) | PCA guess %.2f deg | %d candidates, %zu mirrored, %.2f ms\n",
      what.c_str(), points, int(r.found), e.angle_deg, e.offset_mm, r.delta1_px, r.delta2 * 1e3,
      g.angle_deg, g.offset_mm, r.grid_delta1_px, r.grid_delta2 * 1e3, i.angle_deg, r.candidates,
      r.mirrored.size(), r.elapsed_ms);
  return e;
}

}  // namespace

// The main known answer. The raisins box (65 × 30 × 90 mm; object x is the 65 mm side) at C3,
// its long axis turned 37° (then 20°) from the horizontal viewing direction. Its two vertical
// mirror planes have normals along object x and object y. The search starts from the PCA axis
// most parallel to the view (≈ object x: 37° from the view against 53° for object y) and turns
// it by at most ±45°, so the plane it must find is the one with normal object x (which maps the
// visible front face onto the hidden back face); object y lies 90° from the start.
// The PCA guess is itself 6.8° (yaw 37) and 5.5° (yaw 20) off, because the visible side face
// skews the projected footprint: at yaw 37 the truth lies 1.2 grid steps (5.625° each) from the
// guess, between two grid headings; every grid offset misses the true one. Measured (noise
// none): yaw 37: 0.18° 0.13 mm (grid 1.14° 1.07 mm); yaw 20: 0.10° 1.19 mm (grid 0.10° 3.03 mm).
TEST(Symmetry, RaisinsBoxNoiselessMidPlane) {
  for (double yaw : {37.0, 20.0}) {
    const Seen s = see(household_mesh("raisins_box"), kC3, yaw, "none");
    ASSERT_GE(s.view.cloud.size(), 800u);
    const Plane truth = true_plane(s, Vec3::UnitX());
    const SymmetryResult r = find_symmetry(s.view);
    const std::string what = "raisins C3 yaw " + std::to_string(int(yaw)) + " noise none";
    const PlaneError e = report(what, r, truth, s.centre, s.view.cloud.size());
    EXPECT_TRUE(r.found) << what;
    EXPECT_LT(e.angle_deg, 5.0) << what;
    EXPECT_LT(e.offset_mm, 5.0) << what;
    // A clean symmetric view scores far inside the acceptance thresholds.
    EXPECT_LT(r.delta1_px, 2.0) << what;
    EXPECT_LT(r.delta2, 1e-3) << what;
    EXPECT_GE(r.candidates, 17 * 11) << what;
    // The truth is not a grid point: the initial guess is off by more than a degree.
    EXPECT_GT(plane_error(r.initial_plane, truth, s.centre).angle_deg, 1.0) << what;
    // Mirrored normals are unit vectors and the completed cloud is observed ∪ mirrored.
    ASSERT_TRUE(r.mirrored.has_normals());
    for (const Vec3& n : r.mirrored.normals) ASSERT_NEAR(n.norm(), 1.0, 1e-9);
    EXPECT_EQ(r.completed.size(), s.view.cloud.size() + r.mirrored.size());
    EXPECT_TRUE(r.completed.has_normals());
    // The plane is vertical (contains the table normal) and its normal points away from the camera.
    EXPECT_NEAR(r.plane.normal.dot(s.view.up()), 0.0, 1e-9);
    EXPECT_GT(r.plane.normal.dot(view_direction(s)), 0.0);
  }
}

// The same views with the default Kinect noise (disparity noise + 1/8 px rounding, holes).
// Measured: yaw 37: 0.19° 0.32 mm (grid 1.22° 1.09 mm); yaw 20: 0.38° 0.91 mm (grid 0.06° 3.03 mm).
TEST(Symmetry, RaisinsBoxKinectNoiseMidPlane) {
  for (double yaw : {37.0, 20.0}) {
    const Seen s = see(household_mesh("raisins_box"), kC3, yaw, "disparity");
    const Plane truth = true_plane(s, Vec3::UnitX());
    const SymmetryResult r = find_symmetry(s.view);
    const std::string what = "raisins C3 yaw " + std::to_string(int(yaw)) + " noise disparity";
    const PlaneError e = report(what, r, truth, s.centre, s.view.cloud.size());
    EXPECT_TRUE(r.found) << what;
    EXPECT_LT(e.angle_deg, 5.0) << what;
    EXPECT_LT(e.offset_mm, 5.0) << what;
    EXPECT_LT(r.delta1_px, 2.0) << what;
    EXPECT_LT(r.delta2, 1e-3) << what;
  }
}

// Which mid-plane: at yaw 60 the box's short axis (object y) is 30° from the view and its long
// axis 60°, so the PCA axis most parallel to the view is object y and the search (±45°) must
// return the plane with normal object y, 90° from the one of the tests above.
TEST(Symmetry, PicksTheMidPlaneFacingTheView) {
  const Seen s = see(household_mesh("raisins_box"), kC3, 60.0, "disparity");
  const Plane truth = true_plane(s, Vec3::UnitY());
  const SymmetryResult r = find_symmetry(s.view);
  const PlaneError e = report("raisins C3 yaw 60 (object-y plane)", r, truth, s.centre, s.view.cloud.size());
  EXPECT_TRUE(r.found);
  EXPECT_LT(e.angle_deg, 5.0);
  EXPECT_LT(e.offset_mm, 5.0);
  EXPECT_GT(plane_error(r.plane, true_plane(s, Vec3::UnitX()), s.centre).angle_deg, 80.0);
}

// The mirror fills the hidden side. The raisins box at C3 seen nearly face-on (long axis 8° from
// the view): below the top face (heights 15–75 % of the box) the sensor sees only the 30 mm
// front face — its side face is beyond the 80° grazing limit — so the observed cloud spans a few
// millimetres along the view while the box is 68.5 mm deep. Mirroring the front face onto the
// back restores the depth. Measured: observed 4.0 / 5.8 mm, completed 65.4 / 67.0 mm, true
// 68.5 mm (noise none / disparity); heading 2.6° / 3.2°, offset 1.0 mm.
TEST(Symmetry, MirroredCloudFillsTheHiddenSide) {
  for (const char* noise : {"none", "disparity"}) {
    const Seen s = see(household_mesh("raisins_box"), kC3, 8.0, noise);
    const SymmetryResult r = find_symmetry(s.view);
    const PlaneError e = report(std::string("raisins C3 yaw 8 noise ") + noise, r,
                                true_plane(s, Vec3::UnitX()), s.centre, s.view.cloud.size());
    ASSERT_TRUE(r.found);
    EXPECT_LT(e.offset_mm, 5.0);
    const Vec3 dir = view_direction(s);
    const double lo = 0.15 * s.height, hi = 0.75 * s.height;
    const double observed = band_extent(s.view.cloud.points, dir, lo, hi);
    const double completed = band_extent(r.completed.points, dir, lo, hi);
    const double truth = band_extent(s.world_mesh.vertices, dir, -1.0, 1.0);
    std::printf("  extent along the view, heights %.0f-%.0f mm: observed %.1f mm, completed %.1f mm, true %.1f mm\n",
                lo * 1e3, hi * 1e3, observed * 1e3, completed * 1e3, truth * 1e3);
    EXPECT_LT(observed, 0.25 * truth);
    EXPECT_NEAR(completed, truth, 0.010);
    // Nearly every mirrored point is kept: the good plane puts nothing in front of what was seen.
    EXPECT_GT(r.mirrored.size(), s.view.cloud.size() * 9 / 10);
  }
}

// A cloud without an image (a PLY from elsewhere) gets a virtual depth image and mask rendered
// from the camera position: the same plane comes out. Measured: 0.63° 0.37 mm (image path
// 0.19° 0.32 mm).
TEST(Symmetry, ViewWithoutImageUsesAVirtualImage) {
  const Seen s = see(household_mesh("raisins_box"), kC3, 37.0, "disparity");
  const View bare =
      perception::view_from_cloud(s.view.cloud, s.camera.world_T_camera.translation(), s.view.up());
  ASSERT_FALSE(bare.has_image());
  const Plane truth = true_plane(s, Vec3::UnitX());
  const SymmetryResult r = find_symmetry(bare);
  const PlaneError e = report("raisins C3 yaw 37, no image", r, truth, s.centre, bare.cloud.size());
  EXPECT_TRUE(r.found);
  EXPECT_LT(e.angle_deg, 5.0);
  EXPECT_LT(e.offset_mm, 5.0);

  // The virtual image: every point lands in its mask, at its own depth or behind a nearer one.
  const SymmetryOptions o;
  const View v = with_virtual_image(bare, o.virtual_image, o.splat_radius_px);
  ASSERT_TRUE(v.has_image());
  EXPECT_EQ(v.depth.width, o.virtual_image.width);
  const Pose camera_T_world = v.world_T_camera.inverse();
  for (const Vec3& p : v.cloud.points) {
    const Vec3 q = camera_T_world * p;
    const Vec2 uv = v.intrinsics.project(q);
    const int u = int(std::floor(uv.x() + 0.5)), w = int(std::floor(uv.y() + 0.5));
    ASSERT_TRUE(v.mask.contains(u, w));
    ASSERT_EQ(v.mask.at(u, w), 255);
    ASSERT_LE(v.depth.at(u, w), float(q.z()));
  }
}

// The splatted z-buffer: a disc of radius r covers the lattice points within r, the nearest depth
// wins whatever the order, and the mask is where depth was written.
TEST(Symmetry, VirtualImageSplatsDiscsIntoAZBuffer) {
  View view;
  view.world_T_camera = Pose::Identity();  // camera frame = world frame
  const Intrinsics K{};
  const Vec3 far_point = K.back_project(100, 100, 2.0), near_point = K.back_project(101, 100, 1.0);
  view.cloud.points = {far_point, near_point, K.back_project(-1, 300, 1.0) /* off the image */};
  const View v = with_virtual_image(view, K, 2);
  int covered = 0;
  for (std::uint8_t m : v.mask.pixels) covered += m ? 1 : 0;
  // Two radius-2 discs (13 pixels each) one pixel apart share 8 pixels: 18. The disc of the
  // point at u = −1 keeps the pixels with du >= 1: du = 1, dv ∈ [−1, 1] and du = 2, dv = 0: 4.
  EXPECT_EQ(covered, 18 + 4);
  EXPECT_FLOAT_EQ(v.depth.at(100, 100), 1.0f);  // the near point's disc covers it
  EXPECT_FLOAT_EQ(v.depth.at(98, 100), 2.0f);   // only the far disc reaches u = 98
  EXPECT_FLOAT_EQ(v.depth.at(0, 300), 1.0f);
  EXPECT_EQ(v.mask.at(97, 100), 0);
  View swapped = view;
  std::swap(swapped.cloud.points[0], swapped.cloud.points[1]);
  EXPECT_EQ(with_virtual_image(swapped, K, 2).depth.pixels, v.depth.pixels);
  EXPECT_THROW(with_virtual_image(view, K, -1), std::invalid_argument);
}

// Rejection, 1: a View whose mask is empty. Every mirrored point lands off the (empty) mask and
// counts 1e4 px: all candidates are rejected, found is false, the clouds are still returned.
TEST(Symmetry, EmptyMaskIsRejected) {
  Seen s = see(household_mesh("raisins_box"), kC3, 37.0, "none");
  std::fill(s.view.mask.pixels.begin(), s.view.mask.pixels.end(), std::uint8_t(0));
  const SymmetryResult r = find_symmetry(s.view);
  EXPECT_FALSE(r.found);
  EXPECT_GE(r.delta1_px, 1e4);
  EXPECT_EQ(r.candidates, 17 * 11);  // no refinement of a rejected grid
  EXPECT_EQ(r.completed.size(), s.view.cloud.size() + r.mirrored.size());
}

// Rejection, 2: an asymmetric L-shaped prism at C3. With yaw 0 its short arm (9 cm wide) faces
// the camera and its long arm runs away from it on the right: any vertical plane within ±45° of
// the view-facing axis mirrors the wide front (and the short arm's top) to the far end of the long
// arm, where the camera sees the table — off the mask by centimetres (1 cm ≈ 6 px here). So
// found is false (measured δ1 4.57 px, δ2 2.65 mm). In other orientations Bohg's thresholds (4 px,
// 5 mm) are lenient enough for some plane to pass, but the scores stay far from those of a
// symmetric box (δ1 < 2 px and δ2 < 1 mm above): measured δ1 2.98–3.98 px, δ2 0.81–3.35 mm.
TEST(Symmetry, AsymmetricLShapeIsRejectedOrScoresBadly) {
  for (double yaw : {0.0, 90.0, 180.0, 270.0}) {
    const Seen s = see(l_shape(), kC3, yaw, "disparity");
    const SymmetryResult r = find_symmetry(s.view);
    std::printf("[L yaw %.0f, %zu pts] found %d  d1 %.2f px  d2 %.2f mm (grid d1 %.2f d2 %.2f) %.2f ms\n", yaw,
                s.view.cloud.size(), int(r.found), r.delta1_px, r.delta2 * 1e3, r.grid_delta1_px,
                r.grid_delta2 * 1e3, r.elapsed_ms);
    if (yaw == 0.0) {
      EXPECT_FALSE(r.found);
    }
    EXPECT_TRUE(!r.found || r.delta1_px > 2.5 || r.delta2 > 1e-3) << "yaw " << yaw;
  }
}

// Boxes seen nearly face-on are ill-conditioned in heading: the raisins box with its long axis
// 14° from the view shows its front face and top, its side face lies beyond the grazing limit,
// and planes turned by a few degrees explain the image as well as the true one (the mirror's
// swing lands in pixels the sensor dropped). The offset stays accurate. Measured: 5.99° 0.49 mm
// (none), 4.42° 0.49 mm (disparity). This pins the limitation down, with a looser bound.
TEST(Symmetry, FaceOnBoxHeadingIsLooseOffsetIsNot) {
  for (const char* noise : {"none", "disparity"}) {
    const Seen s = see(household_mesh("raisins_box"), kC3, -14.0, noise);
    const SymmetryResult r = find_symmetry(s.view);
    const PlaneError e = report(std::string("raisins C3 yaw -14 noise ") + noise, r,
                                true_plane(s, Vec3::UnitX()), s.centre, s.view.cloud.size());
    EXPECT_TRUE(r.found);
    EXPECT_LT(e.angle_deg, 8.0);
    EXPECT_LT(e.offset_mm, 5.0);
  }
}

// Same input, same output, bit for bit (no randomness, no threads), also from a copy.
TEST(Symmetry, Deterministic) {
  const Seen s = see(household_mesh("raisins_box"), kC3, 37.0, "disparity");
  const SymmetryResult a = find_symmetry(s.view);
  const View copy = s.view;
  const SymmetryResult b = find_symmetry(copy);
  EXPECT_EQ(a.found, b.found);
  EXPECT_EQ(a.plane.normal, b.plane.normal);
  EXPECT_EQ(a.plane.offset, b.plane.offset);
  EXPECT_EQ(a.delta1_px, b.delta1_px);
  EXPECT_EQ(a.delta2, b.delta2);
  EXPECT_EQ(a.candidates, b.candidates);
  EXPECT_EQ(a.mirrored.points, b.mirrored.points);
  EXPECT_EQ(a.mirrored.normals, b.mirrored.normals);
  EXPECT_EQ(a.completed.points, b.completed.points);
  const PlaneScore sa = score_plane(s.view, a.plane), sb = score_plane(copy, a.plane);
  EXPECT_EQ(sa.delta1_px, a.delta1_px);  // score_plane scores as the search does
  EXPECT_EQ(sa.delta2, a.delta2);
  EXPECT_EQ(sa.energy_px, sb.energy_px);
}

// score_plane: the true plane of a noiseless view is consistent; a plane 3 cm too near the camera
// mirrors the top face in front of the front face (δ2) and one 3 cm too far pushes it past the
// back edge, off the mask (δ1).
TEST(Symmetry, ScorePlaneSeesBothKindsOfViolation) {
  const Seen s = see(household_mesh("raisins_box"), kC3, 37.0, "none");
  const Plane truth = true_plane(s, Vec3::UnitX());
  const PlaneScore good = score_plane(s.view, truth);
  Plane near_plane = truth, far_plane = truth;
  near_plane.offset += 0.03;  // normal points away from the camera: +offset moves it nearer
  far_plane.offset -= 0.03;
  const PlaneScore nearer = score_plane(s.view, near_plane), farther = score_plane(s.view, far_plane);
  std::printf("truth: d1 %.2f px d2 %.2f mm E %.3f | 3 cm nearer: d2 %.2f mm E %.3f | 3 cm farther: d1 %.2f px E %.3f\n",
              good.delta1_px, good.delta2 * 1e3, good.energy_px, nearer.delta2 * 1e3, nearer.energy_px,
              farther.delta1_px, farther.energy_px);
  ASSERT_GT(truth.normal.dot(view_direction(s)), 0.0);
  EXPECT_LT(good.delta1_px, 2.0);
  EXPECT_LT(good.delta2, 1e-3);
  EXPECT_GT(nearer.delta2, 5.0 * good.delta2);
  EXPECT_GT(farther.delta1_px, 4.0);
  EXPECT_GT(nearer.energy_px, 3.0 * good.energy_px);
  EXPECT_GT(farther.energy_px, 3.0 * good.energy_px);
  EXPECT_EQ(good.off_mask + good.in_mask <= int(s.view.cloud.size()), true);
}

TEST(Symmetry, EdgeCasesAndInvalidOptions) {
  View empty;
  const SymmetryResult r = find_symmetry(empty);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.candidates, 0);
  EXPECT_TRUE(r.completed.points.empty());

  View one;
  one.cloud.points = {Vec3(0.35, 0, 0.05)};
  one.world_T_camera = default_world_T_camera();
  SymmetryOptions bad;
  bad.headings = 0;
  EXPECT_THROW(find_symmetry(one, bad), std::invalid_argument);
  bad = {};
  bad.offset_step = 0.0;
  EXPECT_THROW(find_symmetry(one, bad), std::invalid_argument);
  bad = {};
  bad.splat_radius_px = -1;
  EXPECT_THROW(find_symmetry(one, bad), std::invalid_argument);
  bad = {};
  bad.unknown_weight = 2.0;
  EXPECT_THROW(find_symmetry(one, bad), std::invalid_argument);

  View wrong_size = one;
  wrong_size.depth = Image<float>(320, 240, 0.0f);
  wrong_size.mask = Image<std::uint8_t>(320, 240, 0);
  EXPECT_THROW(find_symmetry(wrong_size, {}), std::invalid_argument);

  // One point: a virtual image of one disc; whatever the plane, the result is well defined.
  const SymmetryResult single = find_symmetry(one);
  EXPECT_EQ(single.candidates >= 17 * 11, true);
  EXPECT_TRUE(std::isfinite(single.plane.offset));
}

// The search's steps on a synthetic score with a known answer. The frame: up z, centroid at the
// origin, n0 = x, so candidate (θ, o) is the plane with normal (cos θ, sin θ, 0) at offset −o.
namespace steps {

using namespace symgrasp::completion::symmetry_search;

Frame xy_frame() {
  Frame f;
  f.up = Vec3::UnitZ();
  f.c = Vec3::Zero();
  f.n0 = Vec3::UnitX();
  f.side = f.up.cross(f.n0);
  return f;
}

/// The (θ, o) a plane of xy_frame() stands for.
std::pair<double, double> heading_offset(const Plane& p) { return {std::atan2(p.normal.y(), p.normal.x()), -p.offset}; }

/// An accepted score whose δ2 and energy grow with the distance (in steps) from (θ*, o*).
Score bowl(const Plane& p, double theta_star, double offset_star) {
  const auto [theta, offset] = heading_offset(p);
  const double d = std::hypot((theta - theta_star) / (5.0 * kDeg), (offset - offset_star) / 0.005);
  Score s;
  s.delta1 = 1.0;
  s.delta2 = 1e-4 * d;
  s.energy = d * d;
  return s;
}

}  // namespace steps

// Grid search (steps 2-4): every grid candidate is scored once, headings from −range up and offsets
// from 0 up, and the winner is the candidate of least δ2 among the accepted ones: the grid point
// nearest the bowl's bottom.
TEST(SymmetrySteps, GridSearchScoresEveryCandidateAndKeepsTheBest) {
  using namespace steps;
  SymmetryOptions o;
  o.headings = 5;            // −40°, −20°, 0°, 20°, 40°
  o.heading_range_deg = 40.0;
  o.offsets = 4;             // 0, 1, 2, 3 cm
  o.offset_step = 0.01;
  std::vector<std::pair<double, double>> seen;
  const Candidate c = grid_search(xy_frame(), o, [&](const Plane& p) {
    seen.push_back(heading_offset(p));
    return bowl(p, 23.0 * kDeg, 0.012);
  });
  ASSERT_EQ(seen.size(), 20u);
  for (std::size_t k = 1; k < seen.size(); ++k)
    EXPECT_TRUE(seen[k - 1].first < seen[k].first - 1e-9 ||
                (std::abs(seen[k - 1].first - seen[k].first) < 1e-9 && seen[k - 1].second < seen[k].second))
        << "candidate " << k << " out of grid order";
  EXPECT_NEAR(c.theta, 20.0 * kDeg, 1e-12);
  EXPECT_NEAR(c.offset, 0.01, 1e-12);
  EXPECT_TRUE(c.score.accepted(o));
}

// Grid search: when every candidate is rejected, the least bad one wins (step 4's fallback).
TEST(SymmetrySteps, GridSearchAllRejectedKeepsTheLeastBad) {
  using namespace steps;
  SymmetryOptions o;
  o.headings = 3;
  o.offsets = 3;
  const Candidate c = grid_search(xy_frame(), o, [&](const Plane& p) {
    Score s = bowl(p, 0.0, 2.0 * o.offset_step);
    s.delta1 = o.reject_delta1_px * (2.0 + s.energy);  // rejected everywhere, least at the bottom
    return s;
  });
  EXPECT_TRUE(c.score.rejected(o));
  EXPECT_NEAR(c.theta, 0.0, 1e-12);
  EXPECT_NEAR(c.offset, 2.0 * o.offset_step, 1e-12);
}

// Refinement (step 5): from a grid point, the pattern search reaches the bottom of a smooth energy
// between grid points to within its last step, never raising the energy.
TEST(SymmetrySteps, RefinementDescendsToTheEnergyMinimum) {
  using namespace steps;
  SymmetryOptions o;
  o.refine_halvings = 6;
  o.refine_max_evaluations = 1000;
  const double theta_star = 3.3 * kDeg, offset_star = 0.0137;
  const PlaneScorer score = [&](const Plane& p) { return bowl(p, theta_star, offset_star); };
  Candidate start;
  start.theta = 0.0;
  start.offset = 0.01;
  start.score = score(xy_frame().plane(start.theta, start.offset));
  const Candidate r = refine_candidate(xy_frame(), o, score, start);
  EXPECT_LE(r.score.energy, start.score.energy);
  const double last_theta = o.refine_heading_step_deg * kDeg / 64.0, last_offset = o.refine_offset_step / 64.0;
  EXPECT_NEAR(r.theta, theta_star, last_theta);
  EXPECT_NEAR(r.offset, offset_star, last_offset);
}

// Refinement: a move never enters a rejected candidate, nor leaves acceptance when the start was
// accepted, however much lower the energy there.
TEST(SymmetrySteps, RefinementStaysAccepted) {
  using namespace steps;
  SymmetryOptions o;
  const PlaneScorer score = [&](const Plane& p) {
    Score s = bowl(p, 0.0, 0.03);
    if (heading_offset(p).second > 0.012) s.delta1 = o.accept_delta1_px + 1.0;  // not accepted past 1.2 cm
    return s;
  };
  Candidate start;
  start.offset = 0.01;
  start.score = score(xy_frame().plane(0.0, 0.01));
  ASSERT_TRUE(start.score.accepted(o));
  const Candidate r = refine_candidate(xy_frame(), o, score, start);
  EXPECT_TRUE(r.score.accepted(o));
  EXPECT_LE(r.offset, 0.012);
  EXPECT_GT(r.offset, 0.01);  // it did move toward the minimum, up to the boundary
}

// Mirroring (step 6): each kept point and its image are equidistant from the plane on opposite
// sides, normals are reflected, mirroring twice gives the cloud back, and dropped points are gone.
TEST(SymmetrySteps, MirrorCloudReflectsAndDrops) {
  using namespace steps;
  Cloud c;
  c.points = {Vec3(0.1, 0.02, 0.03), Vec3(-0.05, 0.01, 0.2), Vec3(0.3, -0.2, 0.0)};
  c.normals = {Vec3(1, 0, 0), Vec3(0, 0.6, 0.8), Vec3(0, -1, 0)};
  Plane plane = xy_frame().plane(30.0 * kDeg, 0.02);
  const Cloud m = mirror_cloud(c, plane, [](const Vec3&) { return false; });
  ASSERT_EQ(m.points.size(), 3u);
  ASSERT_EQ(m.normals.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(plane.signed_distance(m.points[i]), -plane.signed_distance(c.points[i]), 1e-14);
    EXPECT_NEAR(m.normals[i].dot(plane.normal), -c.normals[i].dot(plane.normal), 1e-14);
  }
  const Cloud back = mirror_cloud(m, plane, [](const Vec3&) { return false; });
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT((back.points[i] - c.points[i]).norm(), 1e-14);
    EXPECT_LT((back.normals[i] - c.normals[i]).norm(), 1e-14);
  }
  const Cloud kept = mirror_cloud(c, plane, [](const Vec3& q) { return q.z() > 0.1; });
  ASSERT_EQ(kept.points.size(), 2u);
  EXPECT_EQ(kept.points[0], m.points[0]);
  EXPECT_EQ(kept.points[1], m.points[2]);
  c.normals.clear();
  EXPECT_TRUE(mirror_cloud(c, plane, [](const Vec3&) { return false; }).normals.empty());
}

// The sweep behind the defaults of unknown_margin_px / unknown_weight and the accuracy quoted in
// symmetry.hpp: 3 boxes × 2 noise models × 3 cells × 8 yaws (views where both mid-planes are
// about as parallel to the view are skipped). About a minute; run with
// --gtest_also_run_disabled_tests --gtest_filter='*Sweep*'.
TEST(Symmetry, DISABLED_SweepOverBoxViews) {
  const std::vector<std::pair<std::string, Vec2>> places{{"C3", kC3}, {"B4", Vec2(0.25, -0.10)}, {"D2", Vec2(0.45, 0.10)}};
  struct Combo { int margin; double weight; };
  const std::vector<Combo> combos{{0, 0.0}, {3, 0.0}, {10, 0.0}, {10, 0.25}, {15, 0.25}, {15, 0.5}};
  std::vector<int> fails(combos.size(), 0), not_found(combos.size(), 0);
  std::vector<double> sum_a(combos.size(), 0), sum_o(combos.size(), 0), worst_a(combos.size(), 0),
      worst_o(combos.size(), 0);
  int views = 0;
  for (const char* object : {"raisins_box", "milk_carton", "cereal_box"})
    for (const char* noise : {"none", "disparity"})
      for (const auto& [cell, xy] : places)
        for (double yaw : {-37.0, -20.0, -14.0, -5.0, 8.0, 14.0, 20.0, 37.0}) {
          const Seen s = see(household_mesh(object), xy, yaw, noise);
          const Plane tx = true_plane(s, Vec3::UnitX()), ty = true_plane(s, Vec3::UnitY());
          const Vec3 dir = view_direction(s);
          const double cx = std::abs(tx.normal.dot(dir)), cy = std::abs(ty.normal.dot(dir));
          if (std::abs(cx - cy) < 0.2) continue;
          const Plane truth = cx > cy ? tx : ty;
          ++views;
          std::printf("%-11s %-9s %s %+4.0f:", object, noise, cell.c_str(), yaw);
          for (std::size_t c = 0; c < combos.size(); ++c) {
            SymmetryOptions o;
            o.unknown_margin_px = combos[c].margin;
            o.unknown_weight = combos[c].weight;
            const SymmetryResult r = find_symmetry(s.view, o);
            const PlaneError e = plane_error(r.plane, truth, s.centre);
            std::printf(" %c%5.2f/%5.2f", r.found ? ' ' : '!', e.angle_deg, e.offset_mm);
            not_found[c] += r.found ? 0 : 1;
            fails[c] += (e.angle_deg > 5.0 || e.offset_mm > 5.0) ? 1 : 0;
            sum_a[c] += e.angle_deg, sum_o[c] += e.offset_mm;
            worst_a[c] = std::max(worst_a[c], e.angle_deg), worst_o[c] = std::max(worst_o[c], e.offset_mm);
          }
          std::printf("\n");
        }
  for (std::size_t c = 0; c < combos.size(); ++c)
    std::printf("margin %2d px, weight %.2f: %d views, %d not found, %d beyond 5 deg or 5 mm; mean %.2f deg %.2f mm, worst %.2f deg %.2f mm\n",
                combos[c].margin, combos[c].weight, views, not_found[c], fails[c], sum_a[c] / views,
                sum_o[c] / views, worst_a[c], worst_o[c]);
}
