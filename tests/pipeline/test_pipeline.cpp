// The completion pipeline: the table as an input, the verdict rules, one result per View
// whatever the entry point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "io/io.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/sim.hpp"

using namespace symgrasp;
namespace fs = std::filesystem;

namespace {

/// A 66 x 120 mm can (a soda can's size), object frame.
Mesh can_mesh() { return make_revolved_profile({{0.0, 0.0}, {0.033, 0.0}, {0.033, 0.12}, {0.0, 0.12}}, 96); }

/// A 90 x 60 x 150 mm box standing on the table, object frame.
Mesh box_mesh() {
  Mesh m = make_extruded_polygon({{-0.045, -0.03}, {0.045, -0.03}, {0.045, 0.03}, {-0.045, 0.03}}, 0.15);
  return m;
}

/// The object's cloud as the simulated Kinect at the default camera pose sees it at `location`
/// (noise, holes, perception), world frame.
View simulated_view(const Mesh& mesh, const std::string& location, std::uint64_t seed = 1) {
  sim::Scene scene;
  scene.add("object", mesh, table_location(location));
  const sim::RayCaster caster(scene);
  const sim::KinectCamera camera;
  const sim::SensorFrame frame =
      sim::simulate_frame(caster, camera, sim::SensorOptions{}, RandomStream(StreamKey{seed, "test", "object", location, 0, "sensor"}));
  const perception::Perception seen = pipeline::observe_frame(frame.depth, camera.intrinsics, camera.world_T_camera, {});
  const View* best = nullptr;
  for (const auto& o : seen.objects)
    if (!best || o.view.cloud.size() > best->cloud.size()) best = &o.view;
  if (!best) throw std::runtime_error("no object perceived");
  return *best;
}

/// The cloud of `view` without its lowest `cut` metres above the true table z = 0 (what a segmenter
/// that removes the table's neighbourhood hands over), as a View without an image.
View segmented(const View& view, double cut, const std::optional<Plane>& table) {
  Cloud kept;
  for (std::size_t i = 0; i < view.cloud.size(); ++i)
    if (view.cloud.points[i].z() >= cut) kept.points.push_back(view.cloud.points[i]);
  return pipeline::observe_cloud(kept, view.viewpoint(), table, Vec3::UnitZ(), 20);
}

double lowest_height(const pipeline::Completion& c) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vec3& p : c.mesh.vertices) lowest = std::min(lowest, p.z());
  for (const Vec3& p : c.completed.points) lowest = std::min(lowest, p.z());
  return lowest;
}

pipeline::CompletionSpec spec_for(pipeline::Method method) {
  pipeline::CompletionSpec spec;
  spec.method = method;
  return spec;
}

}  // namespace

TEST(PipelineNames, EveryEnumValueParsesBackFromItsString) {
  for (int i = 0; i < int(pipeline::Method::kCount); ++i) {
    pipeline::Method m;
    ASSERT_TRUE(pipeline::StringToMethod(pipeline::MethodToString(pipeline::Method(i)), &m));
    EXPECT_EQ(int(m), i);
  }
  for (int i = 0; i < int(pipeline::Kind::kCount); ++i) {
    pipeline::Kind k;
    ASSERT_TRUE(pipeline::StringToKind(pipeline::KindToString(pipeline::Kind(i)), &k));
    EXPECT_EQ(int(k), i);
  }
  for (int i = 0; i < int(pipeline::Status::kCount); ++i) {
    pipeline::Status s;
    ASSERT_TRUE(pipeline::StringToStatus(pipeline::StatusToString(pipeline::Status(i)), &s));
    EXPECT_EQ(int(s), i);
  }
  pipeline::Method m = pipeline::Method::kExtrusion;
  EXPECT_FALSE(pipeline::StringToMethod("nonsense", &m));
  EXPECT_EQ(m, pipeline::Method::kExtrusion);
  EXPECT_EQ(pipeline::methods().size(), std::size_t(pipeline::Method::kCount));
}

