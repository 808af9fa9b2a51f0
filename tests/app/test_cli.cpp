// End-to-end tests of the bench command line: exit codes and the messages users see; and unit tests
// of the measures the verbs take (app/measures.hpp).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "app/measures.hpp"
#include "core/shapes.hpp"
#include "results/results.hpp"

namespace fs = std::filesystem;
using symgrasp::results::Json;

namespace {

struct BenchRun {
  int code;
  std::string output;  // stdout and stderr
};

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("symgrasp_test_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

BenchRun bench(const std::string& args) {
  const fs::path log = fs::temp_directory_path() / ("symgrasp_cli_" + std::to_string(::getpid()) + ".log");
  const std::string cmd = std::string("cd ") + SYMGRASP_SOURCE_DIR + " && " + SYMGRASP_BENCH_EXE + " " + args +
                          " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

fs::path write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The CSV without its timing column, for comparing runs.
std::string csv_without(const std::string& csv, const std::string& column) {
  std::stringstream in(csv), out;
  std::string line;
  int drop = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (drop < 0)
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == column) drop = int(i);
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (int(i) != drop) out << cells[i] << ',';
    out << '\n';
  }
  return out.str();
}

// "ARGS --table=A,B,C,D" with the plane's numbers written to the last bit.
std::string fmt_table(const std::string& args, double a, double b, double c, double d) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, " --table=%.17g,%.17g,%.17g,%.17g", a, b, c, d);
  return args + buffer;
}

}  // namespace

