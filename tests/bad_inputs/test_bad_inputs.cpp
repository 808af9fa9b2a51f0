// The bad-input corpus (tests/bad_inputs/MANIFEST.yaml) against the bench CLI and the io API:
// every case ends with exactly its recorded outcome (exit 2 naming the input, a failed row with a
// reason, or a load with a warning), never with a crash, a hang, a sanitizer report or a silent
// wrong number. Isolation.* checks the reason for the mesh pre-check: Debian's assimp, on its own,
// crashes or hangs on the files the manifest says it does, and the pre-check refuses each of them.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "io/io.hpp"
#include "results/results.hpp"

namespace fs = std::filesystem;
using namespace symgrasp;
using results::Json;

namespace {

const fs::path kCorpus = fs::path(SYMGRASP_SOURCE_DIR) / "tests" / "bad_inputs";

struct Case {
  std::string name, kind, file, generate, expect, message, key, names, units, experiment, assimp, layer, note;
  long faces = -1;
  double volume_ml = std::nan(""), extent_mm = std::nan("");
};

std::vector<Case> load_manifest() {
  std::vector<Case> cases;
  const io::ConfigSection m = io::ConfigSection::load_file(kCorpus / "MANIFEST.yaml");
  for (const io::ConfigSection& c : m.list("cases", "the corpus")) {
    Case k;
    k.name = c.required_string("name", "case name");
    k.kind = c.required_string("kind", "what the input is", {"mesh", "config", "cloud"});
    k.file = c.required_string("file", "input file (relative), or the name a generator writes");
    k.generate = c.string("generate", "", "generator of a binary or large input");
    k.expect = c.required_string("expect", "outcome", {"exit2", "failed_row", "warning", "no_completion"});
    k.message = c.required_string("message", "text the error, reason or warning contains");
    k.key = c.string("key", "", "dotted config key the message names");
    k.names = c.string("names", "", "what the message names instead of the input's path");
    k.units = c.string("units", "m", "units of a mesh", {"auto", "mm", "cm", "m"});
    k.experiment = c.string("experiment", "dataset", "experiment loading a mesh", {"dataset", "simulate"});
    k.assimp = c.string("assimp", "", "raw assimp outcome", {"", "crash", "hang", "accepts", "error"});
    k.layer = c.string("layer", "io", "where an exit2 refusal comes from", {"io", "app"});
    k.faces = c.integer("faces", -1, "face count after loading", -1);
    k.volume_ml = c.number("volume_ml", std::nan(""), "volume after loading, ml");
    k.extent_mm = c.number("extent_mm", std::nan(""), "largest extent after loading, mm");
    k.note = c.string("note", "", "what the case is");
    cases.push_back(k);
  }
  m.check_no_unknown_keys();
  return cases;
}

const std::vector<Case>& corpus() {
  static const std::vector<Case> cases = load_manifest();
  return cases;
}

// ---------------------------------------------------------------------------------------------
// Generators of the binary and large inputs (written into a per-case temporary folder).

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

template <typename T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);  // x86-64: little endian
}

// The 20 x 30 x 40 mm box of the committed meshes: 8 vertices, 12 outward triangles (0-based).
const float kBoxV[8][3] = {{0, 0, 0}, {0.02f, 0, 0}, {0.02f, 0.03f, 0}, {0, 0.03f, 0},
                           {0, 0, 0.04f}, {0.02f, 0, 0.04f}, {0.02f, 0.03f, 0.04f}, {0, 0.03f, 0.04f}};
const int kBoxF[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                          {3, 7, 6}, {3, 6, 2}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};

std::string ply_mesh_header(std::size_t vertices, std::size_t faces) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string box_binary_ply() {
  std::string s = ply_mesh_header(8, 12);
  for (const auto& v : kBoxV)
    for (float c : v) put(s, c);
  for (const auto& f : kBoxF) {
    put(s, std::uint8_t(3));
    for (int i : f) put(s, std::int32_t(i));
  }
  return s;
}