// A can whose lowest 10 mm the segmenter removed, the true table given: every completing method
// reaches down to the table (within 2 mm) and nothing lies below it.
TEST(Pipeline, CutCanReachesTheGivenTableAndNothingLiesBelowIt) {
  const View full = simulated_view(can_mesh(), "C3");
  const Plane table{Vec3::UnitZ(), 0.0};
  const View view = segmented(full, 0.010, table);
  ASSERT_GT(view.cloud.size(), 500u);
  double observed_lowest = std::numeric_limits<double>::infinity();
  for (const Vec3& p : view.cloud.points) observed_lowest = std::min(observed_lowest, p.z());
  EXPECT_GE(observed_lowest, 0.010);
  for (pipeline::Method method : {pipeline::Method::kSuperquadric, pipeline::Method::kSuperquadricSymmetry,
                                  pipeline::Method::kExtrusion}) {
    const pipeline::Completion c = pipeline::complete(view, table, spec_for(method));
    ASSERT_TRUE(c.completed_shape()) << pipeline::MethodToString(method) << ": " << c.reason;
    EXPECT_TRUE(c.table_known);
    const double lowest = lowest_height(c);
    EXPECT_LE(lowest, 0.002) << pipeline::MethodToString(method);
    EXPECT_GE(lowest, -0.001) << pipeline::MethodToString(method);  // rounding of the hinge prior
  }
  // Without the table the same cloud is not continued down (the output says no constraint).
  const pipeline::Completion unknown = pipeline::complete(view, std::nullopt, spec_for(pipeline::Method::kExtrusion));
  ASSERT_TRUE(unknown.completed_shape()) << unknown.reason;
  EXPECT_FALSE(unknown.table_known);
  EXPECT_GT(lowest_height(unknown), 0.008);
  EXPECT_NE(pipeline::completion_json(unknown).find("table_note"), nullptr);
}

