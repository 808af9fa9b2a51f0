#include <gtest/gtest.h>

#include <fstream>

#include "io/io.hpp"

using namespace symgrasp;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("symgrasp_test_io_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

// A box 20 x 100 x 40 (x, y, z) in the given units, offset from the origin.
Mesh offset_box(double scale) {
  Mesh m = make_extruded_polygon({{0, 0}, {0.02, 0}, {0.02, 0.1}, {0, 0.1}}, 0.04);
  for (Vec3& v : m.vertices) v = (v + Vec3(0.3, -0.2, 0.05)) * scale;
  return m;
}

// Base64 for a glTF data URI.
std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8 | (unsigned char)bytes[i + 2];
    out += {t[n >> 18 & 63], t[n >> 12 & 63], t[n >> 6 & 63], t[n & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned n = (unsigned char)bytes[i] << 16;
    out += {t[n >> 18 & 63], t[n >> 12 & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned n = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8;
    out += {t[n >> 18 & 63], t[n >> 12 & 63], t[n >> 6 & 63], '='};
  }
  return out;
}

// A glTF 2.0 file holding `m` (positions float32, indices uint32) in one embedded buffer.
std::string gltf_of(const Mesh& m) {
  std::string bin;
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const Vec3& v : m.vertices) {
    for (int k = 0; k < 3; ++k) {
      const float f = float(v[k]);
      bin.append(reinterpret_cast<const char*>(&f), 4);
    }
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const std::size_t pos_bytes = bin.size();
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = std::uint32_t(f[k]);
      bin.append(reinterpret_cast<const char*>(&i), 4);
    }
  char buf[2048];
  std::snprintf(buf, sizeof buf,
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
      R"("buffers":[{"byteLength":%zu,"uri":"data:application/octet-stream;base64,%s"}],)"
      R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":%zu},{"buffer":0,"byteOffset":%zu,"byteLength":%zu}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":%zu,"type":"VEC3","min":[%g,%g,%g],"max":[%g,%g,%g]},)"
      R"({"bufferView":1,"componentType":5125,"count":%zu,"type":"SCALAR"}]})",
      bin.size(), "%s", pos_bytes, pos_bytes, bin.size() - pos_bytes, m.vertices.size(), lo.x(), lo.y(), lo.z(),
      hi.x(), hi.y(), hi.z(), m.faces.size() * 3);
  std::string json(buf);
  json.replace(json.find("%s"), 2, base64(bin));
  return json;
}

}  // namespace

