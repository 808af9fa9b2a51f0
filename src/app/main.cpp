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

/// `bench run`'s options as CLI11 reads them; to_run_command turns them into app::RunOptions.
struct RunVerb {
  CLI::App* command = nullptr;
  symgrasp::app::RunOptions run;
  std::string out, meshes;
  int threads = -1;
  long long seed = -1;
  bool resume = false;
  std::string shard;
  std::string report = "on";
};

/// `bench complete`'s options as CLI11 reads them (vectors and strings before they become
/// app::CompleteOptions' points, planes and paths).
struct CompleteVerb {
  CLI::App* command = nullptr;
  symgrasp::app::CompleteOptions complete;
  std::vector<double> viewpoint, up, table;
  std::string symmetry, scene_path, table_file, complete_config, camera_pose;
  std::vector<std::string> cloud_paths;
  long long seed = 1;
};

/// `bench grasp`'s options as CLI11 reads them.
struct GraspVerb {
  CLI::App* command = nullptr;
  symgrasp::app::GraspOptions grasp;
  std::vector<double> axis_point, axis_direction;
  std::string arm = "on";
  long long seed = 1;
};

/// `bench merge`'s options as CLI11 reads them.
struct MergeVerb {
  CLI::App* command = nullptr;
  symgrasp::app::MergeOptions merge;
  std::string report = "on", meshes;
};

/// `bench list`'s options as CLI11 reads them.
struct ListVerb {
  CLI::App* command = nullptr;
  std::string what = "all", meshes;
};

/// `bench check`'s options as CLI11 reads them.
struct CheckVerb {
  CLI::App* command = nullptr;
  std::string baseline, results_file, reason = "baseline written by bench check --update";
  bool update = false;
};

/// The process settings every verb runs under: signals, the heap, the log's sink and pattern.
void configure_process() {
  // A file-size limit (ulimit -f) makes writes fail with EFBIG, reported with the file's name,
  // instead of killing the run without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  // Keep freed frame-sized buffers (depth images, clouds) in the heap instead of returning them to
  // the kernel: fresh pages fault on every frame (measured: a simulated frame 60 ms -> 11 ms).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  spdlog::set_default_logger(spdlog::stderr_color_mt("bench"));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
}

