#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "io/io.hpp"

using namespace symgrasp;
namespace fs = std::filesystem;

namespace {
fs::path household_manifest() { return fs::path(SYMGRASP_SOURCE_DIR) / "datasets" / "household.yaml"; }
// True when two "v" lines of an OBJ file hold the same position (or, for non-OBJ, never).
bool has_coincident_vertices(const fs::path& p) {
  if (p.extension() != ".obj") return false;
  std::ifstream in(p);
  std::set<std::string> seen;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("v ", 0) == 0 && !seen.insert(line).second) return true;
  return false;
}
}  // namespace

TEST(HouseholdDataset, HasTheRequiredObjectsWithGroundTruth) {
  const auto objects = io::load_household_dataset(household_manifest());
  EXPECT_GE(objects.size(), 12u);
  int rotational = 0, linear = 0, hollow = 0;
  for (const auto& o : objects) {
    rotational += o.truth.category == "rotational";
    linear += o.truth.category == "linear";
    hollow += o.truth.hollow;
    ASSERT_TRUE(o.truth.axis) << o.name;
    EXPECT_NEAR(o.truth.axis->direction.norm(), 1.0, 1e-12);
    EXPECT_GE(o.truth.profile.size(), 3u) << o.name;
    EXPECT_GT(o.truth.graspable_width, 0.0) << o.name;
    EXPECT_GT(o.truth.volume, 0.0) << o.name;
  }
  EXPECT_GE(rotational, 6);
  EXPECT_GE(linear, 4);
  EXPECT_GE(hollow, 4);  // mug, cup, bowl, roll
}

TEST(HouseholdDataset, ObjectsAreClosedAndMatchAnalyticVolumesAfterTheAssimpRoundTrip) {
  const fs::path cache = fs::temp_directory_path() / "symgrasp_test_household";
  fs::remove_all(cache);
  for (auto o : io::load_household_dataset(household_manifest())) {
    const io::NormalizedMesh m = io::load_object_mesh(o, cache);
    ASSERT_TRUE(fs::exists(o.mesh_path)) << o.name;  // written as a file, read back through assimp
    const MeshTopology t = mesh_topology(m.mesh);
    EXPECT_TRUE(t.watertight()) << o.name;
    EXPECT_TRUE(t.oriented()) << o.name;
    EXPECT_EQ(t.euler_characteristic(), o.name == "toilet_paper_roll" ? 0 : 2) << o.name;
    const double volume = signed_volume(m.mesh), area = surface_area(m.mesh);
    EXPECT_NEAR(volume / o.truth.volume, 1.0, 0.01) << o.name;
    EXPECT_NEAR(area / o.truth.area, 1.0, 0.01) << o.name;
    // The ground truth is in the object frame: the file round trip moved nothing.
    const Box3 box = bounding_box(m.mesh.vertices);
    EXPECT_NEAR(box.min.z(), 0.0, 1e-9) << o.name;
    EXPECT_NEAR(box.center().head<2>().norm(), 0.0, 1e-6) << o.name;
    const Mesh exact = io::build_procedural_mesh(o);
    EXPECT_NEAR((bounding_box(exact.vertices).extents() - box.extents()).norm(), 0.0, 1e-6) << o.name;
    if (o.truth.category == "rotational") {
      // Every vertex of a solid of revolution lies at a profile radius from the axis.
      const Line& axis = *o.truth.axis;
      double r_max = 0;
      for (const Vec2& p : o.truth.profile) r_max = std::max(r_max, p.x());
      for (const Vec3& v : m.mesh.vertices) ASSERT_LE(axis.distance(v), r_max + 1e-6) << o.name;
    }
  }
}

TEST(HouseholdDataset, BadManifestsNameFileAndKey) {
  const fs::path d = fs::temp_directory_path() / "symgrasp_test_bad_manifest";
  fs::create_directories(d);
  const fs::path p = d / "bad.yaml";
  {
    std::ofstream out(p);
    out << "objects:\n  - name: cup\n    category: rotational\n    graspable_width: 0.01\n"
           "    revolve: {profile: [[0, 0], [0.03, 0.1], [0.03, 0]]}\n";  // clockwise
  }
  try {
    io::load_household_dataset(p);
    FAIL() << "clockwise profile accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string() + ":5:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("counter-clockwise"), std::string::npos) << msg;
  }
}

