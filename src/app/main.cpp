// bench: the symgrasp command line. It parses options into an app::BenchCommand and hands it to
// the verbs library, loaded only then (bench_verbs.cpp): the pipeline's ~180 shared libraries cost
// the dynamic loader 0.2-0.3 s that --version and --help do not need.
#include <CLI/CLI.hpp>
#include <dlfcn.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <fmt/format.h>
#include <malloc.h>

#include <cstdio>

#include "app/app.hpp"

namespace {

/// Runs `command` in libsymgrasp_bench_verbs.so beside this executable.
int run_in_verbs_library(const symgrasp::app::BenchCommand& command) {
  using symgrasp::ExitCode;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path library = (ec ? std::filesystem::path(".") : exe.parent_path()) / "libsymgrasp_bench_verbs.so";
  // RTLD_LAZY: functions bind on first call; binding all of ~180 libraries eagerly took 0.5 s.
  void* handle = ::dlopen(library.c_str(), RTLD_LAZY | RTLD_LOCAL);
  if (!handle) {
    spdlog::error("cannot load the verbs library {}: {} (rebuild: scripts/build)", library.string(), ::dlerror());
    return int(ExitCode::kInternal);
  }
  using Entry = int (*)(const void*, std::size_t, const char*);
  const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "symgrasp_bench_verb"));
  if (!entry) {
    spdlog::error("{} has no symgrasp_bench_verb: rebuild (scripts/build)", library.string());
    return int(ExitCode::kInternal);
  }
  // The library stays loaded until exit: its static objects (TBB, OSMesa, spdlog sinks) outlive main.
  return entry(&command, sizeof(command), symgrasp::build_info().revision.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) makes writes fail with EFBIG, reported with the file's name,
  // instead of killing the run without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  using namespace symgrasp;
  // Keep freed frame-sized buffers (depth images, clouds) in the heap instead of returning them to
  // the kernel: fresh pages fault on every frame (measured: a simulated frame 60 ms -> 11 ms).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  spdlog::set_default_logger(spdlog::stderr_color_mt("bench"));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");

  const BuildInfo& build = build_info();
  CLI::App cli{"symgrasp bench: shape completion and grasp planning from single depth views "
               "(reproduces Huamán Quispe et al., ICRA 2015)"};
  cli.set_version_flag("--version", fmt::format("symgrasp {} (revision {})", build.version, build.revision));
  cli.require_subcommand(1);
  cli.fallthrough();  // global flags (-q) are accepted after the verb too
  bool quiet = false;
  cli.add_flag("-q,--quiet", quiet, "only warnings and errors on stderr");

  app::RunOptions run;
  std::string out, meshes;
  int threads = -1;
  long long seed = -1;
  auto* run_cmd = cli.add_subcommand("run", "run the experiment a config file describes");
  run_cmd->add_option("-c,--config", run.config, "experiment config (YAML)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("-o,--out", out, "output folder (default results/<config name>/)");
  run_cmd->add_option("-j,--threads", threads, "worker threads (default: config `threads`, 0 = all cores)")
      ->check(CLI::Range(0, 4096));
  run_cmd->add_option("-s,--seed", seed, "seed of every random stream (default: config `seed`)")
      ->check(CLI::NonNegativeNumber);
  bool resume = false;
  std::string shard;
  run_cmd->add_flag("--resume", resume, "continue a killed run in --out: trials its journal (trials.jsonl) holds are kept");
  run_cmd->add_option("--shard", shard, "run slice K of N of the trials (K/N, 1 <= K <= N); combine with bench merge");
  std::string report = "on";
  run_cmd->add_option("--report", report, "figures/ and index.html: on | off (off skips rendering)")
      ->check(CLI::IsMember({"on", "off"}));
  run_cmd->add_option("--meshes", meshes, "folder with MANIFEST.yaml of the YCB meshes (default $SYMGRASP_MESHES, "
                                          "else ../shared/meshes)");

  app::CompleteOptions complete;
  std::vector<double> viewpoint, up, table;
  std::string symmetry, scene_path, table_file, complete_config, camera_pose;
  std::vector<std::string> cloud_paths;
  long long complete_seed = 1;
  auto* complete_cmd = cli.add_subcommand(
      "complete", "complete a cloud from a file (PLY, PCD or text x y z [nx ny nz]) or every object of a depth frame; "
                  "exit 0 with a completion, 4 when the method could not complete the cloud, 2 for bad input");
  complete_cmd->add_option("--cloud", cloud_paths, "the object's partial cloud, or a folder of clouds (.ply, .pcd, .xyz); "
                           "repeatable: several are completed in one process into --out/STEM/ with --out/clouds.json")
      ->check(CLI::ExistingPath)->take_all();
  complete_cmd->add_option("--scene", scene_path, "a depth frame (16-bit PNG in mm or 32-bit float TIFF in m): the "
                           "table and the objects are found by the perception stage, each object completed")
      ->check(CLI::ExistingFile);
  complete_cmd->add_option("--method", complete.method,
                           "superquadric | superquadric+symmetry (default) | extrusion | visible-only");
  complete_cmd->add_option("--symmetry", symmetry, "legacy switch: on turns superquadric into superquadric+symmetry, "
                           "off the reverse")->check(CLI::IsMember({"on", "off"}));
  complete_cmd->add_option("--viewpoint", viewpoint, "sensor position X,Y,Z in the cloud's frame (default 0,0,0)")
      ->delimiter(',')->expected(3);
  complete_cmd->add_option("--up", up, "table normal X,Y,Z when no table plane is given (default 0,0,1); the "
                           "table is then unknown and no table constraint is applied")->delimiter(',')->expected(3);
  complete_cmd->add_option("--table", table, "the table plane A,B,C,D (a x + b y + c z + d = 0) in the cloud's frame "
                           "and units, normal toward the viewpoint")->delimiter(',')->expected(4);
  complete_cmd->add_option("--table-file", table_file, "file with one line 'a b c d': the table plane, as --table")
      ->check(CLI::ExistingFile);
  complete_cmd->add_option("--config", complete_config, "YAML with the sections symmetry, superquadric, extrusion, "
                           "perception (an experiment's config may be given; its other sections are ignored)")
      ->check(CLI::ExistingFile);
  complete_cmd->add_option("--intrinsics", complete.intrinsics, "FX,FY,CX,CY of a --scene in pixels (default the "
                           "Kinect v1's 525,525,320,240 at 640 x 480)")->delimiter(',')->expected(4);
  complete_cmd->add_option("--camera-pose", camera_pose, "file with the 4 x 4 world_T_camera of a --scene, row by "
                           "row (default identity: the camera frame)")->check(CLI::ExistingFile);
  complete_cmd->add_option("--seed", complete_seed, "seed of the completion's random stream (default 1)")
      ->check(CLI::NonNegativeNumber);
  complete_cmd->add_option("--units", complete.units, "units of the cloud file: m (default) | cm | mm | auto (the unit "
                           "that puts the cloud 0.5-4 m from the viewpoint, as a depth sensor sees it)")
      ->check(CLI::IsMember({"m", "cm", "mm", "auto"}));
  complete_cmd->add_option("-o,--out", complete.out, "output folder")->required();

  app::GraspOptions grasp;
  std::vector<double> axis_point, axis_direction;
  std::string arm = "on";
  long long grasp_seed = 1;
  auto* grasp_cmd = cli.add_subcommand("grasp", "plan grasps for a mesh standing at a table location, as JSON");
  grasp_cmd->add_option("--mesh", grasp.mesh, "the object's mesh (OBJ, PLY, STL, glTF, ...)")->required()->check(CLI::ExistingFile);
  grasp_cmd->add_option("--units", grasp.units, "units of the mesh file: auto | mm | cm | m")
      ->check(CLI::IsMember({"auto", "mm", "cm", "m"}));
  grasp_cmd->add_option("--location", grasp.location, "table location, e.g. C3 (see bench list locations)");
  grasp_cmd->add_option("--family", grasp.family, "grasp family: rotational | linear | none")
      ->check(CLI::IsMember({"rotational", "linear", "none"}));
  grasp_cmd->add_option("--axis-point", axis_point, "family axis point X,Y,Z in the normalized object frame, m "
                                                    "(default 0,0,0: the footprint's centre on the table)")
      ->delimiter(',')->expected(3);
  grasp_cmd->add_option("--axis-direction", axis_direction, "family axis direction X,Y,Z, object frame (default 0,0,1)")
      ->delimiter(',')->expected(3);
  grasp_cmd->add_option("--arm", arm, "filter by the LWA3's IK and run the eq. 4 search: on | off")->check(CLI::IsMember({"on", "off"}));
  grasp_cmd->add_option("--margin", grasp.opening_margin, "jaw opening margin over the width, m")->check(CLI::Range(0.0, 0.2));
  grasp_cmd->add_option("--seed", grasp_seed, "seed of the site sampling and the search start")->check(CLI::NonNegativeNumber);
  grasp_cmd->add_option("--judge", grasp.judge, "execute grasps on the mesh (no calibration error) and judge them: "
                                               "none | physics | geometric | force-closure | all")
      ->check(CLI::IsMember({"none", "physics", "geometric", "force-closure", "all"}));
  grasp_cmd->add_option("--executions", grasp.executions, "grasps executed with --judge (the plan's first ones)")
      ->check(CLI::Range(1, 10000));
  grasp_cmd->add_option("-o,--out", grasp.out, "output folder")->required();

  app::MergeOptions merge;
  std::string merge_report = "on", merge_meshes;
  auto* merge_cmd = cli.add_subcommand("merge", "combine the output folders of bench run --shard K/N into one run");
  merge_cmd->add_option("shards", merge.shards, "shard output folders (each with trials.jsonl)")->required()->check(CLI::ExistingDirectory);
  merge_cmd->add_option("-o,--out", merge.out, "output folder of the combined run")->required();
  merge_cmd->add_option("--report", merge_report, "figures/ and index.html: on | off")->check(CLI::IsMember({"on", "off"}));
  merge_cmd->add_option("--meshes", merge_meshes, "folder with MANIFEST.yaml of the YCB meshes");

  std::string what = "all", list_meshes;
  auto* list_cmd = cli.add_subcommand("list", "list experiments, datasets, objects, locations and metrics");
  list_cmd->add_option("what", what, "all | experiments | datasets | objects | locations | metrics");
  list_cmd->add_option("--meshes", list_meshes, "folder with MANIFEST.yaml of the YCB meshes");

  std::string baseline, results_file, reason = "baseline written by bench check --update";
  bool update = false;
  auto* check_cmd = cli.add_subcommand("check", "compare a run's summaries with a committed baseline (exit 3 on a regression)");
  check_cmd->add_option("-b,--baseline", baseline, "baseline file, e.g. results/baseline/ci-dataset.json")->required();
  check_cmd->add_option("-r,--results", results_file, "results.json of the run to check")->required()->check(CLI::ExistingFile);
  check_cmd->add_flag("--update", update, "write the baseline from the results instead of checking (keeps tolerances)");
  check_cmd->add_option("--reason", reason, "why the baseline changes (stored in the file)");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    return rc == 0 ? 0 : int(ExitCode::kBadInput);
  }
  if (quiet) spdlog::set_level(spdlog::level::warn);
  // Every vector an option gives is finite (CLI11 reads "nan" and "inf" as numbers).
  for (const auto& [option, values] : std::vector<std::pair<const char*, const std::vector<double>*>>{
           {"--viewpoint", &viewpoint}, {"--up", &up}, {"--table", &table}, {"--intrinsics", &complete.intrinsics},
           {"--axis-point", &axis_point}, {"--axis-direction", &axis_direction}})
    for (double v : *values)
      if (!std::isfinite(v)) {
        spdlog::error("{}: expected finite numbers, found {}", option, v);
        return int(ExitCode::kBadInput);
      }

  app::BenchCommand command;
  if (*run_cmd) {
    if (!out.empty()) run.out = out;
    if (threads >= 0) run.threads = threads;
    if (seed >= 0) run.seed = std::uint64_t(seed);
    if (!meshes.empty()) run.meshes = meshes;
    run.report = report == "on";
    run.resume = resume;
    if (!shard.empty()) {
      int k = 0, n = 0;
      const auto slash = shard.find('/');
      const auto digits = [](const std::string& t) {
        return !t.empty() && t.size() <= 6 && t.find_first_not_of("0123456789") == std::string::npos;
      };
      const std::string ks = slash == std::string::npos ? "" : shard.substr(0, slash);
      const std::string ns = slash == std::string::npos ? "" : shard.substr(slash + 1);
      if (digits(ks) && digits(ns)) k = std::stoi(ks), n = std::stoi(ns);
      if (!digits(ks) || !digits(ns) || n < 1 || k < 1 || k > n) {
        spdlog::error("--shard '{}': expected K/N with 1 <= K <= N <= 999999, e.g. 2/8", shard);
        return int(ExitCode::kBadInput);
      }
      run.shard = std::make_pair(k, n);
    }
    command.verb = app::BenchCommand::Verb::kRun;
    command.run = run;
  } else if (*list_cmd) {
    command.verb = app::BenchCommand::Verb::kList;
    command.list_what = what;
    if (!list_meshes.empty()) command.list_meshes = list_meshes;
  } else if (*check_cmd) {
    command.verb = app::BenchCommand::Verb::kCheck;
    command.check_baseline = baseline;
    command.check_results = results_file;
    command.check_update = update;
    command.check_reason = reason;
  } else if (*merge_cmd) {
    merge.report = merge_report == "on";
    if (!merge_meshes.empty()) merge.meshes = merge_meshes;
    command.verb = app::BenchCommand::Verb::kMerge;
    command.merge = merge;
  } else if (*grasp_cmd) {
    if (axis_point.size() == 3) grasp.axis_point = Vec3(axis_point[0], axis_point[1], axis_point[2]);
    if (axis_direction.size() == 3) grasp.axis_direction = Vec3(axis_direction[0], axis_direction[1], axis_direction[2]);
    grasp.arm = arm == "on";
    grasp.seed = std::uint64_t(grasp_seed);
    command.verb = app::BenchCommand::Verb::kGrasp;
    command.grasp = grasp;
  } else if (*complete_cmd) {
    if (!symmetry.empty()) complete.symmetry = symmetry == "on";
    for (const std::string& c : cloud_paths) complete.clouds.emplace_back(c);
    if (!scene_path.empty()) complete.scene = scene_path;
    if (!table_file.empty()) complete.table_file = table_file;
    if (!complete_config.empty()) complete.config = complete_config;
    if (!camera_pose.empty()) complete.camera_pose = camera_pose;
    if (viewpoint.size() == 3) complete.viewpoint = Vec3(viewpoint[0], viewpoint[1], viewpoint[2]);
    if (up.size() == 3) complete.up = Vec3(up[0], up[1], up[2]);
    if (table.size() == 4) complete.table = Eigen::Vector4d(table[0], table[1], table[2], table[3]);
    complete.seed = std::uint64_t(complete_seed);
    command.verb = app::BenchCommand::Verb::kComplete;
    command.complete = complete;
  } else {
    return int(ExitCode::kInternal);
  }
  return run_in_verbs_library(command);
}
