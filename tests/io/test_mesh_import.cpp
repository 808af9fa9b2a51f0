#include <gtest/gtest.h>

#include <fstream>

#include "io/io.hpp"
#include "io/ply_format.hpp"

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

// ---------------------------------------------------------------------------------------------
// The one PLY header parser (io/ply_format.hpp), in the mesh pre-check's strict reading and the
// cloud reader's tolerant one.

namespace {
std::string error_of_header(const std::string& bytes, io::ply::PlyReading reading) {
  try {
    io::ply::read_ply_header(bytes, "h.ply", reading);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(PlyFormat, EveryTypeNameRoundTripsWithItsSizeAndRange) {
  using io::ply::PlyType;
  for (PlyType t : {PlyType::kInt8, PlyType::kUInt8, PlyType::kInt16, PlyType::kUInt16, PlyType::kInt32,
                    PlyType::kUInt32, PlyType::kFloat32, PlyType::kFloat64}) {
    PlyType back = PlyType::kFloat64;
    ASSERT_TRUE(io::ply::ply_type(io::ply::ply_name(t), back)) << io::ply::ply_name(t);
    EXPECT_EQ(back, t);
    if (io::ply::ply_integer(t))  // an integer type's range is what its bytes hold
      EXPECT_EQ(double(io::ply::ply_max(t)) - double(io::ply::ply_min(t)) + 1, std::ldexp(1.0, 8 * int(io::ply::ply_size(t))));
  }
  io::ply::PlyType t;
  EXPECT_TRUE(io::ply::ply_type("float64", t) && t == io::ply::PlyType::kFloat64);
  EXPECT_TRUE(io::ply::ply_type("uint8", t) && t == io::ply::PlyType::kUInt8);
  EXPECT_FALSE(io::ply::ply_type("int64", t));
  EXPECT_FALSE(io::ply::ply_type("list", t));
}

TEST(PlyFormat, BinaryReaderDecodesBothByteOrdersToTheSameValues) {
  using io::ply::PlyType;
  const std::string le("\x01\x00\xfe\xff\x00\x00\xc0\x3f\x00\x00\x00\x00\x00\x00\xf0\xbf\xff", 17);
  std::string be;
  for (const auto& [at, n] : {std::pair<int, int>{0, 2}, {2, 2}, {4, 4}, {8, 8}, {16, 1}})
    be += std::string(le.rbegin() + (17 - at - n), le.rbegin() + (17 - at));
  io::ply::BinaryReader a(le, false), b(be, true);
  const PlyType types[] = {PlyType::kUInt16, PlyType::kInt16, PlyType::kFloat32, PlyType::kFloat64, PlyType::kInt8};
  const double expected[] = {1.0, -2.0, 1.5, -1.0, -1.0};
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(a.has(io::ply::ply_size(types[k])));
    EXPECT_EQ(a.real(types[k]), expected[k]) << k;
    EXPECT_EQ(b.real(types[k]), expected[k]) << k;
  }
  EXPECT_EQ(a.remaining(), 0u);
  EXPECT_FALSE(b.has(1));
}

TEST(PlyFormat, StrictHeaderGivesElementsPropertiesAndWhereTheBodyStarts) {
  const std::string header = "ply\r\nformat binary_big_endian 1.0\ncomment x\nelement vertex 8\nproperty float x\n"
                             "property\tdouble y\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  const io::ply::PlyHeader h = io::ply::read_ply_header(header + "BODY", "h.ply", io::ply::PlyReading::kStrict);
  EXPECT_EQ(h.format, "binary_big_endian");
  ASSERT_EQ(h.elements.size(), 2u);
  EXPECT_EQ(h.elements[0].name, "vertex");
  EXPECT_EQ(h.elements[0].count, 8u);
  EXPECT_EQ(h.elements[0].line, 4u);
  ASSERT_EQ(h.elements[0].properties.size(), 2u);
  EXPECT_EQ(h.elements[0].properties[1].name, "y");
  EXPECT_EQ(h.elements[0].properties[1].type, io::ply::PlyType::kFloat64);
  ASSERT_EQ(h.elements[1].properties.size(), 1u);
  EXPECT_TRUE(h.elements[1].properties[0].list);
  EXPECT_EQ(h.elements[1].properties[0].count_type, io::ply::PlyType::kUInt8);
  EXPECT_EQ(h.elements[1].properties[0].type, io::ply::PlyType::kInt32);
  EXPECT_EQ(h.body, header.size());
  EXPECT_EQ(h.body_line, 10u);
}

TEST(PlyFormat, StrictAndTolerantReadingsDifferAsTheirReadersDo) {
  using io::ply::PlyReading;
  // What the strict reading refuses, naming the line, the tolerant one passes over.
  const std::string loose = "ply extra\nformat ascii 2.0\nunknown words\nproperty float q\nelement vertex 3 more\n"
                            "property float x y\nelement face 1\nproperty list uchar int vertex_indices\nend_header now\n";
  EXPECT_NE(error_of_header(loose, PlyReading::kStrict).find("the first line must be 'ply'"), std::string::npos);
  const io::ply::PlyHeader h = io::ply::read_ply_header(loose, "h.ply", PlyReading::kTolerant);
  EXPECT_EQ(h.format, "ascii");
  ASSERT_EQ(h.elements.size(), 2u);
  EXPECT_EQ(h.elements[0].count, 3u);
  ASSERT_EQ(h.elements[0].properties.size(), 1u);  // a vertex property; the face's list is not read
  EXPECT_EQ(h.elements[0].properties[0].name, "x");
  EXPECT_TRUE(h.elements[1].properties.empty());
  EXPECT_EQ(h.body, loose.size());
  // Each reading's own refusals, in its own words.
  const std::string base = "ply\nformat ascii 1.0\n";
  EXPECT_EQ(error_of_header(base + "unknown\nend_header\n", PlyReading::kStrict), "h.ply:3: 'unknown' is not a PLY header keyword");
  EXPECT_EQ(error_of_header(base + "element vertex +3\nend_header\n", PlyReading::kTolerant),
            "h.ply: element 'vertex' has no valid count ('+3')");
  EXPECT_EQ(error_of_header(base + "element vertex 3\nproperty list uchar int x\nend_header\n", PlyReading::kTolerant),
            "h.ply: list properties in the vertex element are not supported");
  EXPECT_EQ(error_of_header(base + "element vertex 1\n", PlyReading::kStrict),
            "h.ply: the PLY header has no 'end_header' line (truncated, or not a PLY file)");
  EXPECT_EQ(error_of_header(base + "element vertex 1\n", PlyReading::kTolerant),
            "h.ply: the PLY header has no 'end_header' line (truncated?)");
  EXPECT_EQ(error_of_header("ply\nelement vertex 1\nbinary\x01\n", PlyReading::kStrict),
            "h.ply:3: binary bytes inside the PLY header (is 'end_header' missing?)");
  EXPECT_EQ(error_of_header("ply\nelement v 1\nelement v 2\nend_header\n", PlyReading::kStrict),
            "h.ply:3: element 'v' is declared twice");
  EXPECT_EQ(error_of_header("plx\n", PlyReading::kTolerant), "h.ply: not a PLY file (no 'ply' magic)");
  std::size_t n = 0;
  EXPECT_TRUE(io::ply::parse_decimal_count("0042", n) && n == 42);
  for (const char* bad : {"", "-1", "+3", "1e3", "12abc", "12345678901234567890"})
    EXPECT_FALSE(io::ply::parse_decimal_count(bad, n)) << bad;
}