std::string box_binary_stl() {
  std::string s(80, '\0');
  put(s, std::uint32_t(12));
  for (const auto& f : kBoxF) {
    for (int k = 0; k < 3; ++k) put(s, 0.0f);  // normal
    for (int i : f)
      for (float c : kBoxV[i]) put(s, c);
    put(s, std::uint16_t(0));
  }
  return s;
}

// A torus (R 50 mm, r 20 mm) of n x n quads split in two: 2 n² faces, closed and outward.
std::string torus_binary_ply(int n) {
  std::string s = ply_mesh_header(std::size_t(n) * n, 2 * std::size_t(n) * n);
  s.reserve(s.size() + std::size_t(n) * n * (12 + 26));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / n;
      put(s, float((0.05 + 0.02 * std::cos(v)) * std::cos(u)));
      put(s, float((0.05 + 0.02 * std::cos(v)) * std::sin(u)));
      put(s, float(0.02 * std::sin(v)));
    }
  auto id = [n](int i, int j) { return std::int32_t(((i + n) % n) * n + (j + n) % n); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const std::int32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      for (const std::array<std::int32_t, 3>& t : {std::array<std::int32_t, 3>{a, b, c}, std::array<std::int32_t, 3>{a, c, d}}) {
        put(s, std::uint8_t(3));
        for (std::int32_t k : t) put(s, k);
      }
    }
  return s;
}

std::string cloud_points_binary(int count) {
  std::string s;
  for (int i = 0; i < count; ++i) {
    const double a = 0.05 * i;
    put(s, float(0.35 - 0.04 * std::cos(a)));
    put(s, float(0.04 * std::sin(a)));
    put(s, float(0.02 + 0.0005 * i));
  }
  return s;
}

std::string cloud_ply_header(const std::string& count) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + count +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

std::string pcd_header(const std::string& size, const std::string& type, const std::string& points) {
  return "VERSION 0.7\nFIELDS x y z\nSIZE " + size + "\nTYPE " + type + "\nCOUNT 1 1 1\nWIDTH 40\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA binary\n";
}

