#include <gtest/gtest.h>

#include <fstream>

#include "io/io.hpp"

using namespace symgrasp;
namespace fs = std::filesystem;

namespace {
fs::path dir() {
  const fs::path d = fs::temp_directory_path() / "symgrasp_test_clouds";
  fs::create_directories(d);
  return d;
}
fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = dir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}
std::string error_of(const fs::path& p) {
  try {
    io::read_cloud(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Clouds, BinaryPlyRoundTripKeepsPointsAndNormals) {
  Cloud c;
  for (int i = 0; i < 50; ++i) {
    c.points.emplace_back(0.01 * i, -0.02 * (i % 7), 0.5 + 0.001 * (i % 3));
    c.normals.push_back(Vec3(1, i, 2).normalized());
  }
  io::write_cloud_ply(c, dir() / "roundtrip.ply");
  const Cloud back = io::read_cloud(dir() / "roundtrip.ply");
  ASSERT_EQ(back.size(), c.size());
  ASSERT_TRUE(back.has_normals());
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_NEAR((back.points[i] - c.points[i]).norm(), 0.0, 1e-6);  // float32 on disk
    EXPECT_NEAR((back.normals[i] - c.normals[i]).norm(), 0.0, 1e-6);
  }
}

TEST(Clouds, AsciiPlyPcdAndTextReadTheSamePoints) {
  // Three points that span a plane (read_cloud refuses clouds on one line).
  const std::string pts = "0.1 0.2 0.3\n0.4 0.5 0.6\n0.7 0.8 0.95\n";
  const auto ply = io::read_cloud(write("a.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                                 "property float y\nproperty float z\nend_header\n" + pts));
  const auto pcd = io::read_cloud(write("a.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                                 "COUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n" + pts));
  const auto txt = io::read_cloud(write("a.txt", "# x y z\n" + pts));
  const auto csv = io::read_cloud(write("a.csv", "x,y,z\n0.1,0.2,0.3\n0.4,0.5,0.6\n0.7,0.8,0.95\n"));
  for (const Cloud* c : {&ply, &pcd, &txt, &csv}) {
    ASSERT_EQ(c->size(), 3u);
    EXPECT_NEAR((c->points[2] - Vec3(0.7, 0.8, 0.95)).norm(), 0.0, 1e-6);
    EXPECT_FALSE(c->has_normals());
  }
}

TEST(Clouds, BinaryPcdWithNormalsAndNanPointsSkipped) {
  std::string data = "VERSION 0.7\nFIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\n"
                     "COUNT 1 1 1 1 1 1\nWIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA binary\n";
  const float rows[4][6] = {{1, 2, 3, 0, 0, 1}, {std::nanf(""), 0, 0, 0, 0, 1}, {1.1f, 2, 3, 0, 0, 1}, {1, 2.1f, 3, 0, 0, 1}};
  data.append(reinterpret_cast<const char*>(rows), sizeof rows);
  const Cloud c = io::read_cloud(write("b.pcd", data));
  ASSERT_EQ(c.size(), 3u);  // PCD marks missing points with NaN
  EXPECT_TRUE(c.has_normals());
  EXPECT_NEAR(c.normals[0].z(), 1.0, 1e-12);
}

TEST(Clouds, BadCloudsNameTheFileAndLine) {
  EXPECT_NE(error_of(write("empty.txt", "")).find("no points"), std::string::npos);
  const std::string two = error_of(write("two.txt", "1 2 3\n4 5\n"));
  EXPECT_NE(two.find("two.txt:2"), std::string::npos) << two;
  const std::string nan = error_of(write("nan.txt", "1 2 3\nnan 1 1\n"));
  EXPECT_NE(nan.find("nan.txt:2"), std::string::npos) << nan;
  EXPECT_NE(error_of(write("t.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
                                    "property float y\nproperty float z\nend_header\nabc")).find("truncated"),
            std::string::npos);
  EXPECT_NE(error_of(dir() / "missing.ply").find("not found"), std::string::npos);
  EXPECT_NE(error_of(write("c.obj", "v 1 2 3")).find("unsupported"), std::string::npos);
}

TEST(Clouds, MeshPlyReadsBackThroughAssimp) {
  const Mesh box = make_extruded_polygon({{0, 0}, {0.05, 0}, {0.05, 0.03}, {0, 0.03}}, 0.02);
  io::write_mesh_ply(box, dir() / "box_mesh.ply");
  io::MeshImportOptions o;
  o.units = io::LengthUnit::kMetre;
  const auto m = io::load_mesh(dir() / "box_mesh.ply", o);
  EXPECT_TRUE(mesh_topology(m.mesh).watertight());
  EXPECT_NEAR(signed_volume(m.mesh), 0.05 * 0.03 * 0.02, 1e-9);
}