/// Defines `bench run` and its options on `cli`.
void define_run_verb(CLI::App& cli, RunVerb& v) {
  auto* run_cmd = cli.add_subcommand("run", "run the experiment a config file describes");
  v.command = run_cmd;
  run_cmd->add_option("-c,--config", v.run.config, "experiment config (YAML)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("-o,--out", v.out, "output folder (default results/<config name>/)");
  run_cmd->add_option("-j,--threads", v.threads, "worker threads (default: config `threads`, 0 = all cores)")
      ->check(CLI::Range(0, 4096));
  run_cmd->add_option("-s,--seed", v.seed, "seed of every random stream (default: config `seed`)")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_flag("--resume", v.resume, "continue a killed run in --out: trials its journal (trials.jsonl) holds are kept");
  run_cmd->add_option("--shard", v.shard, "run slice K of N of the trials (K/N, 1 <= K <= N); combine with bench merge");
  run_cmd->add_option("--report", v.report, "figures/ and index.html: on | off (off skips rendering)")
      ->check(CLI::IsMember({"on", "off"}));
  run_cmd->add_option("--meshes", v.meshes, "folder with MANIFEST.yaml of the YCB meshes (default $SYMGRASP_MESHES, "
                                            "else ../shared/meshes)");
}

/// Defines `bench complete` and its options on `cli`.
void define_complete_verb(CLI::App& cli, CompleteVerb& v) {
  auto* complete_cmd = cli.add_subcommand(
      "complete", "complete a cloud from a file (PLY, PCD or text x y z [nx ny nz]) or every object of a depth frame; "
                  "exit 0 with a completion, 4 when the method could not complete the cloud, 2 for bad input");
  v.command = complete_cmd;
  symgrasp::app::CompleteOptions& complete = v.complete;
  complete_cmd->add_option("--cloud", v.cloud_paths, "the object's partial cloud, or a folder of clouds (.ply, .pcd, .xyz); "
                           "repeatable: several are completed in one process into --out/STEM/ with --out/clouds.json")
      ->check(CLI::ExistingPath)->take_all();
  complete_cmd->add_option("--scene", v.scene_path, "a depth frame (16-bit PNG in mm or 32-bit float TIFF in m): the "
                           "table and the objects are found by the perception stage, each object completed")
      ->check(CLI::ExistingFile);
  complete_cmd->add_option("--method", complete.method,
                           "superquadric | superquadric+symmetry (default) | extrusion | visible-only");
  complete_cmd->add_option("--symmetry", v.symmetry, "legacy switch: on turns superquadric into superquadric+symmetry, "
                           "off the reverse")->check(CLI::IsMember({"on", "off"}));
  complete_cmd->add_option("--viewpoint", v.viewpoint, "sensor position X,Y,Z in the cloud's frame (default 0,0,0)")
      ->delimiter(',')->expected(3);
  complete_cmd->add_option("--up", v.up, "table normal X,Y,Z when no table plane is given (default 0,0,1); the "
                           "table is then unknown and no table constraint is applied")->delimiter(',')->expected(3);
  complete_cmd->add_option("--table", v.table, "the table plane A,B,C,D (a x + b y + c z + d = 0) in the cloud's frame "
                           "and units, normal toward the viewpoint")->delimiter(',')->expected(4);
  complete_cmd->add_option("--table-file", v.table_file, "file with one line 'a b c d': the table plane, as --table")
      ->check(CLI::ExistingFile);
  complete_cmd->add_option("--config", v.complete_config, "YAML with the sections symmetry, superquadric, extrusion, "
                           "perception (an experiment's config may be given; its other sections are ignored)")
      ->check(CLI::ExistingFile);
  complete_cmd->add_option("--intrinsics", complete.intrinsics, "FX,FY,CX,CY of a --scene in pixels (default the "
                           "Kinect v1's 525,525,320,240 at 640 x 480)")->delimiter(',')->expected(4);
  complete_cmd->add_option("--camera-pose", v.camera_pose, "file with the 4 x 4 world_T_camera of a --scene, row by "
                           "row (default identity: the camera frame)")->check(CLI::ExistingFile);
  complete_cmd->add_option("--seed", v.seed, "seed of the completion's random stream (default 1)")
      ->check(CLI::NonNegativeNumber);
  complete_cmd->add_option("--units", complete.units, "units of the cloud file: m (default) | cm | mm | auto (the unit "
                           "that puts the cloud 0.5-4 m from the viewpoint, as a depth sensor sees it)")
      ->check(CLI::IsMember({"m", "cm", "mm", "auto"}));
  complete_cmd->add_option("-o,--out", complete.out, "output folder")->required();
}

/// Defines `bench grasp` and its options on `cli`.
void define_grasp_verb(CLI::App& cli, GraspVerb& v) {
  symgrasp::app::GraspOptions& grasp = v.grasp;
  auto* grasp_cmd = cli.add_subcommand("grasp", "plan grasps for a mesh standing at a table location, as JSON");
  v.command = grasp_cmd;
  grasp_cmd->add_option("--mesh", grasp.mesh, "the object's mesh (OBJ, PLY, STL, glTF, ...)")->required()->check(CLI::ExistingFile);
  grasp_cmd->add_option("--units", grasp.units, "units of the mesh file: auto | mm | cm | m")
      ->check(CLI::IsMember({"auto", "mm", "cm", "m"}));
  grasp_cmd->add_option("--location", grasp.location, "table location, e.g. C3 (see bench list locations)");
  grasp_cmd->add_option("--family", grasp.family, "grasp family: rotational | linear | none")
      ->check(CLI::IsMember({"rotational", "linear", "none"}));
  grasp_cmd->add_option("--axis-point", v.axis_point, "family axis point X,Y,Z in the normalized object frame, m "
                                                      "(default 0,0,0: the footprint's centre on the table)")
      ->delimiter(',')->expected(3);
  grasp_cmd->add_option("--axis-direction", v.axis_direction, "family axis direction X,Y,Z, object frame (default 0,0,1)")
      ->delimiter(',')->expected(3);
  grasp_cmd->add_option("--arm", v.arm, "filter by the LWA3's IK and run the eq. 4 search: on | off")->check(CLI::IsMember({"on", "off"}));
  grasp_cmd->add_option("--margin", grasp.opening_margin, "jaw opening margin over the width, m")->check(CLI::Range(0.0, 0.2));
  grasp_cmd->add_option("--seed", v.seed, "seed of the site sampling and the search start")->check(CLI::NonNegativeNumber);
  grasp_cmd->add_option("--judge", grasp.judge, "execute grasps on the mesh (no calibration error) and judge them: "
                                               "none | physics | geometric | force-closure | all")
      ->check(CLI::IsMember({"none", "physics", "geometric", "force-closure", "all"}));
  grasp_cmd->add_option("--executions", grasp.executions, "grasps executed with --judge (the plan's first ones)")
      ->check(CLI::Range(1, 10000));
  grasp_cmd->add_option("-o,--out", grasp.out, "output folder")->required();
}

/// Defines `bench merge` and its options on `cli`.
void define_merge_verb(CLI::App& cli, MergeVerb& v) {
  auto* merge_cmd = cli.add_subcommand("merge", "combine the output folders of bench run --shard K/N into one run");
  v.command = merge_cmd;
  merge_cmd->add_option("shards", v.merge.shards, "shard output folders (each with trials.jsonl)")->required()->check(CLI::ExistingDirectory);
  merge_cmd->add_option("-o,--out", v.merge.out, "output folder of the combined run")->required();
  merge_cmd->add_option("--report", v.report, "figures/ and index.html: on | off")->check(CLI::IsMember({"on", "off"}));
  merge_cmd->add_option("--meshes", v.meshes, "folder with MANIFEST.yaml of the YCB meshes");
}

/// Defines `bench list` and its options on `cli`.
void define_list_verb(CLI::App& cli, ListVerb& v) {
  auto* list_cmd = cli.add_subcommand("list", "list experiments, datasets, objects, locations and metrics");
  v.command = list_cmd;
  list_cmd->add_option("what", v.what, "all | experiments | datasets | objects | locations | metrics");
  list_cmd->add_option("--meshes", v.meshes, "folder with MANIFEST.yaml of the YCB meshes");
}

/// Defines `bench check` and its options on `cli`.
void define_check_verb(CLI::App& cli, CheckVerb& v) {
  auto* check_cmd = cli.add_subcommand("check", "compare a run's summaries with a committed baseline (exit 3 on a regression)");
  v.command = check_cmd;
  check_cmd->add_option("-b,--baseline", v.baseline, "baseline file, e.g. results/baseline/ci-dataset.json")->required();
  check_cmd->add_option("-r,--results", v.results_file, "results.json of the run to check")->required()->check(CLI::ExistingFile);
  check_cmd->add_flag("--update", v.update, "write the baseline from the results instead of checking (keeps tolerances)");
  check_cmd->add_option("--reason", v.reason, "why the baseline changes (stored in the file)");
}

/// Whether every number of the vector options is finite (CLI11 reads "nan" and "inf" as numbers);
/// logs the first that is not.
bool options_are_finite(const CompleteVerb& c, const GraspVerb& g) {
  for (const auto& [option, values] : std::vector<std::pair<const char*, const std::vector<double>*>>{
           {"--viewpoint", &c.viewpoint}, {"--up", &c.up}, {"--table", &c.table}, {"--intrinsics", &c.complete.intrinsics},
           {"--axis-point", &g.axis_point}, {"--axis-direction", &g.axis_direction}})
    for (double v : *values)
      if (!std::isfinite(v)) {
        spdlog::error("{}: expected finite numbers, found {}", option, v);
        return false;
      }
  return true;
}

/// `--shard K/N` into `run.shard`; false (with the error logged) unless 1 <= K <= N <= 999999.
bool parse_shard(const std::string& shard, symgrasp::app::RunOptions& run) {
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
    return false;
  }
  run.shard = std::make_pair(k, n);
  return true;
}