const std::map<std::string, std::function<void(const fs::path&)>>& generators() {
  static const std::map<std::string, std::function<void(const fs::path&)>> g = {
      {"torus_2m_faces", [](const fs::path& p) { write_bytes(p, torus_binary_ply(1000)); }},
      {"box_binary_ply_cut",  // the face block cut after 5 of 12 faces
       [](const fs::path& p) { const std::string s = box_binary_ply(); write_bytes(p, s.substr(0, s.size() - 7 * 13)); }},
      {"ply_header_cut_binary",  // a binary PLY cut inside its header, then binary bytes
       [](const fs::path& p) {
         const std::string s = box_binary_ply();
         write_bytes(p, s.substr(0, s.find("element vertex")) + s.substr(s.find("end_header\n") + 11));
       }},
      {"box_binary_stl_cut",  // the last facet cut short
       [](const fs::path& p) { const std::string s = box_binary_stl(); write_bytes(p, s.substr(0, s.size() - 30)); }},
      {"obj_binary_garbage",  // an executable renamed to .obj
       [](const fs::path& p) { write_bytes(p, std::string("\x7f" "ELF\x02\x01\x01\0\0\0\0\0\0\0\0\0\x03\0>\0", 20) + "v 0 0 0\nf 1 1 1\n"); }},
      {"directory", [](const fs::path& p) { fs::create_directories(p); }},
      {"cloud_ply_cut",  // 120 vertices announced, 100 present
       [](const fs::path& p) { write_bytes(p, cloud_ply_header("120") + cloud_points_binary(100)); }},
      {"cloud_ply_huge_count",  // 2^62 vertices: count x 12 bytes overflows 64 bits
       [](const fs::path& p) { write_bytes(p, cloud_ply_header("4611686018427387904") + cloud_points_binary(40)); }},
      {"cloud_pcd_huge_points",  // points x 12 bytes wraps to 8 bytes
       [](const fs::path& p) { write_bytes(p, pcd_header("4 4 4", "F F F", "1537228672809129302") + cloud_points_binary(40)); }},
      {"cloud_pcd_uint64",  // 8-byte unsigned fields
       [](const fs::path& p) {
         std::string s = pcd_header("8 8 8", "U U U", "40");
         for (std::uint64_t i = 0; i < 40; ++i) { put(s, i); put(s, 7 * i); put(s, 13 * i); }
         write_bytes(p, s);
       }},
  };
  return g;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("symgrasp_bad_inputs_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The case's input file: committed, or generated into `dir`.
fs::path input_of(const Case& c, const fs::path& dir) {
  if (c.generate.empty()) return kCorpus / c.file;
  const auto it = generators().find(c.generate);
  if (it == generators().end()) throw std::runtime_error("no generator '" + c.generate + "'");
  const fs::path p = dir / c.file;
  it->second(p);
  return p;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct BenchRun {
  int code;       // exit status; -1 when killed by a signal
  int signal;     // the signal, 0 when it exited
  std::string output;
  double seconds = 0;           // wall time of the run
  long peak_rss_kb = 0;         // largest resident set of any process waited for so far (bench, its helper)
};

// bench ARGS under a wall-clock limit: a hang shows as exit status 124.
BenchRun bench(const std::string& args, const fs::path& log) {
  const std::string cmd = "timeout -k 5 240 " + std::string(SYMGRASP_BENCH_EXE) + " " + args + " > " + log.string() + " 2>&1";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rusage usage{};
  ::getrusage(RUSAGE_CHILDREN, &usage);  // ru_maxrss: the largest of every descendant reaped so far
  BenchRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, WIFSIGNALED(status) ? WTERMSIG(status) : 0, read(log),
             seconds, usage.ru_maxrss};
  // timeout(1) reports a child killed by a signal as 128 + signal.
  if (r.code > 128 && r.code < 128 + 64 && r.code != 124) r.signal = r.code - 128;
  return r;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// A "[warning] FILE: ..." log line that names the file and says `message`.
bool warned(const std::string& log, const fs::path& file, const std::string& message) {
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);)
    if (contains(line, "[warning] " + file.string() + ": ") && contains(line, message)) return true;
  return false;
}

// Never a crash, a hang or a sanitizer report, whatever the input.
void expect_clean(const BenchRun& r) {
  EXPECT_NE(r.code, 124) << "hang: still running after 240 s\n" << r.output;
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << "\n" << r.output;
  for (const char* s : {"AddressSanitizer", "LeakSanitizer", "runtime error:", "internal error"})
    EXPECT_FALSE(contains(r.output, s)) << s << "\n" << r.output;
#if !defined(__SANITIZE_ADDRESS__)
  // In the release build no input makes bench or its importer exceed 2 GB or 60 s (under ASan
  // only the outcome and the message are checked: its shadow memory and speed differ).
  EXPECT_LT(r.seconds, 60.0) << r.output;
  EXPECT_LT(r.peak_rss_kb, 2L * 1024 * 1024) << "peak resident set " << r.peak_rss_kb << " kB\n" << r.output;
#endif
}

std::string mesh_config(const Case& c, const fs::path& mesh) {
  std::string yaml = "experiment: " + c.experiment + "\nobjects:\n  - {name: bad_input, mesh: \"" + mesh.string() +
                     "\", units: " + c.units + "}\n";
  if (c.experiment == "dataset") yaml += "measure: {width_directions: 8}\n";
  else yaml += "locations: [C3]\noutputs: {figures: false, clouds: false}\n";
  return yaml;
}

// ctest names the tests by case; gtest prints parameters with this.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class Corpus : public ::testing::TestWithParam<Case> {};

TEST_P(Corpus, Bench) {
  const Case& c = GetParam();
  const fs::path dir = scratch(c.name);
  const fs::path input = input_of(c, dir);
  const fs::path out = dir / "out";
  BenchRun r{};
  if (c.kind == "cloud") {
    r = bench("complete --cloud " + input.string() + " --method superquadric --out " + out.string(), dir / "log.txt");
  } else {
    fs::path config = input;
    if (c.kind == "mesh") {
      config = dir / "config.yaml";
      write_bytes(config, mesh_config(c, input));
    }
    r = bench("run --config " + config.string() + " --threads 1 --out " + out.string(), dir / "log.txt");
  }
  SCOPED_TRACE(c.name + " (" + c.file + ")");
  expect_clean(r);
  EXPECT_TRUE(contains(r.output, c.message)) << "expected '" << c.message << "' in:\n" << r.output;
  if (c.expect == "exit2") {
    EXPECT_EQ(r.code, 2) << r.output;
    // The message names the input: the file (a config case: the config, and the key; or the
    // file the config refers to, `names`).
    EXPECT_TRUE(contains(r.output, c.names.empty() ? input.string() : c.names)) << r.output;
    if (!c.key.empty()) {
      EXPECT_TRUE(contains(r.output, "'" + c.key + "'")) << "key " << c.key << "\n" << r.output;
    }
    return;
  }
  if (c.expect == "no_completion") {
    // A cloud the method cannot complete: exit 4, the reason in parameters.json too.
    EXPECT_EQ(r.code, 4) << r.output;
    const Json params = Json::parse_file(out / "parameters.json");
    EXPECT_EQ(params.find("status")->as_string(), "failed");
    EXPECT_TRUE(contains(params.find("reason")->as_string(), c.message)) << params.dump();
    return;
  }
  ASSERT_EQ(r.code, 0) << r.output;
  if (c.kind == "cloud") {
    // It completes, with finite, positive half-axes, and the warning names the file.
    EXPECT_TRUE(warned(r.output, input, c.message)) << r.output;
    const Json params = Json::parse_file(out / "parameters.json");
    const Json* axes = params.find("superquadric")->find("half_axes_m");
    ASSERT_TRUE(axes && axes->is_array());
    for (const Json& a : axes->as_array()) EXPECT_TRUE(std::isfinite(a.as_number()) && a.as_number() > 0) << params.dump();
    return;
  }
  const Json doc = Json::parse_file(out / "results.json");
  const auto& records = doc.find("records")->as_array();
  ASSERT_FALSE(records.empty());
  if (c.expect == "failed_row") {
    bool found = false;
    for (const Json& rec : records)
      found |= rec.find("status")->as_string() == "failed" && contains(rec.find("reason")->as_string(), c.message);
    EXPECT_TRUE(found) << doc.dump();
    return;
  }
  // warning: the mesh loaded; the row is ok and carries the warning; the log names the file.
  EXPECT_TRUE(warned(r.output, input, c.message)) << r.output;
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].find("status")->as_string(), "ok") << doc.dump();
  const Json* warnings = records[0].find("warnings");
  ASSERT_TRUE(warnings && warnings->is_string()) << doc.dump();
  EXPECT_TRUE(contains(warnings->as_string(), c.message)) << warnings->as_string();
  if (c.faces >= 0) {
    EXPECT_EQ(records[0].find("faces")->as_number(), double(c.faces));
  }
  if (!std::isnan(c.volume_ml)) {
    EXPECT_NEAR(records[0].find("volume_ml")->as_number(), c.volume_ml, 1e-3 * c.volume_ml);
  }
  if (!std::isnan(c.extent_mm)) {
    double extent = 0;
    for (const char* k : {"extent_x_mm", "extent_y_mm", "extent_z_mm"}) extent = std::max(extent, records[0].find(k)->as_number());
    EXPECT_NEAR(extent, c.extent_mm, 1e-3 * c.extent_mm);
  }
}