TEST(Pipeline, TableFacingAwayFromTheViewpointIsRefusedNamingTheOption) {
  const Vec3 viewpoint(-0.15, 0.0, 0.75);
  EXPECT_NO_THROW(pipeline::checked_table(Eigen::Vector4d(0, 0, 2, 0), viewpoint, "--table"));
  const Plane p = pipeline::checked_table(Eigen::Vector4d(0, 0, 2, -0.5), viewpoint, "--table");
  EXPECT_DOUBLE_EQ(p.normal.z(), 1.0);
  EXPECT_DOUBLE_EQ(p.offset, -0.25);
  try {
    pipeline::checked_table(Eigen::Vector4d(0, 0, -1, 0), viewpoint, "--table");
    FAIL() << "a normal pointing away from the viewpoint was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--table"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("away from the viewpoint"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pipeline::checked_table(Eigen::Vector4d(0, 0, 0, 1), viewpoint, "--table"), InputError);
  EXPECT_THROW(pipeline::checked_table(Eigen::Vector4d(0, std::nan(""), 1, 0), viewpoint, "--table"), InputError);
}

// The verdict rules, each on a constructed case, and only there.
TEST(Verdict, EachRuleFlagsItsCaseAndOnlyIt) {
  completion::SuperquadricOptions bounds;
  bounds.size_min = 0.005;
  bounds.size_max = 0.1;
  const pipeline::VerdictOptions rules;
  Cloud observed;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) observed.points.emplace_back(0.01 * i, 0.01 * j, 0.05 + 0.002 * ((i + j) % 3));  // 90 mm wide
  auto completion_with_box = [&](const Vec3& lo, const Vec3& hi) {
    pipeline::Completion c;
    c.status = pipeline::Status::kOk;
    c.table_known = true;
    c.table = Plane{Vec3::UnitZ(), 0.0};
    c.mesh = make_extruded_polygon({{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}}, hi.z() - lo.z());
    for (Vec3& v : c.mesh.vertices) v.z() += lo.z();
    return c;
  };
  // Clean: 90 x 90 x 60 mm on the table.
  pipeline::Completion clean = completion_with_box({0, 0, 0}, {0.09, 0.09, 0.06});
  pipeline::judge(clean, observed, bounds, rules);
  EXPECT_EQ(clean.status, pipeline::Status::kOk) << clean.reason;
  // Through the table: 10 mm below it.
  pipeline::Completion sunk = completion_with_box({0, 0, -0.01}, {0.09, 0.09, 0.06});
  pipeline::judge(sunk, observed, bounds, rules);
  EXPECT_EQ(sunk.status, pipeline::Status::kSuspect);
  EXPECT_NE(sunk.reason.find("below the table"), std::string::npos) << sunk.reason;
  EXPECT_NEAR(sunk.below_table, 0.01, 1e-12);
  // ... which needs a known table.
  pipeline::Completion sunk_unknown = completion_with_box({0, 0, -0.01}, {0.09, 0.09, 0.06});
  sunk_unknown.table_known = false;
  pipeline::judge(sunk_unknown, observed, bounds, rules);
  EXPECT_EQ(sunk_unknown.status, pipeline::Status::kOk) << sunk_unknown.reason;
  // 4 mm below is within the 5 mm tolerance.
  pipeline::Completion touching = completion_with_box({0, 0, -0.004}, {0.09, 0.09, 0.06});
  pipeline::judge(touching, observed, bounds, rules);
  EXPECT_EQ(touching.status, pipeline::Status::kOk) << touching.reason;
  // Oversized: 300 mm long where 127 mm (the observed diagonal) were seen.
  pipeline::Completion big = completion_with_box({0, 0, 0}, {0.30, 0.09, 0.06});
  pipeline::judge(big, observed, bounds, rules);
  EXPECT_EQ(big.status, pipeline::Status::kSuspect);
  EXPECT_NE(big.reason.find("exceeds 2 x the observed extent"), std::string::npos) << big.reason;
  // A superquadric at its upper bound, and one at its lower bound.
  for (const Vec3& size : {Vec3(0.1, 0.03, 0.03), Vec3(0.04, 0.005, 0.03)}) {
    pipeline::Completion sq = completion_with_box({0, 0, 0}, {0.09, 0.09, 0.06});
    completion::SuperquadricFit fit;
    fit.shape.size = size;
    sq.superquadric = fit;
    pipeline::judge(sq, observed, bounds, rules);
    EXPECT_EQ(sq.status, pipeline::Status::kSuspect);
    EXPECT_NE(sq.reason.find("bound"), std::string::npos) << sq.reason;
  }
  // A completion lying where the sensor saw through it (free_space_violation above 0.20).
  pipeline::Completion seen_through = completion_with_box({0, 0, 0}, {0.09, 0.09, 0.06});
  seen_through.free_space = 0.3;
  pipeline::judge(seen_through, observed, bounds, rules);
  EXPECT_EQ(seen_through.status, pipeline::Status::kSuspect);
  EXPECT_NE(seen_through.reason.find("where the sensor saw through"), std::string::npos) << seen_through.reason;
  // A failed completion stays failed.
  pipeline::Completion failed;
  failed.status = pipeline::Status::kFailed;
  failed.reason = "no extrusion explains the cloud";
  pipeline::judge(failed, observed, bounds, rules);
  EXPECT_EQ(failed.status, pipeline::Status::kFailed);
  EXPECT_EQ(failed.reason, "no extrusion explains the cloud");
}

// Clean completions of each kind: no rule flags them.
TEST(Verdict, CleanCompletionsOfEveryKindAreOk) {
  const View can = simulated_view(can_mesh(), "C3");
  const View box = simulated_view(box_mesh(), "B4");
  const struct {
    const View* view;
    pipeline::Method method;
    pipeline::Kind kind;
  } cases[] = {
      {&can, pipeline::Method::kSuperquadric, pipeline::Kind::kSuperquadric},
      {&can, pipeline::Method::kExtrusion, pipeline::Kind::kRotational},
      {&box, pipeline::Method::kSuperquadricSymmetry, pipeline::Kind::kSuperquadricMirrored},
      {&box, pipeline::Method::kExtrusion, pipeline::Kind::kLinear},
      {&box, pipeline::Method::kVisibleOnly, pipeline::Kind::kVisible},
  };
  for (const auto& k : cases) {
    const pipeline::Completion c = pipeline::complete(*k.view, k.view->table, spec_for(k.method));
    EXPECT_EQ(c.kind, k.kind) << pipeline::MethodToString(k.method) << " gave " << pipeline::KindToString(c.kind);
    EXPECT_EQ(c.status, pipeline::Status::kOk) << pipeline::MethodToString(k.method) << ": " << c.reason;
  }
}