TEST(YcbDataset, EveryManifestMeshLoadsWithTheManifestSize) {
  const fs::path folder = SYMGRASP_SHARED_MESHES;
  if (!fs::exists(folder / "MANIFEST.yaml")) GTEST_SKIP() << "no shared meshes at " << folder << ": skipped";
  const auto objects = io::load_ycb_dataset(folder);
  EXPECT_EQ(objects.size(), 22u);
  for (auto o : objects) {
    const io::NormalizedMesh m = io::load_object_mesh(o, fs::temp_directory_path());
    ASSERT_TRUE(o.expected_extents) << o.name;
    const Vec3 ext = bounding_box(m.mesh.vertices).extents();
    // The manifest's extents are rounded to 1 µm.
    EXPECT_NEAR((ext - *o.expected_extents).cwiseAbs().maxCoeff(), 0.0, 2e-6) << o.name;
    EXPECT_NEAR(bounding_box(m.mesh.vertices).min.z(), 0.0, 1e-12) << o.name;
    // The manifest counts the file's own vertex indices as watertight. Importing splits them
    // along UV seams; welding by position restores exactly that topology wherever no two
    // vertices of the file share a position (some scans have such pinches: left out here).
    if (o.name != "robosuite_bottle" && !has_coincident_vertices(o.mesh_path)) {
      EXPECT_TRUE(mesh_topology(m.mesh).watertight()) << o.name;
    }
  }
}

// A revolved profile is hollow when it never touches the axis (a roll) or some horizontal line
// crosses its off-axis edges twice (a cup's inner wall); a solid of revolution is not. The ground
// truth profile rests on z = 0 like the mesh.
TEST(HouseholdDataset, HollownessOfRevolvedProfiles) {
  const fs::path d = fs::temp_directory_path() / "symgrasp_test_hollowness";
  fs::create_directories(d);
  const fs::path p = d / "shapes.yaml";
  {
    std::ofstream out(p);
    out << "objects:\n"
           "  - {name: can, category: rotational, graspable_width: 0.06,\n"
           "     revolve: {profile: [[0, 0.02], [0.03, 0.02], [0.03, 0.12], [0, 0.12]]}}\n"
           "  - {name: roll, category: rotational, graspable_width: 0.01,\n"
           "     revolve: {profile: [[0.02, 0.02], [0.03, 0.02], [0.03, 0.12], [0.02, 0.12]]}}\n"
           "  - {name: cup, category: rotational, graspable_width: 0.005,\n"
           "     revolve: {profile: [[0, 0.02], [0.04, 0.02], [0.04, 0.1], [0.035, 0.1], [0.035, 0.03], [0, 0.03]]}}\n"
           "  - {name: ball, category: rotational, graspable_width: 0.05, spheroid: {radius: 0.03, half_height: 0.03}}\n";
  }
  const std::vector<io::ObjectSpec> objects = io::load_household_dataset(p);
  ASSERT_EQ(objects.size(), 4u);
  EXPECT_FALSE(objects[0].truth.hollow);
  EXPECT_TRUE(objects[1].truth.hollow);
  EXPECT_TRUE(objects[2].truth.hollow);
  EXPECT_FALSE(objects[3].truth.hollow);
  for (const io::ObjectSpec& o : objects) {
    double lowest = 1e9;
    for (const Vec2& q : o.truth.profile) lowest = std::min(lowest, q.y());
    EXPECT_EQ(lowest, 0.0) << o.name;
  }
  EXPECT_NEAR(objects[0].truth.volume, kPi * 0.03 * 0.03 * 0.1, 1e-12);
  EXPECT_NEAR(objects[3].truth.volume, 4.0 / 3.0 * kPi * 0.03 * 0.03 * 0.03, 1e-12);
}