/// `bench run`'s command; false when --shard is malformed.
bool to_run_command(RunVerb& v, symgrasp::app::BenchCommand& command) {
  symgrasp::app::RunOptions& run = v.run;
  if (!v.out.empty()) run.out = v.out;
  if (v.threads >= 0) run.threads = v.threads;
  if (v.seed >= 0) run.seed = std::uint64_t(v.seed);
  if (!v.meshes.empty()) run.meshes = v.meshes;
  run.report = v.report == "on";
  run.resume = v.resume;
  if (!v.shard.empty() && !parse_shard(v.shard, run)) return false;
  command.verb = symgrasp::app::BenchCommand::Verb::kRun;
  command.run = run;
  return true;
}

/// `bench complete`'s command: the given vectors become points and planes, the given paths paths.
void to_complete_command(CompleteVerb& v, symgrasp::app::BenchCommand& command) {
  using symgrasp::Vec3;
  symgrasp::app::CompleteOptions& complete = v.complete;
  if (!v.symmetry.empty()) complete.symmetry = v.symmetry == "on";
  for (const std::string& c : v.cloud_paths) complete.clouds.emplace_back(c);
  if (!v.scene_path.empty()) complete.scene = v.scene_path;
  if (!v.table_file.empty()) complete.table_file = v.table_file;
  if (!v.complete_config.empty()) complete.config = v.complete_config;
  if (!v.camera_pose.empty()) complete.camera_pose = v.camera_pose;
  if (v.viewpoint.size() == 3) complete.viewpoint = Vec3(v.viewpoint[0], v.viewpoint[1], v.viewpoint[2]);
  if (v.up.size() == 3) complete.up = Vec3(v.up[0], v.up[1], v.up[2]);
  if (v.table.size() == 4) complete.table = Eigen::Vector4d(v.table[0], v.table[1], v.table[2], v.table[3]);
  complete.seed = std::uint64_t(v.seed);
  command.verb = symgrasp::app::BenchCommand::Verb::kComplete;
  command.complete = complete;
}