TEST(MeshImport, MillimetresAndMetresLoadToTheSameSize) {
  const fs::path d = temp_dir("units");
  io::write_obj(offset_box(1.0), d / "box_m.obj");
  io::write_obj(offset_box(1000.0), d / "box_mm.obj");
  io::MeshImportOptions m_opts, mm_opts, auto_opts;
  m_opts.units = io::LengthUnit::kMetre;
  mm_opts.units = io::LengthUnit::kMillimetre;
  const auto a = io::load_mesh(d / "box_m.obj", m_opts);
  const auto b = io::load_mesh(d / "box_mm.obj", mm_opts);
  const auto c = io::load_mesh(d / "box_mm.obj", auto_opts);  // auto: 100 units -> millimetres
  const Vec3 ea = bounding_box(a.mesh.vertices).extents();
  EXPECT_NEAR((ea - Vec3(0.02, 0.1, 0.04)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((bounding_box(b.mesh.vertices).extents() - ea).norm(), 0.0, 1e-6);
  EXPECT_NEAR((bounding_box(c.mesh.vertices).extents() - ea).norm(), 0.0, 1e-6);
  EXPECT_EQ(c.units_used, io::LengthUnit::kMillimetre);
  EXPECT_FALSE(c.warnings.empty());  // a guess is announced
  // Normalized: resting on z = 0, centred in x-y.
  const Box3 box = bounding_box(b.mesh.vertices);
  EXPECT_NEAR(box.min.z(), 0.0, 1e-9);
  EXPECT_NEAR(box.center().x(), 0.0, 1e-9);
  EXPECT_NEAR(box.center().y(), 0.0, 1e-9);
}

TEST(MeshImport, YUpGltfComesOutZUpRestingOnTheTable) {
  const fs::path d = temp_dir("gltf");
  // Y-up content: a box 20 x 100 x 40 whose 100 mm side is "up" (glTF's +y).
  Mesh m = make_extruded_polygon({{0, 0}, {0.02, 0}, {0.02, 0.1}, {0, 0.1}}, 0.04);
  for (Vec3& v : m.vertices) v += Vec3(0.1, -0.03, 0.2);
  write_text(d / "box.gltf", gltf_of(m));
  const auto n = io::load_mesh(d / "box.gltf", {});  // up: auto -> y for glTF
  const Box3 box = bounding_box(n.mesh.vertices);
  EXPECT_NEAR(box.extents().z(), 0.1, 1e-6);  // the file's y is our z
  EXPECT_NEAR(box.extents().x(), 0.02, 1e-6);
  EXPECT_NEAR(box.extents().y(), 0.04, 1e-6);
  EXPECT_NEAR(box.min.z(), 0.0, 1e-9);
  EXPECT_GT(signed_volume(n.mesh), 0.0);  // a rotation, not a mirror: still outward-facing
}

TEST(MeshImport, ZUpColladaComesOutZUp) {
  const fs::path d = temp_dir("dae");
  // A tetrahedron 30 mm wide and 90 mm tall in z, declared Z_UP. assimp converts Collada to
  // Y-up; up: auto (y for .dae) brings it back to z.
  const std::string dae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="12">0 0 0 0.03 0 0 0 0.03 0 0.01 0.01 0.09</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/><p>0 2 1 0 1 3 1 2 3 0 3 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>)";
  write_text(d / "tet.dae", dae);
  const auto n = io::load_mesh(d / "tet.dae", {});
  const Box3 box = bounding_box(n.mesh.vertices);
  EXPECT_NEAR(box.extents().z(), 0.09, 1e-6);
  EXPECT_NEAR(box.min.z(), 0.0, 1e-9);
  EXPECT_TRUE(mesh_topology(n.mesh).watertight());
}

TEST(MeshImport, StlPlyAndOffLoadTheSameClosedBox) {
  // One box in three more formats, written by hand: each must load closed with the same volume.
  const fs::path d = temp_dir("formats");
  const Mesh box = offset_box(1.0);
  std::string stl = "solid box\n", ply, off;
  for (const auto& f : box.faces) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = box.vertices[f[k]];
      stl += "vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
    }
    stl += "endloop\nendfacet\n";
  }
  stl += "endsolid box\n";
  std::string verts, faces;
  for (const Vec3& v : box.vertices) verts += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (const auto& f : box.faces) faces += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  ply = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(box.vertices.size()) +
        "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(box.faces.size()) +
        "\nproperty list uchar int vertex_indices\nend_header\n" + verts + faces;
  off = "OFF\n" + std::to_string(box.vertices.size()) + " " + std::to_string(box.faces.size()) + " 0\n" + verts + faces;
  write_text(d / "box.stl", stl);
  write_text(d / "box.ply", ply);
  write_text(d / "box.off", off);
  io::MeshImportOptions opts;
  opts.units = io::LengthUnit::kMetre;
  for (const char* name : {"box.stl", "box.ply", "box.off"}) {
    const auto m = io::load_mesh(d / name, opts);
    EXPECT_TRUE(mesh_topology(m.mesh).watertight()) << name;  // STL has no shared vertices: the weld makes it so
    EXPECT_NEAR(signed_volume(m.mesh), 0.02 * 0.1 * 0.04, 1e-9) << name;
  }
}

TEST(MeshImport, BrokenFilesAreRefusedNamingTheFile) {
  const fs::path d = temp_dir("broken");
  auto expect_error = [](const fs::path& p, const std::string& fragment) {
    try {
      io::load_mesh(p, {});
      ADD_FAILURE() << p << " loaded";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
  };
  expect_error(d / "missing.obj", "not found");
  write_text(d / "empty.obj", "");
  expect_error(d / "empty.obj", "empty");
  write_text(d / "garbage.obj", "this is not\nan obj file at all\n\x01\x02\x03");
  expect_error(d / "garbage.obj", "");
  write_text(d / "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_error(d / "nan.obj", "NaN");
  write_text(d / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  expect_error(d / "flat.obj", "degenerate");
  write_text(d / "mesh.xyz123", "1 2 3");
  expect_error(d / "mesh.xyz123", "unsupported");
  expect_error(d, "not a regular file");
}
