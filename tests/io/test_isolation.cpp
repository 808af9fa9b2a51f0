// The isolated importer: every way the helper can fail becomes an InputError naming the file, and
// assimp inside it opens nothing outside the mesh's folder.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstring>
#include <fstream>

#include "io/io.hpp"

using namespace symgrasp;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("symgrasp_test_isolation_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// One triangle (0,0,0), (5,0,0), (0,5,5) cm as glTF 2.0 with its buffer in `buffer_uri`; the
/// buffer's bytes are written to `buffer_file` unless it is empty.
fs::path write_gltf(const fs::path& dir, const std::string& buffer_uri, const fs::path& buffer_file) {
  const float v[9] = {0, 0, 0, 0.05f, 0, 0, 0, 0.05f, 0.05f};
  const std::uint16_t idx[4] = {0, 1, 2, 0};
  std::string bin(reinterpret_cast<const char*>(v), sizeof v);
  bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
  if (!buffer_file.empty()) {
    fs::create_directories(buffer_file.parent_path());
    std::ofstream(buffer_file, std::ios::binary) << bin;
  }
  const fs::path gltf = dir / "tri.gltf";
  std::ofstream(gltf) << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
"buffers":[{"uri":")" << buffer_uri << R"(","byteLength":44}],
"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[0.05,0.05,0.05]},
{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  return gltf;
}

std::string refusal(const fs::path& path, const io::ImportLimits& limits) {
  try {
    io::import_mesh_isolated(path, limits);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(IsolatedImport, AGltfWithItsBufferBesideItLoadsThroughTheHelper) {
  const fs::path d = scratch("ok");
  const fs::path gltf = write_gltf(d, "tri.bin", d / "tri.bin");
  const Mesh m = io::import_mesh(gltf);
  ASSERT_EQ(m.faces.size(), 1u);
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_NEAR((m.vertices[1] - m.vertices[0]).norm(), 0.05, 1e-6);
}

// Each failure of the helper (the test hook provokes it) is a refusal naming the file.
TEST(IsolatedImport, CrashAbortHangSpinAndMemoryAreRefusalsNamingTheFile) {
  const fs::path d = scratch("faults");
  const fs::path gltf = write_gltf(d, "tri.bin", d / "tri.bin");
  io::ImportLimits limits;
  limits.wall_seconds = 3;
  limits.cpu_seconds = 1;
  limits.memory_bytes = std::uintmax_t(512) << 20;
  const struct {
    const char* fault;
    const char* message;
  } cases[] = {{"crash", "the importer crashed (signal 11"}, {"abort", "the importer crashed (signal 6"},
               {"hang", "the importer timed out after 3 s"}, {"spin", "the importer exceeded its CPU time"},
               {"allocate", "the importer exceeded 0.537 GB of memory"}};
  for (const auto& c : cases) {
    io::ImportLimits l = limits;
    l.test_fault = c.fault;
    if (std::string(c.fault) != "spin") l.cpu_seconds = 5;  // touching 512 MiB of pages takes CPU time too
    const auto start = std::chrono::steady_clock::now();
    const std::string message = refusal(gltf, l);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(message.find(gltf.string()), std::string::npos) << c.fault << ": " << message;
#if !defined(__SANITIZE_ADDRESS__)
    EXPECT_NE(message.find(c.message), std::string::npos) << c.fault << ": " << message;
#endif
    EXPECT_LT(seconds, 10.0) << c.fault;  // bounded by the limits, not by the fault
  }
}

// The IOSystem is the only door: a buffer outside the mesh's folder is refused by name, and a FIFO
// (which would block any reader that opened it) is refused without being read.
TEST(IsolatedImport, ReferencesOutsideTheFolderAndSpecialFilesAreRefused) {
  const fs::path d = scratch("refs");
  const fs::path meshes = d / "meshes";
  fs::create_directories(meshes);
  write_gltf(meshes, "../outside/tri.bin", d / "outside" / "tri.bin");
  std::string m = refusal(meshes / "tri.gltf", io::import_limits());
  EXPECT_NE(m.find("'../outside/tri.bin'"), std::string::npos) << m;
  EXPECT_NE(m.find("outside the mesh's folder"), std::string::npos) << m;
  // Absolute and many-level climbs are the same refusal.
  write_gltf(meshes, "../../../../../../../../etc/passwd", "");
  m = refusal(meshes / "tri.gltf", io::import_limits());
  EXPECT_NE(m.find("outside the mesh's folder"), std::string::npos) << m;
  // A FIFO outside (never opened: the test would block if it were) and one inside (refused).
  ASSERT_EQ(::mkfifo((d / "fifo.bin").c_str(), 0600), 0);
  write_gltf(meshes, "../fifo.bin", "");
  m = refusal(meshes / "tri.gltf", io::import_limits());
  EXPECT_NE(m.find("outside the mesh's folder"), std::string::npos) << m;
  ASSERT_EQ(::mkfifo((meshes / "fifo.bin").c_str(), 0600), 0);
  write_gltf(meshes, "fifo.bin", "");
  m = refusal(meshes / "tri.gltf", io::import_limits());
  EXPECT_NE(m.find("not a regular file"), std::string::npos) << m;
  // A link inside the folder pointing outside is outside.
  fs::create_symlink(d / "outside" / "tri.bin", meshes / "link.bin");
  write_gltf(meshes, "link.bin", "");
  m = refusal(meshes / "tri.gltf", io::import_limits());
  EXPECT_NE(m.find("outside the mesh's folder"), std::string::npos) << m;
}

// DirectX .x with a normal index of 10^8: assimp 5.2.5 dies of SIGSEGV; here it is a refusal.
TEST(IsolatedImport, AnAssimpCrashOnAMalformedFileIsARefusal) {
  const fs::path d = scratch("x");
  const fs::path x = d / "bad.x";
  std::ofstream(x) << "xof 0303txt 0032\nMesh m {\n 3;\n 0;0;0;, 0.05;0;0;, 0;0.05;0.05;;\n 1;\n 3;0,1,2;;\n"
                      " MeshNormals {\n  1;\n  0;0;1;;\n  1;\n  3;100000000,0,0;;\n }\n}\n";
  const std::string m = refusal(x, io::import_limits());
  EXPECT_NE(m.find(x.string()), std::string::npos) << m;
  EXPECT_NE(m.find("importer"), std::string::npos) << m;
}

TEST(IsolatedImport, TheAnswerRoundTripsAndMalformedAnswersAreRefused) {
  Mesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0.5)};
  mesh.faces = {Eigen::Vector3i(0, 1, 2)};
  const std::string bytes = io::encode_mesh(mesh);
  const Mesh back = io::decode_mesh(bytes, "x");
  EXPECT_EQ(back.vertices, mesh.vertices);
  EXPECT_EQ(back.faces, mesh.faces);
  EXPECT_THROW(io::decode_mesh(bytes.substr(0, bytes.size() - 1), "x"), InputError);
  std::string bad_index = bytes;
  const std::int32_t nine = 9;
  std::memcpy(bad_index.data() + bad_index.size() - 4, &nine, 4);
  EXPECT_THROW(io::decode_mesh(bad_index, "x"), InputError);
}

// The glTF / GLB / Collada pre-check: valid files pass, every announced count, offset, stride and
// index that the bytes do not back is refused naming the element.
namespace {

std::string triangle_bin() {
  const float v[9] = {0, 0, 0, 0.05f, 0, 0, 0, 0.05f, 0.05f};
  const std::uint16_t idx[4] = {0, 1, 2, 0};
  std::string bin(reinterpret_cast<const char*>(v), sizeof v);
  bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
  return bin;
}

std::string gltf_json(const std::string& buffer, const std::string& view1 = "{\"buffer\":0,\"byteOffset\":36,\"byteLength\":6}",
                      int index_count = 3) {
  return R"({"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"buffers":[)" +
         buffer + R"(],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},)" + view1 +
         R"(],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},{"bufferView":1,"componentType":5123,"count":)" +
         std::to_string(index_count) + R"(,"type":"SCALAR"}]})";
}

std::string check_message(const std::string& bytes, const std::string& ext, const fs::path& folder = fs::temp_directory_path()) {
  try {
    io::check_scene_file(bytes, ext, "f" + ext, folder, 1 << 20);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string glb_of(std::string json, const std::string& bin) {
  while (json.size() % 4) json += ' ';
  std::string out = "glTF";
  auto u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  u32(2);
  u32(std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  u32(std::uint32_t(json.size()));
  out += "JSON" + json;
  u32(std::uint32_t(bin.size()));
  out += std::string("BIN\0", 4) + bin;
  return out;
}

const char* kDaeHead = R"(<?xml version="1.0"?><COLLADA version="1.4.1"><library_geometries><geometry id="g"><mesh>)";
std::string dae(const std::string& stride, const std::string& p, const std::string& count = "9") {
  return std::string(kDaeHead) + R"(<source id="s"><float_array id="a" count=")" + count +
         R"(">0 0 0 0.05 0 0 0 0.05 0.05</float_array><technique_common><accessor source="#a" count="3" stride=")" + stride +
         R"("><param name="X"/><param name="Y"/><param name="Z"/></accessor></technique_common></source><vertices id="v"><input semantic="POSITION" source="#s"/></vertices><triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>)" +
         p + "</p></triangles></mesh></geometry></library_geometries></COLLADA>";
}

}  // namespace

TEST(SceneCheck, ValidGltfGlbAndColladaPass) {
  const std::string bin = triangle_bin();
  const fs::path d = scratch("scene_ok");
  std::ofstream(d / "tri.bin", std::ios::binary) << bin;
  EXPECT_EQ(check_message(gltf_json(R"({"uri":"tri.bin","byteLength":44})"), ".gltf", d), "");
  EXPECT_EQ(check_message(gltf_json(R"({"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAzcxMPQAAAAAAAAAAAAAAAM3MTD3NzEw9AAABAAIAAAA=","byteLength":44})"), ".gltf"), "");
  EXPECT_EQ(check_message(glb_of(gltf_json(R"({"byteLength":44})"), bin), ".glb"), "");
  EXPECT_EQ(check_message(dae("3", "0 1 2"), ".dae"), "");
}

TEST(SceneCheck, CountsOffsetsStridesAndIndicesTheBytesDoNotBackAreRefused) {
  const std::string bin = triangle_bin();
  const std::string buffer = R"({"byteLength":44})";
  // A view past its buffer, an accessor past its view, an index past the positions.
  EXPECT_NE(check_message(glb_of(gltf_json(buffer, R"({"buffer":0,"byteOffset":36,"byteLength":600})"), bin), ".glb")
                .find("bufferViews[1]: bytes 36..636 lie outside buffer 0"), std::string::npos);
  EXPECT_NE(check_message(glb_of(gltf_json(buffer, R"({"buffer":0,"byteOffset":36,"byteLength":6})", 4), bin), ".glb")
                .find("accessors[1]: 4 elements"), std::string::npos);
  std::string bad_index = bin;
  const std::uint16_t seven = 7;
  std::memcpy(bad_index.data() + 38, &seven, 2);
  EXPECT_NE(check_message(glb_of(gltf_json(buffer), bad_index), ".glb").find("index 1 of 3 is 7, but there are 3 positions"),
            std::string::npos);
  // A GLB whose header lies about its length; a buffer claiming more bytes than it has.
  std::string glb = glb_of(gltf_json(buffer), bin);
  glb[8] = char(glb[8] + 4);
  EXPECT_NE(check_message(glb, ".glb").find("the GLB header says"), std::string::npos);
  EXPECT_NE(check_message(glb_of(gltf_json(R"({"byteLength":4400})"), bin), ".glb").find("byteLength 4400 but 44 bytes present"),
            std::string::npos);
  // Collada: the stride that read past the array, the index that allocated without bound, a count that lies.
  EXPECT_NE(check_message(dae("65536", "0 1 2"), ".dae").find("do not fit the array's 9 values"), std::string::npos);
  EXPECT_NE(check_message(dae("3", "0 1e30 2"), ".dae").find("index '1e30' is not a whole number below 3"), std::string::npos);
  EXPECT_NE(check_message(dae("3", "0 1 2", "900"), ".dae").find("count=\"900\" but 9 values"), std::string::npos);
  EXPECT_NE(check_message(dae("3", "0 1"), ".dae").find("needs 3 indices"), std::string::npos);
  EXPECT_NE(check_message("<COLLADA><unclosed>", ".dae").find("not valid XML"), std::string::npos);
}