/// `bench grasp`'s command: the axis vectors become points, --arm a flag.
void to_grasp_command(GraspVerb& v, symgrasp::app::BenchCommand& command) {
  using symgrasp::Vec3;
  symgrasp::app::GraspOptions& grasp = v.grasp;
  if (v.axis_point.size() == 3) grasp.axis_point = Vec3(v.axis_point[0], v.axis_point[1], v.axis_point[2]);
  if (v.axis_direction.size() == 3) grasp.axis_direction = Vec3(v.axis_direction[0], v.axis_direction[1], v.axis_direction[2]);
  grasp.arm = v.arm == "on";
  grasp.seed = std::uint64_t(v.seed);
  command.verb = symgrasp::app::BenchCommand::Verb::kGrasp;
  command.grasp = grasp;
}

/// `bench merge`'s command.
void to_merge_command(MergeVerb& v, symgrasp::app::BenchCommand& command) {
  v.merge.report = v.report == "on";
  if (!v.meshes.empty()) v.merge.meshes = v.meshes;
  command.verb = symgrasp::app::BenchCommand::Verb::kMerge;
  command.merge = v.merge;
}

/// `bench list`'s command.
void to_list_command(const ListVerb& v, symgrasp::app::BenchCommand& command) {
  command.verb = symgrasp::app::BenchCommand::Verb::kList;
  command.list_what = v.what;
  if (!v.meshes.empty()) command.list_meshes = v.meshes;
}

/// `bench check`'s command.
void to_check_command(const CheckVerb& v, symgrasp::app::BenchCommand& command) {
  command.verb = symgrasp::app::BenchCommand::Verb::kCheck;
  command.check_baseline = v.baseline;
  command.check_results = v.results_file;
  command.check_update = v.update;
  command.check_reason = v.reason;
}

}  // namespace

/// Parses the command line into an app::BenchCommand and runs it in the verbs library; 2 for a bad
/// command line, 0 for --help and --version.
int main(int argc, char** argv) {
  using namespace symgrasp;
  configure_process();

  const BuildInfo& build = build_info();
  CLI::App cli{"symgrasp bench: shape completion and grasp planning from single depth views "
               "(reproduces Huamán Quispe et al., ICRA 2015)"};
  cli.set_version_flag("--version", fmt::format("symgrasp {} (revision {})", build.version, build.revision));
  cli.require_subcommand(1);
  cli.fallthrough();  // global flags (-q) are accepted after the verb too
  bool quiet = false;
  cli.add_flag("-q,--quiet", quiet, "only warnings and errors on stderr");

  // The verbs in the order --help lists them.
  RunVerb run;
  CompleteVerb complete;
  GraspVerb grasp;
  MergeVerb merge;
  ListVerb list;
  CheckVerb check;
  define_run_verb(cli, run);
  define_complete_verb(cli, complete);
  define_grasp_verb(cli, grasp);
  define_merge_verb(cli, merge);
  define_list_verb(cli, list);
  define_check_verb(cli, check);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    return rc == 0 ? 0 : int(ExitCode::kBadInput);
  }
  if (quiet) spdlog::set_level(spdlog::level::warn);
  if (!options_are_finite(complete, grasp)) return int(ExitCode::kBadInput);

  app::BenchCommand command;
  if (*run.command) {
    if (!to_run_command(run, command)) return int(ExitCode::kBadInput);
  } else if (*list.command) {
    to_list_command(list, command);
  } else if (*check.command) {
    to_check_command(check, command);
  } else if (*merge.command) {
    to_merge_command(merge, command);
  } else if (*grasp.command) {
    to_grasp_command(grasp, command);
  } else if (*complete.command) {
    to_complete_command(complete, command);
  } else {
    return int(ExitCode::kInternal);
  }
  return run_in_verbs_library(command);
}