// The meshes and clouds through the io API, in process: the same refusals as InputError (a crash
// here would take the test binary down), the same warnings, and loaded meshes measured. Configs
// are read by the bench verbs (src/app): Corpus.Bench covers them.
class CorpusApi : public ::testing::TestWithParam<Case> {};

TEST_P(CorpusApi, Io) {
  const Case& c = GetParam();
  const fs::path dir = scratch(c.name + "_api");
  const fs::path input = input_of(c, dir);
  const bool refused = c.expect == "exit2" && c.layer == "io";
  std::vector<std::string> warnings;
  std::string error;
  std::optional<io::NormalizedMesh> mesh;
  try {
    if (c.kind == "mesh") {
      io::MeshImportOptions options;
      options.units = io::parse_length_unit(c.units);
      mesh = io::load_mesh(input, options);
      warnings = mesh->warnings;
    } else {
      (void)io::read_cloud(input, &warnings);
    }
  } catch (const InputError& e) {
    error = e.what();
  }
  if (refused) {
    ASSERT_FALSE(error.empty()) << c.name << " was accepted";
    EXPECT_TRUE(contains(error, c.message)) << error;
    EXPECT_TRUE(contains(error, input.string())) << error;
    return;
  }
  ASSERT_TRUE(error.empty()) << error;
  std::string all;
  for (const auto& w : warnings) all += w + "\n";
  if (c.expect == "warning") {
    EXPECT_TRUE(contains(all, c.message)) << all;
  }
  if (!mesh) return;
  if (c.expect != "warning") {
    EXPECT_TRUE(warnings.empty()) << all;
  }
  const Mesh& m = mesh->mesh;
  if (c.faces >= 0) {
    EXPECT_EQ(long(m.faces.size()), c.faces);
  }
  // Normalized: resting on z = 0, centred in x-y; closed meshes outward (positive volume).
  const Box3 box = bounding_box(m.vertices);
  EXPECT_NEAR(box.min.z(), 0.0, 1e-9);
  EXPECT_NEAR(box.center().x(), 0.0, 1e-9);
  EXPECT_NEAR(box.center().y(), 0.0, 1e-9);
  if (!std::isnan(c.volume_ml)) {
    EXPECT_NEAR(signed_volume(m) * 1e6, c.volume_ml, 1e-3 * c.volume_ml);
  }
  if (!std::isnan(c.extent_mm)) {
    EXPECT_NEAR(box.extents().maxCoeff() * 1e3, c.extent_mm, 1e-3 * c.extent_mm);
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) { return info.param.name; }

std::vector<Case> meshes_and_clouds() {
  std::vector<Case> out;
  for (const Case& c : corpus())
    if (c.kind != "config") out.push_back(c);
  return out;
}

INSTANTIATE_TEST_SUITE_P(BadInputs, Corpus, ::testing::ValuesIn(corpus()), case_name);
INSTANTIATE_TEST_SUITE_P(BadInputs, CorpusApi, ::testing::ValuesIn(meshes_and_clouds()), case_name);

// ---------------------------------------------------------------------------------------------

TEST(Manifest, CoversTheIssueAndEveryCommittedFile) {
  const auto& cases = corpus();
  EXPECT_GE(cases.size(), 40u);
  std::set<std::string> names, files;
  std::map<std::string, std::set<std::string>> outcomes;  // kind -> outcomes present
  for (const Case& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate case " << c.name;
    EXPECT_EQ(c.name.rfind(c.kind + "_", 0), 0u) << c.name << " should start with its kind";
    for (char ch : c.name) EXPECT_TRUE(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_') << c.name;
    outcomes[c.kind].insert(c.expect);
    if (c.generate.empty()) {
      EXPECT_TRUE(fs::is_regular_file(kCorpus / c.file)) << c.file;
      files.insert(c.file);
    } else {
      EXPECT_EQ(generators().count(c.generate), 1u) << c.generate;
    }
    if (c.kind != "mesh") {
      EXPECT_TRUE(c.assimp.empty()) << c.name << ": only meshes go through assimp";
    }
  }
  // The issue's cases, by name.
  for (const char* required :
       {"mesh_empty", "mesh_only_nan_vertices", "mesh_degenerate_faces_only", "mesh_non_manifold_edges",
        "mesh_inverted_normals", "mesh_millimetres_without_unit_hint", "mesh_two_million_faces",
        "mesh_truncated_binary_ply", "mesh_unsupported_format", "mesh_directory", "config_unknown_key",
        "config_wrong_type", "config_negative_trials", "config_missing_mesh", "config_missing_household_manifest",
        "config_empty", "config_yaml_syntax_error", "cloud_empty", "cloud_fewer_than_20_points", "cloud_collinear",
        "cloud_coplanar", "cloud_nan", "cloud_inf", "cloud_duplicates"})
    EXPECT_EQ(names.count(required), 1u) << required;
  EXPECT_EQ(outcomes["mesh"], (std::set<std::string>{"exit2", "failed_row", "warning"}));
  EXPECT_EQ(outcomes["cloud"], (std::set<std::string>{"exit2", "warning", "no_completion"}));
  EXPECT_TRUE(outcomes["config"].count("exit2") && outcomes["config"].count("failed_row"));
  // No committed input is left out of the manifest.
  for (const char* folder : {"meshes", "configs", "clouds"})
    for (const auto& e : fs::recursive_directory_iterator(kCorpus / folder)) {
      if (e.is_regular_file()) {
        EXPECT_EQ(files.count(fs::relative(e.path(), kCorpus).string()), 1u) << e.path();
      }
    }
}

// What raw assimp does with `path` in a child process: crash, hang, accepts or error.
// `seconds`: how long before the import counts as hung (a loaded CI machine may need a while for the
// 2-million-face mesh; a case recorded as hanging only needs to outlast a normal import).
std::string raw_assimp(const fs::path& path, const fs::path& log, unsigned seconds) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Default dispositions, so that a crash shows as the signal; in the sanitizer build ASan may
    // keep its SEGV handler, which reports on stderr and exits instead (classified below).
    for (int s : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGALRM}) ::signal(s, SIG_DFL);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) ::dup2(fd, 2);
    ::alarm(seconds);
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                                aiProcess_SortByPType | aiProcess_ValidateDataStructure);
    ::_exit(scene && scene->mRootNode ? 0 : 3);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return WTERMSIG(status) == SIGALRM ? "hang" : "crash";
  // ASan's handler caught the signal (not its refusal of a huge allocation: bad_alloc without ASan).
  if (contains(read(log), "AddressSanitizer:DEADLYSIGNAL") || contains(read(log), "AddressSanitizer: SEGV")) return "crash";
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? "accepts" : "error";
}