// A cloud no method can complete is a failed completion with its reason, never an exception.
TEST(Pipeline, ACloudTheMethodCannotCompleteIsFailedWithAReason) {
  RandomStream rng(StreamKey{1, "test", "blob", "-", 0, "points"});
  Cloud blob;
  for (int i = 0; i < 600; ++i) blob.points.emplace_back(0.3 + 0.05 * rng.uniform(), 0.05 * rng.uniform(), 0.02 + 0.05 * rng.uniform());
  // Normals from 20 neighbours, which in a volume of random points point anywhere: no surface of
  // revolution or extrusion explains them. (Chosen from the cloud, the neighbourhood would span the
  // whole blob, whose normals then come out radial, as a sphere's are.)
  const View view = pipeline::observe_cloud(blob, Vec3(-0.15, 0, 0.75), Plane{Vec3::UnitZ(), 0.0}, Vec3::UnitZ(), 20);
  const pipeline::Completion c = pipeline::complete(view, view.table, spec_for(pipeline::Method::kExtrusion));
  EXPECT_EQ(c.status, pipeline::Status::kFailed);
  EXPECT_NE(c.reason.find("no extrusion explains the cloud"), std::string::npos) << c.reason;
  EXPECT_TRUE(c.mesh.empty());
  Cloud few;
  few.points = {Vec3(0.3, 0, 0.01), Vec3(0.31, 0, 0.01), Vec3(0.3, 0.01, 0.02)};
  const View tiny = pipeline::observe_cloud(few, Vec3(-0.15, 0, 0.75), std::nullopt);
  const pipeline::Completion t = pipeline::complete(tiny, std::nullopt, spec_for(pipeline::Method::kSuperquadricSymmetry));
  EXPECT_EQ(t.status, pipeline::Status::kFailed);
  EXPECT_NE(t.reason.find("too few"), std::string::npos) << t.reason;
}

// The same View gives the same completion (its random stream is the View's), also after a trip
// through a double-precision PLY file as `bench complete --cloud` reads it.
TEST(Pipeline, TheSameViewGivesTheSameCompletionThroughAFile) {
  const View full = simulated_view(can_mesh(), "B4");
  const Plane table{Vec3::UnitZ(), 0.0};
  Cloud points;
  points.points = full.cloud.points;
  const View view = pipeline::observe_cloud(points, full.viewpoint(), table);
  const fs::path file = fs::temp_directory_path() / "symgrasp_test_pipeline_view.ply";
  io::write_cloud_ply(view.cloud, file, io::PlyPrecision::kDouble);
  const View read = pipeline::observe_cloud(io::read_cloud(file), view.viewpoint(), table);
  ASSERT_EQ(read.cloud.points, view.cloud.points);
  ASSERT_EQ(read.cloud.normals, view.cloud.normals);
  EXPECT_EQ(pipeline::view_digest(read), pipeline::view_digest(view));
  for (pipeline::Method method : {pipeline::Method::kSuperquadricSymmetry, pipeline::Method::kExtrusion}) {
    const pipeline::Completion a = pipeline::complete(view, table, spec_for(method));
    const pipeline::Completion b = pipeline::complete(read, table, spec_for(method));
    ASSERT_TRUE(a.completed_shape()) << a.reason;
    EXPECT_EQ(a.digest, b.digest) << pipeline::MethodToString(method);
  }
  // Another seed draws other numbers for the extrusion's hypotheses.
  pipeline::CompletionSpec other = spec_for(pipeline::Method::kExtrusion);
  other.seed = 2;
  EXPECT_NE(pipeline::complete(view, table, other).digest, pipeline::complete(view, table, spec_for(pipeline::Method::kExtrusion)).digest);
  fs::remove(file);
}