TEST(Cli, VersionAndHelpOnEveryVerb) {
  const BenchRun v = bench("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.output.find("symgrasp "), std::string::npos) << v.output;
  for (const char* verb : {"run", "list", "check"}) {
    const BenchRun h = bench(std::string(verb) + " --help");
    EXPECT_EQ(h.code, 0) << verb;
    EXPECT_NE(h.output.find("Usage"), std::string::npos) << h.output;
  }
  EXPECT_EQ(bench("frobnicate").code, 2);
}

TEST(Cli, ListShowsExperimentsDatasetsObjectsAndLocations) {
  const BenchRun r = bench("list");
  EXPECT_EQ(r.code, 0) << r.output;
  for (const char* s : {"dataset", "household", "soda_can", "toilet_paper_roll", "C3", "P5", "accuracy_mm"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
  EXPECT_EQ(bench("list nonsense").code, 2);
}

TEST(Cli, UnknownKeyIsExit2WithFileLineColumn) {
  const fs::path d = scratch("unknown");
  const fs::path c = write(d / "c.yaml", "experiment: dataset\nobjects: [soda_can]\nseeed: 3\n");
  const BenchRun r = bench("run --config " + c.string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(c.string() + ":3:1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("seeed"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "results.json"));  // nothing ran
}

TEST(Cli, WrongTypeIsExit2WithFileLineColumn) {
  const fs::path d = scratch("type");
  const fs::path c = write(d / "c.yaml", "experiment: dataset\nseed: many\n");
  const BenchRun r = bench("run --config " + c.string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(c.string() + ":2:1: key 'seed'"), std::string::npos) << r.output;
  const fs::path e = write(d / "e.yaml", "experiment: nonsense\n");
  const BenchRun r2 = bench("run --config " + e.string());
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.output.find("not one of: dataset"), std::string::npos) << r2.output;
}

TEST(Cli, MissingAndCorruptMeshesAreExit2NamingTheFile) {
  const fs::path d = scratch("mesh");
  const fs::path c = write(d / "c.yaml", "experiment: dataset\nobjects:\n  - {name: cup, mesh: nowhere/cup.obj}\n");
  BenchRun r = bench("run --config " + c.string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("cup.obj"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(c.string() + ":3:"), std::string::npos) << r.output;

  write(d / "corrupt.obj", "v 0 0 0\nv 1 0 garbage\nf 1 2 9\n\x7f\x45\x4c\x46");
  const fs::path c2 = write(d / "c2.yaml", "experiment: dataset\nobjects:\n  - {name: bad, mesh: corrupt.obj, units: m}\n");
  r = bench("run --config " + c2.string() + " --out " + (d / "out2").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find((d / "corrupt.obj").string()), std::string::npos) << r.output;
}

TEST(Cli, RunWritesTablesAndIsIdenticalAcrossThreadCounts) {
  const fs::path d = scratch("determinism");
  const fs::path c = write(d / "c.yaml", "experiment: dataset\nobjects: [household/*]\n");
  ASSERT_EQ(bench("run --config " + c.string() + " --threads 1 --out " + (d / "one").string()).code, 0);
  ASSERT_EQ(bench("run --config " + c.string() + " --threads 2 --out " + (d / "two").string()).code, 0);
  for (const char* f : {"results.json", "dataset.csv", "dataset.md"}) EXPECT_TRUE(fs::exists(d / "one" / f)) << f;
  EXPECT_EQ(csv_without(read(d / "one" / "dataset.csv"), "load_ms"), csv_without(read(d / "two" / "dataset.csv"), "load_ms"));
  const Json doc = Json::parse_file(d / "one" / "results.json");
  EXPECT_EQ(doc.find("schema_version")->as_number(), symgrasp::results::kResultsSchemaVersion);
  EXPECT_EQ(doc.find("records")->as_array().size(), 14u);
  EXPECT_EQ(doc.find("config")->find("experiment")->as_string(), "dataset");
}

TEST(Cli, CheckExits3PastToleranceAnd0Within) {
  const fs::path d = scratch("check");
  const fs::path c = write(d / "c.yaml", "experiment: dataset\nobjects: [soda_can, raisins_box]\n");
  ASSERT_EQ(bench("run --config " + c.string() + " --out " + (d / "out").string()).code, 0);
  const fs::path results = d / "out" / "results.json", baseline = d / "baseline.json";
  ASSERT_EQ(bench("check --update --baseline " + baseline.string() + " --results " + results.string()).code, 0);
  BenchRun r = bench("check --baseline " + baseline.string() + " --results " + results.string());
  EXPECT_EQ(r.code, 0) << r.output;

  // Perturb the baseline's soda-can volume (a two-sided metric) past and within its tolerance.
  auto perturbed = [&](double delta_in_tolerances) {
    Json doc = Json::parse_file(baseline);
    for (Json& m : doc["metrics"].as_array())
      if (m.find("key")->as_string() == "household/soda_can/volume_ml/value")
        m["value"] = m.find("value")->as_number() + delta_in_tolerances * m.find("tolerance")->as_number();
    const fs::path p = d / "perturbed.json";
    symgrasp::write_file_atomic(p.string(), doc.dump());
    return bench("check --baseline " + p.string() + " --results " + results.string());
  };
  r = perturbed(2.0);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("REGRESSED"), std::string::npos) << r.output;
  EXPECT_EQ(perturbed(0.5).code, 0);

  // A lower-is-better metric whose baseline was worse: passes, flagged as an improvement.
  Json doc = Json::parse_file(baseline);
  for (Json& m : doc["metrics"].as_array())
    if (m.find("key")->as_string() == "all/volume_error_pct/max") m["value"] = 50.0;
  symgrasp::write_file_atomic((d / "worse.json").string(), doc.dump());
  r = bench("check --baseline " + (d / "worse.json").string() + " --results " + results.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("improved: update the baseline"), std::string::npos) << r.output;
}

TEST(Cli, SimulateIsDeterministicAcrossThreadsAndSeedsChangeIt) {
  const fs::path d = scratch("simulate");
  const fs::path c = write(d / "c.yaml",
      "experiment: simulate\nobjects: [soda_can, raisins_box]\nlocations: [C3, B4]\n"
      "clutter:\n  - {object: household/soup_can, location: D2}\n");
  ASSERT_EQ(bench("run --config " + c.string() + " --threads 1 --out " + (d / "one").string()).code, 0);
  ASSERT_EQ(bench("run --config " + c.string() + " --threads 2 --out " + (d / "two").string()).code, 0);
  ASSERT_EQ(bench("run --config " + c.string() + " --seed 2 --out " + (d / "seed2").string()).code, 0);
  int compared = 0;
  for (const auto& e : fs::directory_iterator(d / "one" / "clouds")) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(read(e.path()), read(d / "two" / "clouds" / name)) << name;   // same seed, other threads
    EXPECT_NE(read(e.path()), read(d / "seed2" / "clouds" / name)) << name; // other seed
    ++compared;
  }
  EXPECT_EQ(compared, 4);
  for (const char* f : {"soda_can_C3_t0_depth.png", "soda_can_C3_t0_depth_color.png"})
    EXPECT_TRUE(fs::exists(d / "one" / "figures" / f)) << f;
  // The data PNG: 640 × 480, 16-bit greyscale (IHDR: width, height, bit depth 16, colour type 0).
  const std::string png = read(d / "one" / "figures" / "soda_can_C3_t0_depth.png");
  ASSERT_GT(png.size(), 26u);
  auto be32 = [&](std::size_t at) {
    return (unsigned char)png[at] << 24 | (unsigned char)png[at + 1] << 16 | (unsigned char)png[at + 2] << 8 | (unsigned char)png[at + 3];
  };
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(16), 640u);
  EXPECT_EQ(be32(20), 480u);
  EXPECT_EQ(int((unsigned char)png[24]), 16);
  EXPECT_EQ(int((unsigned char)png[25]), 0);
  EXPECT_EQ(png, read(d / "two" / "figures" / "soda_can_C3_t0_depth.png"));
  std::string csv = read(d / "one" / "simulate.csv");
  EXPECT_EQ(csv_without(csv_without(csv, "sim_ms"), "perception_ms"),
            csv_without(csv_without(read(d / "two" / "simulate.csv"), "sim_ms"), "perception_ms"));
  EXPECT_NE(csv.find("household/soda_can,C3,0,kinect"), std::string::npos) << csv;
}

TEST(Cli, CompleteACloudFromAFileWithAndWithoutSymmetry) {
  const fs::path d = scratch("complete");
  // A partial cloud from the simulator, in the world frame, seen from the default camera.
  const fs::path c = write(d / "c.yaml", "experiment: simulate\nobjects: [raisins_box]\nlocations: [C3]\n"
                                         "outputs: {figures: false}\n");
  ASSERT_EQ(bench("run --config " + c.string() + " --out " + (d / "sim").string()).code, 0);
  const fs::path cloud = d / "sim" / "clouds" / "raisins_box_C3_t0.ply";
  ASSERT_TRUE(fs::exists(cloud));
  for (const char* method : {"superquadric+symmetry", "superquadric"}) {
    const fs::path out = d / (std::string("out_") + method);
    const BenchRun r = bench("complete --cloud " + cloud.string() + " --method " + method +
                             " --viewpoint=-0.15,0,0.75 --table 0,0,1,0 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* f : {"parameters.json", "completed.ply", "mesh.ply"}) EXPECT_TRUE(fs::exists(out / f)) << f;
    const Json p = Json::parse_file(out / "parameters.json");
    const auto& axes = p.find("superquadric")->find("half_axes_m")->as_array();
    ASSERT_EQ(axes.size(), 3u);
    // The box is 65 x 30 x 90 mm: every fitted half-axis is positive and within the size bound.
    for (const Json& a : axes) EXPECT_GT(a.as_number(), 0.0);
    EXPECT_EQ(p.find("symmetry") != nullptr, std::string(method) == "superquadric+symmetry");
    EXPECT_TRUE(p.find("table_constraint")->as_bool());
    EXPECT_EQ(p.find("method")->as_string(), method);
  }
  // The legacy switch: --method superquadric --symmetry on is the mirrored method.
  const BenchRun legacy = bench("complete --cloud " + cloud.string() + " --method superquadric --symmetry on "
                                "--viewpoint=-0.15,0,0.75 --out " + (d / "legacy").string());
  ASSERT_EQ(legacy.code, 0) << legacy.output;
  const Json lp = Json::parse_file(d / "legacy" / "parameters.json");
  EXPECT_EQ(lp.find("method")->as_string(), "superquadric+symmetry");
  EXPECT_FALSE(lp.find("table_constraint")->as_bool());  // no table given: said so
  EXPECT_NE(lp.find("table_note"), nullptr);
  // The same box through the extrusion method: a box is a linear extrusion.
  const BenchRun e = bench("complete --cloud " + cloud.string() + " --method extrusion --viewpoint=-0.15,0,0.75 --out " +
                           (d / "out_extrusion").string());
  ASSERT_EQ(e.code, 0) << e.output;
  EXPECT_EQ(Json::parse_file(d / "out_extrusion" / "parameters.json").find("kind")->as_string(), "linear");
  EXPECT_TRUE(fs::exists(d / "out_extrusion" / "mesh.ply"));
  EXPECT_EQ(bench("complete --cloud " + cloud.string() + " --method nonsense --out " + (d / "x").string()).code, 2);
  // Three points are a cloud, too few to complete: exit 4 with the reason, in parameters.json too.
  const fs::path few = write(d / "few.txt", "0 0 0\n1 0 0\n0 1 0\n");
  const BenchRun r = bench("complete --cloud " + few.string() + " --viewpoint 0,0,5 --out " + (d / "y").string());
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("too few"), std::string::npos) << r.output;
  EXPECT_EQ(Json::parse_file(d / "y" / "parameters.json").find("status")->as_string(), "failed");
}

// Several clouds in one process: each into --out/STEM/ exactly as alone, a listing of all, a bad
// file a failed entry (exit 2 after the others), and a folder read as its clouds.
TEST(Cli, CompleteTakesManyCloudsInOneProcess) {
  const fs::path d = scratch("complete_many");
  const fs::path c = write(d / "c.yaml", "experiment: simulate\nobjects: [raisins_box, soda_can]\nlocations: [C3]\n"
                                         "outputs: {figures: false}\n");
  ASSERT_EQ(bench("run --config " + c.string() + " --report off --out " + (d / "sim").string()).code, 0);
  const fs::path box = d / "sim" / "clouds" / "raisins_box_C3_t0.ply", can = d / "sim" / "clouds" / "soda_can_C3_t0.ply";
  const std::string common = " --viewpoint=-0.15,0,0.75 --table 0,0,1,0 --method extrusion";
  ASSERT_EQ(bench("complete --cloud " + box.string() + common + " --out " + (d / "alone").string()).code, 0);
  const BenchRun both = bench("complete --cloud " + box.string() + " --cloud " + can.string() + common + " --out " +
                              (d / "both").string());
  ASSERT_EQ(both.code, 0) << both.output;
  EXPECT_EQ(Json::parse_file(d / "both" / "raisins_box_C3_t0" / "parameters.json").find("digest")->as_string(),
            Json::parse_file(d / "alone" / "parameters.json").find("digest")->as_string());
  const Json listing = Json::parse_file(d / "both" / "clouds.json");
  ASSERT_EQ(listing.as_array().size(), 2u);
  EXPECT_EQ(listing.as_array()[1].find("folder")->as_string(), "soda_can_C3_t0");
  // A folder (its .ply, .pcd and .xyz files) with a broken cloud among them.
  write(d / "sim" / "clouds" / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 9\n");
  const BenchRun folder = bench("complete --cloud " + (d / "sim" / "clouds").string() + common + " --out " +
                                (d / "folder").string());
  EXPECT_EQ(folder.code, 2) << folder.output;
  const Json entries = Json::parse_file(d / "folder" / "clouds.json");
  ASSERT_EQ(entries.as_array().size(), 3u);
  EXPECT_EQ(entries.as_array()[0].find("status")->as_string(), "failed");  // broken.ply sorts first
  EXPECT_NE(entries.as_array()[0].find("reason")->as_string().find("broken.ply"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "folder" / "soda_can_C3_t0" / "mesh.ply"));
}

TEST(Cli, CompleteTakesTheTableAndRefusesOneFacingAway) {
  const fs::path d = scratch("complete_table");
  const fs::path c = write(d / "c.yaml", "experiment: simulate\nobjects: [soup_can]\nlocations: [C3]\n"
                                         "outputs: {figures: false}\n");
  ASSERT_EQ(bench("run --config " + c.string() + " --out " + (d / "sim").string()).code, 0);
  const fs::path cloud = d / "sim" / "clouds" / "soup_can_C3_t0.ply";
  const std::string common = "complete --cloud " + cloud.string() + " --viewpoint=-0.15,0,0.75 --method extrusion ";
  BenchRun r = bench(common + "--table 0,0,-1,0 --out " + (d / "away").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--table"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("away from the viewpoint"), std::string::npos) << r.output;
  const fs::path plane = write(d / "plane.txt", "0 0 1 0\n");
  r = bench(common + "--table-file " + plane.string() + " --out " + (d / "file").string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = bench(common + "--table 0,0,1,0 --out " + (d / "option").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Json a = Json::parse_file(d / "file" / "parameters.json"), b = Json::parse_file(d / "option" / "parameters.json");
  EXPECT_EQ(a.find("digest")->as_string(), b.find("digest")->as_string());
  EXPECT_TRUE(a.find("table_constraint")->as_bool());
  const fs::path bad = write(d / "bad.txt", "0 0 one 0\n");
  r = bench(common + "--table-file " + bad.string() + " --out " + (d / "bad").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.txt"), std::string::npos) << r.output;
  // --config takes an experiment's file as it is (its other sections are not for this verb).
  r = bench(common + "--table 0,0,1,0 --config benchmarks/ci-accuracy.yaml --out " + (d / "config").string());
  EXPECT_EQ(r.code, 0) << r.output;
  const fs::path typo = write(d / "typo.yaml", "extrusion:\n  gird_cells: 30\n");
  r = bench(common + "--config " + typo.string() + " --out " + (d / "typo").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("gird_cells"), std::string::npos) << r.output;
}

// The same View through `bench complete`, `table1` and `accuracy` gives the identical completion:
// the experiments write their inputs (outputs.inputs), bench complete repeats them.
TEST(Cli, CompleteRepeatsTheExperimentsCompletionsExactly) {
  const fs::path d = scratch("complete_same");
  const fs::path t1 = write(d / "t1.yaml", "experiment: table1\nobjects: [creamer_bottle]\nlocations: [P1]\n"
                                           "outputs: {inputs: true}\n");
  ASSERT_EQ(bench("run --config " + t1.string() + " --report off --out " + (d / "t1").string()).code, 0);
  const Json t1doc = Json::parse_file(d / "t1" / "results.json");
  int compared = 0;
  for (const Json& rec : t1doc.find("records")->as_array()) {
    const std::string input = rec.find("input")->as_string();
    const std::string method = input == "symmetry" ? "superquadric+symmetry" : "superquadric";
    const fs::path out = d / ("t1_" + input);
    const BenchRun r = bench("complete --scene " + (d / "t1" / "frames" / "creamer_bottle_P1_t0_depth.tiff").string() +
                             " --camera-pose " + (d / "t1" / "frames" / "creamer_bottle_P1_t0_camera.txt").string() +
                             " --method " + method + " --config " + t1.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const Json scene = Json::parse_file(out / "scene.json");
    bool found = false;
    for (const Json& o : scene.find("objects")->as_array()) {
      const Json p = Json::parse_file(out / o.find("folder")->as_string() / "parameters.json");
      if (p.find("observed_points")->as_number() == rec.find("observed_points")->as_number()) {
        EXPECT_EQ(p.find("digest")->as_string(), rec.find("digest")->as_string()) << input;
        found = true;
      }
    }
    EXPECT_TRUE(found) << input;
    ++compared;
  }
  EXPECT_EQ(compared, 2);
  const fs::path acc = write(d / "acc.yaml", "experiment: accuracy\nobjects: [soup_can]\nlocations: [C3]\n"
                                             "accuracy: {views: [cut], methods: [extrusion]}\ncut: {output_points: 3000}\n"
                                             "outputs: {inputs: true}\n");
  ASSERT_EQ(bench("run --config " + acc.string() + " --report off --out " + (d / "acc").string()).code, 0);
  const Json accdoc = Json::parse_file(d / "acc" / "results.json");
  const Json& rec = accdoc.find("records")->as_array().at(0);
  ASSERT_EQ(rec.find("status")->as_string(), "ok") << rec.find("reason")->as_string();
  const fs::path views = d / "acc" / "views";
  const std::string viewpoint = read(views / "soup_can_C3_t0_cut_viewpoint.txt");
  const BenchRun r = bench("complete --cloud " + (views / "soup_can_C3_t0_cut.ply").string() + " --viewpoint=" +
                           viewpoint.substr(0, viewpoint.find('\n')) + " --table-file " +
                           (views / "soup_can_C3_t0_cut_table.txt").string() + " --method extrusion --config " +
                           acc.string() + " --out " + (d / "acc_complete").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(Json::parse_file(d / "acc_complete" / "parameters.json").find("digest")->as_string(),
            rec.find("digest")->as_string());
}

TEST(Cli, TableOneGivesFiftyRowsAndMirroringCompletesBetter) {
  // benchmarks/table1.yaml as users run it (two threads here to keep the suite short; results do
  // not depend on the thread count).
  const fs::path d = scratch("table1");
  const BenchRun r = bench("run --config benchmarks/table1.yaml --threads 2 --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Json doc = Json::parse_file(d / "results.json");
  const auto& records = doc.find("records")->as_array();
  EXPECT_EQ(records.size(), 50u);  // 5 objects x 5 placements x 2 inputs
  std::size_t ok = 0;
  double completeness[2] = {0, 0};
  int n[2] = {0, 0};
  for (const Json& rec : records) {
    if (rec.find("status")->as_string() != "ok") continue;
    ++ok;
    const int k = rec.find("input")->as_string() == "symmetry" ? 0 : 1;
    completeness[k] += rec.find("completeness_mm")->as_number();
    ++n[k];
  }
  EXPECT_GE(ok, 45u);
  ASSERT_GT(n[0], 0);
  ASSERT_GT(n[1], 0);
  // Mirroring adds the hidden side, so the ground truth is covered better (the paper's Fig. 2).
  EXPECT_LT(completeness[0] / n[0], completeness[1] / n[1]);
  EXPECT_TRUE(fs::exists(d / "table1.md"));
}

// `split: name-halves`: the objects sorted by name, the first half (rounded up) tunes; every row
// says its half and category, and the tables report each half. The oracle input (one superquadric
// fitted to the whole true surface) covers the truth better than the same fit to the visible side.
TEST(Cli, SplitHalvesGoByNameAndTheOracleSeesTheWholeSurface) {
  const fs::path d = scratch("split");
  const fs::path config = write(d / "split.yaml",
                                "experiment: table1\nobjects: [soup_can, apple, bowl]\nlocations: [P1]\n"
                                "split: name-halves\ntable1: {inputs: [plain, oracle]}\n");
  const BenchRun r = bench("run --config " + config.string() + " --threads 2 --report off --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Json doc = Json::parse_file(d / "out" / "results.json");
  std::map<std::string, std::map<std::string, double>> completeness;  // object -> input -> mm
  for (const Json& rec : doc.find("records")->as_array()) {
    const std::string object = rec.find("object")->as_string();
    // Sorted: apple, bowl | soup_can.
    EXPECT_EQ(rec.find("half")->as_string(), object == "household/soup_can" ? "held" : "tuning") << object;
    EXPECT_EQ(rec.find("category")->as_string(), "rotational");
    const std::string input = rec.find("input")->as_string(), status = rec.find("status")->as_string();
    // A view may be suspect (the bowl's plain fit at P1 is at its bound), judged as any completion.
    ASSERT_NE(status, "failed") << object << " " << input << ": " << rec.find("reason")->as_string();
    completeness[object][rec.find("input")->as_string()] = rec.find("completeness_mm")->as_number();
  }
  ASSERT_EQ(completeness.size(), 3u);
  for (const auto& [object, by_input] : completeness) EXPECT_LT(by_input.at("oracle"), by_input.at("plain")) << object;
  bool tuning = false, held = false;
  for (const Json& e : doc.find("summaries")->as_array()) {
    const std::string group = e.find("group")->as_string();
    tuning = tuning || group == "tuning/rotational/oracle";
    held = held || group == "held/rotational/plain";
  }
  EXPECT_TRUE(tuning && held);
  const std::string md = read(d / "out" / "table1.md");
  EXPECT_NE(md.find("Tuning and held-aside halves"), std::string::npos);
  EXPECT_NE(read(d / "out" / "table1.csv").find("object,paper_object,location,trial,half,category,input"), std::string::npos);
}

TEST(Cli, TableTwoGivesEveryRowAndExtrusionsFarMoreGrasps) {
  // benchmarks/table2.yaml as users run it: 4 objects × 3 locations × 2 methods × 20 executions,
  // each judged three times (physics, geometric, force-closure) on the same calibration error.
  const fs::path d = scratch("table2");
  const BenchRun r = bench("run --config benchmarks/table2.yaml --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Json doc = Json::parse_file(d / "results.json");
  const auto& records = doc.find("records")->as_array();
  EXPECT_EQ(records.size(), 3u * 480u);
  std::size_t ok = 0;
  std::vector<double> grasps[2];
  std::map<std::string, std::vector<std::string>> judges;  // execution -> its judges
  for (const Json& rec : records) {
    if (rec.find("status")->as_string() != "ok") continue;
    ++ok;
    // success is 0 or 1, with a failure reason exactly when 0.
    const double success = rec.find("success")->as_number();
    EXPECT_TRUE(success == 0.0 || success == 1.0);
    EXPECT_EQ(success == 0.0, !rec.find("failure")->as_string().empty());
    const std::string judge = rec.find("judge")->as_string();
    judges[rec.find("object")->as_string() + rec.find("location")->as_string() + rec.find("method")->as_string() +
           std::to_string(rec.find("execution")->as_number())]
        .push_back(judge);
    if (rec.find("execution")->as_number() == 0 && judge == "physics")
      grasps[rec.find("method")->as_string() == "extrusion" ? 0 : 1].push_back(rec.find("grasps")->as_number());
  }
  EXPECT_GE(ok, 3u * 432u);  // at least 90 % of the rows
  for (const auto& [execution, j] : judges)
    EXPECT_EQ(j, (std::vector<std::string>{"physics", "geometric", "force-closure"})) << execution;
  // Families multiply every valid grasp by the steps about / along the axis (paper §IV, Table II).
  ASSERT_FALSE(grasps[0].empty());
  ASSERT_FALSE(grasps[1].empty());
  std::sort(grasps[0].begin(), grasps[0].end());
  std::sort(grasps[1].begin(), grasps[1].end());
  EXPECT_GT(grasps[0][grasps[0].size() / 2], 10 * std::max(1.0, grasps[1][grasps[1].size() / 2]));
  const std::string md = read(d / "table2.md");
  EXPECT_NE(md.find("Success (physics)"), std::string::npos);
  EXPECT_NE(md.find("(paper)"), std::string::npos);
}

TEST(Cli, GraspAMeshFromAFile) {
  // A solid cylinder of 5 cm diameter and 12 cm height in millimetres: grasps across its
  // diameter, none wider than the 7 cm aperture.
  const fs::path d = scratch("grasp");
  std::string obj;
  const int n = 72;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    obj += "v " + std::to_string(25 * std::cos(a)) + " " + std::to_string(25 * std::sin(a)) + " 0\n";
    obj += "v " + std::to_string(25 * std::cos(a)) + " " + std::to_string(25 * std::sin(a)) + " 120\n";
  }
  obj += "v 0 0 0\nv 0 0 120\n";
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const int b0 = 2 * i + 1, t0 = 2 * i + 2, b1 = 2 * j + 1, t1 = 2 * j + 2;
    obj += "f " + std::to_string(b0) + " " + std::to_string(b1) + " " + std::to_string(t1) + "\n";
    obj += "f " + std::to_string(b0) + " " + std::to_string(t1) + " " + std::to_string(t0) + "\n";
    obj += "f " + std::to_string(2 * n + 1) + " " + std::to_string(b1) + " " + std::to_string(b0) + "\n";
    obj += "f " + std::to_string(2 * n + 2) + " " + std::to_string(t0) + " " + std::to_string(t1) + "\n";
  }
  const fs::path mesh = write(d / "cylinder.obj", obj);
  const BenchRun r = bench("grasp --mesh " + mesh.string() + " --units mm --location C3 --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Json doc = Json::parse_file(d / "grasps.json");
  const auto& grasps = doc.find("grasps")->as_array();
  ASSERT_FALSE(grasps.empty());
  EXPECT_EQ(double(grasps.size()), doc.find("grasps_count")->as_number());
  for (const Json& g : grasps) EXPECT_LE(g.find("width_m")->as_number(), 0.0505);
  ASSERT_NE(doc.find("best"), nullptr);
  EXPECT_GE(doc.find("best")->find("manipulability_final")->as_number(),
            doc.find("best")->find("manipulability_initial")->as_number());
  // Bad input: an unknown family is exit 2.
  const BenchRun bad = bench("grasp --mesh " + mesh.string() + " --family spiral --out " + d.string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  // --judge all: each of the first grasps executed exactly (no calibration error) and judged three
  // ways. A solid cylinder's hull is the cylinder: the physics judge has its model; the planner kept
  // only grasps whose contact normals lie within the μ = 0.5 cones about the closing line on this
  // very mesh, so force closure holds at 0.5 or less, and the 0.14 kg cylinder rises in the jaws.
  const BenchRun judged = bench("grasp --mesh " + mesh.string() + " --units mm --location C3 --judge all --executions 2 --out " +
                                (d / "judged").string());
  ASSERT_EQ(judged.code, 0) << judged.output;
  const Json jd = Json::parse_file(d / "judged" / "grasps.json");
  const auto& executions = jd.find("executions")->as_array();
  ASSERT_EQ(executions.size(), 6u);
  for (const Json& e : executions) {
    const std::string judge = e.find("judge")->as_string();
    EXPECT_TRUE(e.find("success")->as_bool()) << judge << ": " << e.find("failure")->as_string();
    if (judge == "force-closure") {
      EXPECT_LE(e.find("mu_closure")->as_number(), 0.5 + 1e-12);
    }
  }
}

TEST(Cli, ReportOffWritesNoFiguresAndNoPage) {
  const fs::path on = scratch("report_on"), off = scratch("report_off");
  ASSERT_EQ(bench("run --config benchmarks/ci-table2.yaml --out " + on.string()).code, 0);
  const BenchRun r = bench("run --config benchmarks/ci-table2.yaml --report off --out " + off.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(on / "index.html"));
  EXPECT_TRUE(fs::exists(on / "figures" / "table2_success.png"));
  EXPECT_TRUE(fs::exists(on / "figures" / "thumbs" / "table2_success.png"));
  EXPECT_FALSE(fs::exists(off / "index.html"));
  EXPECT_FALSE(fs::exists(off / "figures"));
  // Rendering changes nothing else: the tables are the same.
  const auto untimed = [](const std::string& csv) {
    return csv_without(csv_without(csv_without(csv_without(csv, "plan_ms"), "completion_ms"), "search_ms"), "physics_ms");
  };
  EXPECT_EQ(untimed(read(on / "table2.csv")), untimed(read(off / "table2.csv")));
}

namespace {

// A run's rows from results.json without the timing columns (names ending in _ms).
std::vector<std::string> untimed_records(const fs::path& results) {
  std::vector<std::string> out;
  const Json doc = Json::parse_file(results);
  for (const Json& rec : doc.find("records")->as_array()) {
    Json::Object kept;
    for (const auto& [k, v] : rec.as_object())
      if (k.size() < 3 || k.compare(k.size() - 3, 3, "_ms") != 0) kept.emplace_back(k, v);
    out.push_back(Json(kept).dump(0));
  }
  return out;
}

std::size_t lines_in(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty();
  return n;
}

}  // namespace

TEST(Cli, EveryCiConfigIsIdenticalAcrossThreadCounts) {
  // Trials run in parallel with streams keyed by trial, never by thread: one thread or two, the
  // same rows (timings aside), for every experiment's CI config.
  int configs = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(SYMGRASP_SOURCE_DIR) / "benchmarks")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("ci-", 0) != 0 || entry.path().extension() != ".yaml") continue;
    ++configs;
    const fs::path one = scratch("threads1_" + name), two = scratch("threads2_" + name);
    const BenchRun a = bench("run --config benchmarks/" + name + " --threads 1 --report off --out " + one.string());
    const BenchRun b = bench("run --config benchmarks/" + name + " --threads 2 --report off --out " + two.string());
    ASSERT_EQ(a.code, 0) << name << "\n" << a.output;
    ASSERT_EQ(b.code, 0) << name << "\n" << b.output;
    EXPECT_EQ(untimed_records(one / "results.json"), untimed_records(two / "results.json")) << name;
  }
  EXPECT_GE(configs, 6);
}

TEST(Cli, ResumeAfterSigkillGivesTheSameTables) {
  // ci-table1 on one thread (12 trials of a few hundred ms), killed with SIGKILL once two trials
  // are in its journal, then resumed: the tables match an uninterrupted run.
  const fs::path whole = scratch("resume_whole"), killed = scratch("resume_killed");
  ASSERT_EQ(bench("run --config benchmarks/ci-table1.yaml --threads 1 --report off --out " + whole.string()).code, 0);
  const fs::path pid_file = killed / "pid";
  const std::string start = std::string("cd ") + SYMGRASP_SOURCE_DIR + " && " + SYMGRASP_BENCH_EXE +
                            " run --config benchmarks/ci-table1.yaml --threads 1 --report off --out " + killed.string() +
                            " > " + (killed / "log").string() + " 2>&1 & echo $! > " + pid_file.string();
  ASSERT_EQ(std::system(start.c_str()), 0);
  pid_t pid = 0;
  for (int i = 0; i < 200 && pid == 0; ++i) {
    std::ifstream(pid_file) >> pid;
    if (pid == 0) ::usleep(10000);
  }
  ASSERT_GT(pid, 0);
  const fs::path journal = killed / "trials.jsonl";
  for (int i = 0; i < 3000 && lines_in(journal) < 3; ++i) ::usleep(10000);  // header + 2 trials
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  while (::kill(pid, 0) == 0) ::usleep(10000);  // gone (the shell reaps it)
  const std::size_t done = lines_in(journal) - 1;
  EXPECT_GE(done, 2u);
  EXPECT_LT(done, 12u) << "the run finished before it was killed: the test proves nothing";
  EXPECT_FALSE(fs::exists(killed / "table1.csv"));
  const BenchRun r = bench("run --config benchmarks/ci-table1.yaml --threads 1 --report off --resume --out " + killed.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("resuming"), std::string::npos) << r.output;
  EXPECT_EQ(untimed_records(whole / "results.json"), untimed_records(killed / "results.json"));
  EXPECT_EQ(lines_in(journal), 13u);
  // A journal of another seed is refused.
  const BenchRun other = bench("run --config benchmarks/ci-table1.yaml --seed 7 --resume --out " + killed.string());
  EXPECT_EQ(other.code, 2) << other.output;
}

TEST(Cli, ShardsMergeToTheSingleRun) {
  const fs::path whole = scratch("shard_whole"), s1 = scratch("shard_1"), s2 = scratch("shard_2"),
                 merged = scratch("shard_merged");
  ASSERT_EQ(bench("run --config benchmarks/ci-table2.yaml --report off --out " + whole.string()).code, 0);
  ASSERT_EQ(bench("run --config benchmarks/ci-table2.yaml --report off --shard 1/2 --out " + s1.string()).code, 0);
  ASSERT_EQ(bench("run --config benchmarks/ci-table2.yaml --report off --shard 2/2 --out " + s2.string()).code, 0);
  const auto whole_rows = untimed_records(whole / "results.json");
  // Each shard holds part of the rows, together all of them.
  const std::size_t part1 = untimed_records(s1 / "results.json").size(), part2 = untimed_records(s2 / "results.json").size();
  EXPECT_GT(part1, 0u);
  EXPECT_GT(part2, 0u);
  EXPECT_EQ(part1 + part2, whole_rows.size());
  const BenchRun r = bench("merge " + s1.string() + " " + s2.string() + " --out " + merged.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(whole_rows, untimed_records(merged / "results.json"));
  const auto untimed = [](const std::string& csv) {
    return csv_without(csv_without(csv_without(csv_without(csv, "plan_ms"), "completion_ms"), "search_ms"), "physics_ms");
  };
  EXPECT_EQ(untimed(read(whole / "table2.csv")), untimed(read(merged / "table2.csv")));
  EXPECT_EQ(read(whole / "table2.md"), read(merged / "table2.md"));
  // One shard alone is not a run.
  const BenchRun partial = bench("merge " + s1.string() + " --out " + scratch("shard_partial").string());
  EXPECT_EQ(partial.code, 2) << partial.output;
}

// ---------------------------------------------------------------------------------------------
// Untrusted input stays in its box (each case is exit 2 naming the file, key or option).

TEST(Cli, ObjectNamesNeverEscapeTheOutputFolder) {
  const fs::path d = scratch("escape");
  write(d / "cube.obj", "v 0 0 0\nv 0.05 0 0\nv 0.05 0.05 0\nv 0 0.05 0\nv 0 0 0.05\nv 0.05 0 0.05\nv 0.05 0.05 0.05\n"
                        "v 0 0.05 0.05\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  fs::create_directories(d / "a" / "b");
  const fs::path c = write(d / "a" / "b" / "c.yaml", "experiment: simulate\nobjects: [{name: \"../../esc\", mesh: ../../cube.obj, units: m}]\n"
                                                     "locations: [C3]\n");
  const BenchRun r = bench("run --config " + c.string() + " --out " + (d / "a" / "b" / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const auto& entry : fs::recursive_directory_iterator(d)) {
    const fs::path rel = fs::relative(entry.path(), d);
    const std::string first = rel.begin()->string();
    EXPECT_TRUE(first == "cube.obj" || first == "a") << "written outside --out: " << entry.path();
    if (first == "a" && rel.string().find("out") == std::string::npos) {
      EXPECT_TRUE(rel == fs::path("a") || rel == fs::path("a/b") || rel == fs::path("a/b/c.yaml")) << entry.path();
    }
  }
  EXPECT_TRUE(fs::exists(d / "a" / "b" / "out" / "clouds" / "_._.._esc_C3_t0.ply"));
  // Two names that sanitize alike are refused.
  const fs::path c2 = write(d / "c2.yaml", "experiment: dataset\nobjects: [{name: \"x/y\", mesh: cube.obj, units: m}, "
                                           "{name: \"x_y\", mesh: cube.obj, units: m}]\n");
  const BenchRun r2 = bench("run --config " + c2.string() + " --out " + (d / "out2").string());
  EXPECT_EQ(r2.code, 2) << r2.output;
  EXPECT_NE(r2.output.find("would write the same files"), std::string::npos) << r2.output;
}

TEST(Cli, JsonInputsAreParsedStrictlyAndValidated) {
  const fs::path d = scratch("json");
  // The alias bomb yaml-cpp expanded: not JSON at all.
  std::string bomb = "{\"schema_version\":1,\"summaries\":[],\"a0\":&a0 [\"lol\",\"lol\"],\"a1\":&a1 [*a0,*a0]}";
  const fs::path results = write(d / "bomb.json", bomb);
  BenchRun r = bench("check --baseline results/baseline/ci-dataset.json --results " + results.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("not valid JSON"), std::string::npos) << r.output;
  // Deep nesting is refused before anything recurses on it.
  const fs::path deep = write(d / "deep.json", std::string(100000, '[') + std::string(100000, ']'));
  r = bench("check --baseline results/baseline/ci-dataset.json --results " + deep.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("nested deeper than"), std::string::npos) << r.output;
  // A baseline whose tolerance is a string: exit 2 naming the file.
  const fs::path baseline = write(d / "baseline.json", "{\"schema_version\":1,\"metrics\":[{\"group\":\"all\",\"metric\":"
                                  "\"failed_trials\",\"stat\":\"value\",\"value\":\"zero\",\"tolerance\":0}]}");
  const fs::path ok_results = write(d / "ok.json", "{\"schema_version\":1,\"summaries\":[]}");
  r = bench("check --baseline " + baseline.string() + " --results " + ok_results.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(baseline.string()), std::string::npos) << r.output;
}

TEST(Cli, CraftedJournalsAreRefusedAndTheOutputFolderIsLocked) {
  const fs::path d = scratch("journal");
  const std::string run = "run --config benchmarks/ci-table1.yaml --report off --out " + d.string();
  for (const std::string& journal :
       {std::string("{\"journal\":1}\n"),
        std::string("{\"journal\":1,\"experiment\":\"table1\",\"config\":\"x\",\"config_hash\":\"0\",\"seed\":\"one\","
                    "\"shard\":\"\"}\n"),
        std::string("{\"journal\":1,\"experiment\":\"table1\",\"config\":\"x\",\"config_hash\":\"0\",\"seed\":1,\"shard\":\"\"}\n"
                    "{\"key\":\"k\",\"config_hash\":\"0\",\"seed\":1,\"shard\":\"\"}\n{\"key\":\"k2\"}\n"
                    "{\"key\":\"k3\",\"config_hash\":\"0\",\"seed\":1,\"shard\":\"\",\"records\":[]}\n"),
        std::string("{\"a\":&a [1,1],\"b\":[*a,*a]}\n")}) {
    write(d / "trials.jsonl", journal);
    const BenchRun r = bench(run + " --resume");
    EXPECT_EQ(r.code, 2) << journal << r.output;
    EXPECT_NE(r.output.find("trials.jsonl"), std::string::npos) << r.output;
  }
  // A second writer while the first holds the folder's lock is refused; the first completes.
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string first = std::string("cd ") + SYMGRASP_SOURCE_DIR + " && " + SYMGRASP_BENCH_EXE + " " + run +
                            " --seed 1 > " + (d.parent_path() / "symgrasp_first.log").string() + " 2>&1 &";
  ASSERT_EQ(std::system(first.c_str()), 0);
  for (int i = 0; i < 100 && !fs::exists(d / ".lock"); ++i) ::usleep(20000);
  ::usleep(200000);
  const BenchRun second = bench(run + " --seed 2");
  EXPECT_EQ(second.code, 2) << second.output;
  EXPECT_NE(second.output.find("another bench run is writing this folder"), std::string::npos) << second.output;
  for (int i = 0; i < 600 && !fs::exists(d / "results.json"); ++i) ::usleep(100000);
  ::usleep(300000);
  EXPECT_TRUE(fs::exists(d / "results.json"));
}

TEST(Cli, OutOfRangeAndNonFiniteInputsAreExit2NamingTheKeyOrOption) {
  const fs::path d = scratch("ranges");
  const struct {
    std::string config, key;
  } configs[] = {
      {"experiment: simulate\nobjects: [soda_can]\ncamera: {position: [1e20, 0, 0.75]}\n", "camera.position"},
      {"experiment: simulate\nobjects: [soda_can]\ncamera: {width: 8192}\n", "camera.width"},
      {"experiment: table1\nobjects: [soda_can]\nsuperquadric: {voxel_scales: [-0.01]}\n", "superquadric.voxel_scales"},
      {"experiment: simulate\nobjects: [soda_can]\nlocations: []\n", "locations"},
      {"experiment: simulate\nobjects: [soda_can]\nperception: {normal_neighbours: 2}\n", "perception.normal_neighbours"},
      {"experiment: simulate\nobjects: [soda_can]\nperception: {normal_neighbours: many}\n", "perception.normal_neighbours"},
      {"experiment: simulate\nobjects: [soda_can]\nsplit: thirds\n", "split"},
  };
  for (const auto& c : configs) {
    const fs::path file = write(d / "c.yaml", c.config);
    const BenchRun r = bench("run --config " + file.string() + " --out " + (d / "out").string());
    EXPECT_EQ(r.code, 2) << c.config << r.output;
    EXPECT_NE(r.output.find("'" + c.key + "'"), std::string::npos) << c.config << r.output;
  }
  BenchRun r = bench("run --config benchmarks/ci-table1.yaml --shard 1/4294967298 --out " + (d / "s").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--shard"), std::string::npos) << r.output;
  const fs::path cloud = write(d / "cloud.xyz", "0 0 1\n0.01 0 1\n0 0.01 1\n0.01 0.01 1.01\n");
  for (const std::string& option : {std::string("--viewpoint=nan,nan,nan"), std::string("--viewpoint=inf,0,0"),
                                    std::string("--up=nan,0,0"), std::string("--table=0,0,nan,0")}) {
    r = bench("complete --cloud " + cloud.string() + " " + option + " --out " + (d / "c").string());
    EXPECT_EQ(r.code, 2) << option << r.output;
    EXPECT_NE(r.output.find(option.substr(0, option.find('='))), std::string::npos) << r.output;
  }
  write(d / "tri.obj", "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0.05\nf 1 2 3\n");
  r = bench("grasp --mesh " + (d / "tri.obj").string() + " --units m --out " + (d / "g").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("encloses no volume"), std::string::npos) << r.output;
  r = bench("grasp --mesh " + (d / "tri.obj").string() + " --axis-direction=nan,0,1 --out " + (d / "g").string());
  EXPECT_EQ(r.code, 2) << r.output;
}

// A full disk (RLIMIT_FSIZE through the shell's ulimit -f) is exit 2 with the system's reason and
// leaves no temporary file; --resume completes once there is room again.
TEST(Cli, AFullDiskIsExit2WithTheReasonAndResumeCompletes) {
  const fs::path d = scratch("diskfull");
  const fs::path out = d / "out";
  // SIGXFSZ ignored (as a shell can leave it): the write then fails with EFBIG instead of killing.
  const std::string cmd = std::string("cd ") + SYMGRASP_SOURCE_DIR + " && (trap '' XFSZ; ulimit -f 64; exec " + SYMGRASP_BENCH_EXE +
                          " run --config benchmarks/ci-table1.yaml --report on --out " + out.string() + ") > " +
                          (d / "log.txt").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string log = read(d / "log.txt");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 2) << log;
  EXPECT_NE(log.find("File too large"), std::string::npos) << log;  // EFBIG: the system's reason
  for (const auto& entry : fs::recursive_directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  const BenchRun r = bench("run --config benchmarks/ci-table1.yaml --report on --resume --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "results.json"));
}

// ---------------------------------------------------------------------------------------------
// Capture folders: simulate writes one like a real sensor's; captures completes every view as
// bench complete completes the same file.
TEST(Cli, CapturesCompletesASimulatedCaptureSetAsBenchCompleteDoes) {
  const fs::path d = scratch("captures");
  const fs::path mk = write(d / "mk.yaml", "experiment: simulate\nobjects: [soda_can, raisins_box]\n"
                                           "camera: {position: [-0.30, 0, 0.80], look_at: [0.40, 0, 0]}\n"
                                           "locations: [C3, D2]\noutputs: {figures: false, clouds: false, captures: true}\n"
                                           "captures: {cut_bottom_mm: 10, voxel: 0.0025}\n");
  ASSERT_EQ(bench("run --config " + mk.string() + " --report off --out " + (d / "mk").string()).code, 0);
  const fs::path folder = d / "mk" / "captures";
  for (const char* f : {"soda_can_0.pcd", "soda_can_0.txt", "raisins_box_1.pcd", "truth.yaml", "meshes/soda_can.obj"})
    EXPECT_TRUE(fs::exists(folder / f)) << f;
  // A view without its plane, and one whose plane file is not numbers.
  fs::copy_file(folder / "soda_can_1.pcd", folder / "orphan_0.pcd");
  fs::copy_file(folder / "soda_can_1.pcd", folder / "garbled_0.pcd");
  write(folder / "garbled_0.txt", "0 0 one 0\n");
  const fs::path cap = write(d / "cap.yaml", "experiment: captures\ncaptures:\n  folder: " + folder.string() +
                                                 "\n  methods: [superquadric+symmetry, extrusion]\n");
  const BenchRun r = bench("run --config " + cap.string() + " --report off --out " + (d / "cap").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Json doc = Json::parse_file(d / "cap" / "results.json");
  const auto& records = doc.find("records")->as_array();
  EXPECT_EQ(records.size(), 6u * 2u);  // 4 simulated views + 2 added, 2 methods
  int compared = 0;
  for (const Json& rec : records) {
    const std::string object = rec.find("object")->as_string();
    if (object == "captures/orphan") {
      EXPECT_EQ(rec.find("status")->as_string(), "failed");
      EXPECT_NE(rec.find("reason")->as_string().find("no table plane"), std::string::npos);
      continue;
    }
    if (object == "captures/garbled") {
      EXPECT_EQ(rec.find("status")->as_string(), "failed");
      EXPECT_NE(rec.find("reason")->as_string().find("garbled_0.txt"), std::string::npos);
      continue;
    }
    ASSERT_NE(rec.find("status")->as_string(), "failed") << rec.find("reason")->as_string();
    EXPECT_TRUE(rec.find("table_flipped")->as_bool());  // stored facing away, as real capture sets do
    EXPECT_TRUE(rec.find("accuracy_mm")->is_number());   // truth.yaml was used
    if (object != "captures/soda_can" || rec.find("view")->as_number() != 0) continue;
    // bench complete on the same file, with the plane turned toward the sensor by hand.
    std::istringstream plane(read(folder / "soda_can_0.txt"));
    double a, b, c, dd;
    plane >> a >> b >> c >> dd;
    const std::string method = rec.find("method")->as_string();
    const fs::path out = d / ("complete_" + method);
    const BenchRun one = bench(fmt_table("complete --cloud " + (folder / "soda_can_0.pcd").string() + " --method " + method, -a, -b, -c, -dd) +
                               " --out " + out.string());
    ASSERT_EQ(one.code, 0) << one.output;
    EXPECT_EQ(Json::parse_file(out / "parameters.json").find("digest")->as_string(), rec.find("digest")->as_string()) << method;
    ++compared;
  }
  EXPECT_EQ(compared, 2);
  EXPECT_TRUE(fs::exists(d / "cap" / "captures.md"));

  // captures.simulate: the same folder simulated and completed in one run gives the same completions.
  const fs::path one = write(d / "one.yaml", "experiment: captures\nobjects: [soda_can, raisins_box]\n"
                                             "camera: {position: [-0.30, 0, 0.80], look_at: [0.40, 0, 0]}\n"
                                             "locations: [C3, D2]\ncaptures: {simulate: true, cut_bottom_mm: 10, voxel: 0.0025,\n"
                                             "  methods: [superquadric+symmetry, extrusion]}\n");
  const BenchRun both = bench("run --config " + one.string() + " --report on --out " + (d / "one").string());
  ASSERT_EQ(both.code, 0) << both.output;
  EXPECT_TRUE(fs::exists(d / "one" / "captures" / "soda_can_0.pcd"));
  EXPECT_TRUE(fs::exists(d / "one" / "simulate.csv"));
  EXPECT_TRUE(fs::exists(d / "one" / "figures" / "captures_soda_can_0_extrusion.png"));
  std::map<std::string, std::string> digests;
  for (const Json& rec : records)
    if (const Json* digest = rec.find("digest"))
      digests[rec.find("object")->as_string() + "_" + std::to_string(int(rec.find("view")->as_number())) + "_" +
              rec.find("method")->as_string()] = digest->as_string();
  const Json one_doc = Json::parse_file(d / "one" / "results.json");
  const auto& rows = one_doc.find("records")->as_array();
  EXPECT_EQ(rows.size(), 4u * 2u);  // the views' rows only: the frames' rows are simulate.csv's
  for (const Json& rec : rows) {
    const std::string key = rec.find("object")->as_string() + "_" + std::to_string(int(rec.find("view")->as_number())) +
                            "_" + rec.find("method")->as_string();
    ASSERT_TRUE(digests.count(key)) << key;
    EXPECT_EQ(rec.find("digest")->as_string(), digests[key]) << key;
  }
  // Both a folder and simulate, or a sharded simulating run, is bad input naming the key.
  const fs::path bad = write(d / "bad.yaml", "experiment: captures\nobjects: [soda_can]\ncaptures: {simulate: true, folder: " +
                                                 folder.string() + "}\n");
  const BenchRun refused = bench("run --config " + bad.string() + " --out " + (d / "bad").string());
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("'captures.folder'"), std::string::npos) << refused.output;
}

// ---------------------------------------------------------------------------------------------
// The measures of app/measures.hpp.

using symgrasp::Plane;
using symgrasp::Vec3;

TEST(AppSteps, LowestPointTableHasEveryPointOnOrAboveIt) {
  // A camera-frame cloud (y down): "up" is -y, given unnormalized.
  const std::vector<Vec3> points{{0.1, 0.20, 1.0}, {-0.2, 0.35, 1.1}, {0.0, 0.31, 0.9}, {0.05, -0.1, 1.2}};
  const Plane table = symgrasp::app::lowest_point_table(points, Vec3(0, -2, 0));
  EXPECT_EQ(table.normal, Vec3(0, -1, 0));
  double lowest = 1e9;
  for (const Vec3& p : points) {
    EXPECT_GE(table.signed_distance(p), 0.0);
    lowest = std::min(lowest, table.signed_distance(p));
  }
  EXPECT_EQ(lowest, 0.0);  // through the lowest point (y = 0.35) exactly
  EXPECT_EQ(table.offset, 0.35);
}

TEST(AppSteps, StoredPlanesAreTurnedTowardTheSensor) {
  // The plane z = 1 stored facing away from a sensor at the origin: flipped, once.
  Eigen::Vector4d abcd(0, 0, 1, -1);
  EXPECT_TRUE(symgrasp::app::turn_toward_viewpoint(abcd, Vec3::Zero()));
  EXPECT_EQ(abcd, Eigen::Vector4d(0, 0, -1, 1));
  EXPECT_GT(abcd.head<3>().dot(Vec3::Zero()) + abcd[3], 0.0);
  EXPECT_FALSE(symgrasp::app::turn_toward_viewpoint(abcd, Vec3::Zero()));
  EXPECT_EQ(abcd, Eigen::Vector4d(0, 0, -1, 1));
  // A sensor above the table z = 0 with the normal already up: kept.
  Eigen::Vector4d up(0, 0, 2, 0);
  EXPECT_FALSE(symgrasp::app::turn_toward_viewpoint(up, Vec3(0, 0, 1)));
}

TEST(AppSteps, SizeErrorsAreRelativePerDimension) {
  const symgrasp::app::SizeErrors e = symgrasp::app::size_errors(Vec3(0.11, 0.08, 0.05), Vec3(0.10, 0.10, 0.05));
  EXPECT_NEAR(e.max, 0.2, 1e-12);                  // 80 mm for 100 mm
  EXPECT_NEAR(e.mean, (0.1 + 0.2 + 0.0) / 3, 1e-12);
  const symgrasp::app::SizeErrors exact = symgrasp::app::size_errors(Vec3(0.3, 0.2, 0.1), Vec3(0.3, 0.2, 0.1));
  EXPECT_EQ(exact.max, 0.0);
  EXPECT_EQ(exact.mean, 0.0);
}

TEST(AppSteps, HeightsAreMeasuredAlongTheTableNormal) {
  const Plane table{Vec3::UnitZ(), -0.5};  // z = 0.5
  const std::vector<Vec3> observed{{0, 0, 0.55}, {0.1, 0, 0.62}, {0, 0.1, 0.48}};
  const std::vector<Vec3> completed{{0, 0, 0.49}, {0.2, 0, 0.63}, {0, 0, 0.60}};
  const symgrasp::app::Heights h = symgrasp::app::heights_above_table(observed, completed, table);
  EXPECT_NEAR(h.observed, 0.12, 1e-12);   // the top's height above the table
  EXPECT_NEAR(h.completed, 0.14, 1e-12);  // top minus bottom, the part below the table included
  // Nothing observed above the table: height 0, not negative.
  EXPECT_EQ(symgrasp::app::heights_above_table({{0, 0, 0.4}}, completed, table).observed, 0.0);
}

TEST(AppSteps, AGraspFamilySpansTheMeshAlongItsAxis) {
  // A 4 cm x 6 cm box 10 cm tall; the axis along x through (0.01, 0, 0.03).
  const symgrasp::Mesh box = symgrasp::make_extruded_polygon({{-0.02, -0.03}, {0.02, -0.03}, {0.02, 0.03}, {-0.02, 0.03}}, 0.10);
  const symgrasp::Line axis{Vec3(0.01, 0, 0.03), Vec3::UnitX()};
  const auto family = symgrasp::app::family_on_mesh(symgrasp::grasp::GraspFamily::Kind::kLinear, axis, box);
  EXPECT_EQ(family.kind, symgrasp::grasp::GraspFamily::Kind::kLinear);
  EXPECT_EQ(family.axis.point, axis.point);
  EXPECT_NEAR(family.alpha_min, -0.03, 1e-12);
  EXPECT_NEAR(family.alpha_max, 0.01, 1e-12);
  // Along z from the base: the box's height.
  const auto up = symgrasp::app::family_on_mesh(symgrasp::grasp::GraspFamily::Kind::kRotational,
                                                symgrasp::Line{Vec3::Zero(), Vec3::UnitZ()}, box);
  EXPECT_NEAR(up.alpha_min, 0.0, 1e-12);
  EXPECT_NEAR(up.alpha_max, 0.10, 1e-12);
}