TEST(Isolation, RawAssimpOutcomeIsAsRecorded) {
  int dangerous = 0;
  for (const Case& c : corpus()) {
    if (c.kind != "mesh" || c.assimp.empty()) continue;
    const fs::path dir = scratch(c.name + "_raw");
    const fs::path input = input_of(c, dir);
    EXPECT_EQ(raw_assimp(input, dir / "assimp.log", c.assimp == "hang" ? 5 : 120), c.assimp)
        << c.name << ": Debian's assimp no longer behaves as MANIFEST.yaml records (library changed?)";
    if (c.assimp == "crash" || c.assimp == "hang") {
      ++dangerous;
      // A pre-checked format: the pre-check refuses it from the bytes alone, before any importer
      // runs. Any other format: the isolated importer contains it.
      if (io::mesh_format_is_checked(input.extension().string()))
        EXPECT_THROW(io::check_mesh_file(read(input), input.extension().string(), input.string()), InputError) << c.name;
      else
        EXPECT_THROW(io::import_mesh(input), InputError) << c.name;
    }
  }
  EXPECT_GE(dangerous, 4);  // the corpus really exercises the isolation
}

// An OBJ's material library is a second untrusted file: assimp 5.2.5's MTL parser crashes on a
// texture line before the first 'newmtl' (found by fuzz_mesh). import_mesh never lets assimp open
// it: the geometry loads, materials are not symgrasp's business.
TEST(Isolation, ObjMaterialLibraryIsNeverOpened) {
  const fs::path dir = scratch("mtl");
  write_bytes(dir / "tetra.obj", "mtllib hostile.mtl\nusemtl skin\nv 0 0 0\nv 0.02 0 0\nv 0 0.03 0\nv 0 0 0.04\n"
                                 "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  write_bytes(dir / "hostile.mtl", "map_Kd skin.png\nnewmtl skin\nKd 1 0 0\n");
  EXPECT_EQ(raw_assimp(dir / "tetra.obj", dir / "assimp.log", 120), "crash") << "assimp no longer crashes on this MTL";
  const Mesh m = io::import_mesh(dir / "tetra.obj");
  EXPECT_EQ(m.faces.size(), 4u);
  EXPECT_NEAR(signed_volume(m), 0.02 * 0.03 * 0.04 / 6, 1e-12);
}

// A batch run with a crashing mesh among good ones ends with exit 2 naming that file, not with the
// importer's signal, whichever thread loads it.
TEST(Isolation, CrashingMeshDoesNotTakeDownABatchRun) {
  const fs::path dir = scratch("batch");
  std::string yaml = "experiment: dataset\nmeasure: {width_directions: 8}\nobjects:\n  - household/soda_can\n";
  for (const char* f : {"ply_truncated_before_faces.ply", "ply_no_end_header.ply", "ply_face_zero_corners.ply"})
    yaml += "  - {name: " + fs::path(f).stem().string() + ", mesh: \"" + (kCorpus / "meshes" / f).string() + "\", units: m}\n";
  yaml += "  - household/raisins_box\n";
  write_bytes(dir / "batch.yaml", yaml);
  const BenchRun r = bench("run --config " + (dir / "batch.yaml").string() + " --threads 2 --out " + (dir / "out").string(),
                      dir / "log.txt");
  expect_clean(r);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "ply_truncated_before_faces.ply") || contains(r.output, "ply_no_end_header.ply") ||
              contains(r.output, "ply_face_zero_corners.ply"))
      << r.output;
}