TEST(Pipeline, PrincipalExtentIsRotationInvariant) {
  std::vector<Vec3> box;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 4; ++j) box.emplace_back(0.01 * i, 0.005 * j, 0.0);
  EXPECT_NEAR(pipeline::principal_extent(box), 0.1, 1e-12);
  const Eigen::AngleAxisd turn(0.7, Vec3(1, 2, 3).normalized());
  std::vector<Vec3> turned;
  for (const Vec3& p : box) turned.push_back(turn * p + Vec3(1, 2, 3));
  EXPECT_NEAR(pipeline::principal_extent(turned), 0.1, 1e-9);
}

// The size measure of the captures experiment: a 90 x 60 x 150 mm box turned 30 degrees about the
// table normal and shifted keeps its sorted size exactly (rotating calipers find the box's own
// rectangle); a cylinder's footprint rectangle is its diameter squared.
TEST(Pipeline, FootprintSizeIsTheMinimumAreaRectangleAndTheHeight) {
  Mesh box = box_mesh();
  const Eigen::AngleAxisd yaw(M_PI / 6, Vec3::UnitZ());
  for (Vec3& v : box.vertices) v = yaw * v + Vec3(0.3, -0.1, 0.0);
  const Vec3 s = pipeline::footprint_size(box.vertices, Plane{Vec3::UnitZ(), 0.0});
  EXPECT_NEAR(s[0], 0.150, 1e-9);
  EXPECT_NEAR(s[1], 0.090, 1e-9);
  EXPECT_NEAR(s[2], 0.060, 1e-9);
  const Vec3 c = pipeline::footprint_size(can_mesh().vertices, Plane{Vec3::UnitZ(), 0.0});
  EXPECT_NEAR(c[0], 0.120, 1e-9);                      // the height is the largest
  EXPECT_NEAR(c[1], 0.066, 0.066 * (1 - std::cos(M_PI / 96)) + 1e-9);  // a 96-gon's width
  EXPECT_NEAR(c[2], 0.066, 0.066 * (1 - std::cos(M_PI / 96)) + 1e-9);
}

// Free-space consistency on a known case: the can's true shape, seen by the simulated Kinect,
// lies where the sensor saw it (almost nothing seen through); the same shape 60 mm deeper away
// from the camera is seen through wherever its far part shows above the can's silhouette.
TEST(Pipeline, FreeSpaceViolationSeparatesTheTrueShapeFromAnInflatedOne) {
  const View view = simulated_view(can_mesh(), "C3");
  const Plane table{Vec3::UnitZ(), 0.0};
  pipeline::Completion truth;
  truth.status = pipeline::Status::kOk;
  truth.table_known = true;
  truth.table = table;
  const Mesh can = transformed(can_mesh(), Pose(Eigen::Translation3d(0.35, 0.0, 0.0)));
  RandomStream rng(StreamKey{1, "test", "can", "C3", 0, "samples"});
  for (int i = 0; i < 4000; ++i) {
    const auto& f = can.faces[rng.uniform_int(can.faces.size())];
    double a = rng.uniform(), b = rng.uniform();
    if (a + b > 1) a = 1 - a, b = 1 - b;
    truth.completed.points.push_back(can.vertices[f[0]] + a * (can.vertices[f[1]] - can.vertices[f[0]]) +
                                     b * (can.vertices[f[2]] - can.vertices[f[0]]));
  }
  const double true_share = pipeline::free_space_violation(truth, view);
  EXPECT_LT(true_share, 0.05);
  pipeline::Completion inflated = truth;
  for (Vec3& p : inflated.completed.points)
    if (p.x() > 0.35) p.x() += 0.06;  // the back half pushed 60 mm away from the camera (+x)
  EXPECT_GT(pipeline::free_space_violation(inflated, view), 0.2);
  // Without an image the known table stands in for the background the segmenter removed.
  Cloud points;
  points.points = view.cloud.points;
  const View no_image = pipeline::observe_cloud(points, view.viewpoint(), table);
  EXPECT_LT(pipeline::free_space_violation(truth, no_image), 0.05);
  EXPECT_GT(pipeline::free_space_violation(inflated, no_image), 0.2);
}