// The pre-check's parse agrees with assimp's import on well-formed files of every checked format.
TEST(Isolation, PrecheckGeometryMatchesAssimpOnGoodFiles) {
  const fs::path dir = scratch("good");
  std::string obj, ascii_stl = "solid box\n", off = "OFF\n8 12 0\n";
  for (const auto& v : kBoxV) {
    obj += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
    off += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  }
  for (const auto& f : kBoxF) {
    obj += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
    off += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
    ascii_stl += "facet normal 0 0 0\nouter loop\n";
    for (int i : f)
      ascii_stl += "vertex " + std::to_string(kBoxV[i][0]) + " " + std::to_string(kBoxV[i][1]) + " " +
                   std::to_string(kBoxV[i][2]) + "\n";
    ascii_stl += "endloop\nendfacet\n";
  }
  ascii_stl += "endsolid box\n";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"box.obj", obj}, {"box.off", off}, {"box.ply", box_binary_ply()}, {"box.stl", box_binary_stl()},
      {"box_ascii.stl", ascii_stl}};
  for (const auto& [name, bytes] : files) {
    write_bytes(dir / name, bytes);
    const io::MeshFileCheck check = io::check_mesh_file(bytes, fs::path(name).extension().string(), name, true);
    EXPECT_FALSE(check.format.empty()) << name;
    EXPECT_EQ(check.faces, 12u) << name;
    EXPECT_EQ(check.geometry.faces.size(), 12u) << name;
    const Mesh imported = io::import_mesh(dir / name);
    EXPECT_EQ(imported.faces.size(), check.geometry.faces.size()) << name;
    EXPECT_NEAR(signed_volume(imported), signed_volume(check.geometry), 1e-10) << name;  // float32 in assimp
    EXPECT_NEAR(signed_volume(check.geometry), 24e-6, 1e-9) << name;
  }
  // The fuzzer's mesh seeds (quads, negative OBJ indices, lines and points, big-endian PLY, extra
  // properties): the first byte picks the format.
  const std::map<char, std::string> ext = {{'p', ".ply"}, {'o', ".obj"}, {'s', ".stl"}, {'f', ".off"}};
  int seeds = 0;
  for (const auto& e : fs::directory_iterator(fs::path(SYMGRASP_SOURCE_DIR) / "fuzz" / "corpus" / "mesh")) {
    const std::string bytes = read(e.path());
    ASSERT_TRUE(!bytes.empty() && ext.count(bytes[0])) << e.path();
    const fs::path file = dir / (e.path().stem().string() + ext.at(bytes[0]));
    write_bytes(file, bytes.substr(1));
    const io::MeshFileCheck check = io::check_mesh_file(bytes.substr(1), file.extension().string(), file.string(), true);
    const Mesh imported = io::import_mesh(file);
    EXPECT_EQ(imported.faces.size(), check.geometry.faces.size()) << e.path();
    EXPECT_NEAR(surface_area(imported), surface_area(check.geometry), 1e-9) << e.path();
    EXPECT_NEAR(signed_volume(imported), signed_volume(check.geometry), 1e-10) << e.path();
    ++seeds;
  }
  EXPECT_GE(seeds, 7);
}

}  // namespace
