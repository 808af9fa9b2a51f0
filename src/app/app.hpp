// symgrasp app: the `bench` verbs (run, list, check) and the experiment registry. This module only
// wires the others together: configs and datasets from io, algorithms from their modules,
// records and files from results.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/core.hpp"
#include "io/io.hpp"
#include "report/report.hpp"
#include "results/results.hpp"

namespace symgrasp {
namespace pipeline {
struct CompletionSpec;
struct Completion;
}  // namespace pipeline
namespace perception {
struct PerceptionOptions;
}  // namespace perception
}  // namespace symgrasp

namespace symgrasp::app {

namespace fs = std::filesystem;

/// Options of `bench run`; unset optionals fall back to the config, then to defaults.
struct RunOptions {
  fs::path config;
  std::optional<fs::path> out;          ///< default results/<config name>/
  std::optional<int> threads;           ///< default config `threads`, 0 = all cores
  std::optional<std::uint64_t> seed;    ///< default config `seed`
  std::optional<fs::path> meshes;       ///< YCB folder, overrides config and $SYMGRASP_MESHES
  bool report = true;                   ///< figures/ and index.html (`--report off` skips rendering)
  /// Continue a killed run in `out`: trials its journal (trials.jsonl) holds are not run again.
  bool resume = false;
  /// Run only slice `first` of `second` (1-based) of every experiment's trials (`--shard K/N`).
  std::optional<std::pair<int, int>> shard;
};

/// Options of `bench merge`: shard output folders combined into one run.
struct MergeOptions {
  std::vector<fs::path> shards;  ///< output folders of `bench run --shard K/N`, each with trials.jsonl
  fs::path out;
  bool report = true;
  std::optional<fs::path> meshes;
};
/// `bench merge`: the shards' trials, checked to come from one config and seed and to cover every
/// trial once, go through the experiment's tables as one run would. 0 ok, 2 bad input.
int merge_command(const MergeOptions& options);

class ObjectResolver;

/// An object ready for trials: its spec and its mesh in the object frame.
struct LoadedObject {
  io::ObjectSpec spec;
  io::NormalizedMesh mesh;
  double load_ms = 0.0;  ///< import + normalization time
};

/// One unit of work of an experiment: an object at a location, repeated `trial` times.
struct TrialSpec {
  std::size_t object = 0;  ///< index into ExperimentContext::objects
  std::string location;    ///< table location name, or "-" where none applies
  int trial = 0;
  /// A method or input compared on the same data (e.g. "symmetry" / "plain"); not part of the
  /// stream key, so every variant of a trial sees the same simulated data.
  std::string variant;
};

/// Everything an experiment may use while it runs, and where it leaves its results.
class ExperimentContext {
 public:
  ExperimentContext(io::ConfigSection config, std::string name, std::string experiment, fs::path out_dir,
                    std::uint64_t seed, int threads);

  const io::ConfigSection& config() const { return config_; }
  const std::string& name() const { return name_; }
  const std::string& experiment() const { return experiment_; }
  const fs::path& out_dir() const { return out_dir_; }
  std::uint64_t seed() const { return seed_; }
  int threads() const { return threads_; }

  std::vector<LoadedObject> objects;
  std::shared_ptr<const ObjectResolver> resolver;  ///< for objects an experiment loads itself (clutter)
  std::vector<std::string> locations;  ///< from config `locations`
  int trials = 1;                      ///< from config `trials`
  /// The config's `split` ("none" or "name-halves"), for experiments that find their objects themselves.
  std::string split = "none";
  /// Per object, "tuning" or "held" (config `split: name-halves`); empty without a split.
  std::vector<std::string> halves;

  /// The random stream of one (object, location, trial, stage).
  RandomStream stream(const TrialSpec& t, const std::string& stage) const;
  /// Every object × location × trial (× variant, innermost), in a fixed order.
  std::vector<TrialSpec> all_trials(const std::vector<std::string>& variants = {""}) const;
  /// Runs `body` for every trial on up to threads() threads; records come back in trial order.
  /// A body that throws yields a record with status "failed" and the exception's message.
  void run_trials(const std::vector<TrialSpec>& trials,
                  const std::function<results::TrialRecord(const TrialSpec&)>& body);
  /// As run_trials, for bodies that return several rows per trial (Table II: one per execution).
  void run_trials_multi(const std::vector<TrialSpec>& trials,
                        const std::function<std::vector<results::TrialRecord>(const TrialSpec&)>& body);

  // Resume, shards and merges (docs/RESULTS.md "Journal"): every finished trial's rows are
  // appended to the journal; trials found in `prior` are taken from it instead of run.
  /// Rows of trials finished before, by trial key; with `compute_missing` false a trial missing
  /// from it is an error (a merge must not compute).
  void set_prior(std::map<std::string, std::vector<results::TrialRecord>> prior, bool compute_missing);
  /// Appends each finished trial's rows to `path` (one JSON line per trial, each stamped with
  /// `stamp`: the run's config hash, seed and shard), after `header`.
  void set_journal(const fs::path& path, const std::string& header_line, bool truncate, results::Json stamp);
  /// Only trials whose index in each run_trials call is `index - 1` modulo `count`.
  void set_shard(int index, int count) { shard_index_ = index, shard_count_ = count; }
  bool sharded() const { return shard_count_ > 1; }

  std::vector<results::TrialRecord> records;
  std::vector<results::SummaryEntry> summaries;
  /// Writes `content` to out_dir()/`file` atomically and remembers it for the run's listing.
  void write_output(const std::string& file, const std::string& content);
  const std::vector<std::string>& outputs() const { return outputs_; }
  /// Remembers a file written by other means for the run's listing.
  void note_output(const std::string& file) { outputs_.push_back(file); }

  // The run's page (index.html, docs/RESULTS.md): sections in order of first use. Thread-safe.
  /// Whether figures are rendered (`bench run --report off` skips them and the page).
  bool report() const { return report_; }
  void set_report(bool on) { report_ = on; }
  /// A table, as the same header and rows the Markdown table is built from.
  void add_table(const std::string& section, const std::string& caption, const std::vector<std::string>& header,
                 const std::vector<std::vector<std::string>>& rows);
  /// Writes `image` to figures/`file` with its thumbnail and adds it to `section`; a section's
  /// figures appear sorted by file name (the same page whatever the threads). No-op without report().
  void add_figure(const std::string& section, const Image<report::Rgb>& image, const std::string& file,
                  const std::string& caption);
  /// Adds a PNG already written to figures/`file` (its thumbnail is written here). No-op without report().
  void add_figure_file(const std::string& section, const std::string& file, const std::string& caption);
  /// The page's sections so far (figures sorted).
  std::vector<report::Section> page_sections() const;

 private:
  io::ConfigSection config_;
  std::string name_, experiment_;
  fs::path out_dir_;
  std::uint64_t seed_;
  int threads_;
  std::vector<std::string> outputs_;
  bool report_ = true;
  std::map<std::string, std::vector<results::TrialRecord>> prior_;
  bool compute_missing_ = true;
  fs::path journal_;
  results::Json journal_stamp_;
  std::mutex journal_mutex_;
  int shard_index_ = 1, shard_count_ = 1;
  int calls_ = 0;
  void append_journal(const std::string& key, const std::vector<results::TrialRecord>& rows);
  mutable std::mutex page_mutex_;
  std::vector<report::Section> sections_;
  report::Section& section(const std::string& heading);
};

/// An experiment: reads its own config keys (before trials start), runs, fills records,
/// summaries and its tables.
struct Experiment {
  std::string name;
  std::string description;
  bool uses_locations = true;  ///< reads `locations` and `trials`; otherwise one trial per object
  /// Reads the experiment's config keys; called before objects load, so that every config error
  /// is reported before any work. Returns the work as a closure over what it read.
  std::function<std::function<void(ExperimentContext&)>(const io::ConfigSection&)> prepare;
  /// Reads `objects` and loads their meshes before the work; false for an experiment that brings
  /// its own (captures: the views of a folder).
  bool uses_objects = true;
  /// When set and true for a config, the experiment reads `objects`, `locations` and `trials` after
  /// all, whatever the two flags say (captures that simulate their own folder first).
  std::function<bool(const io::ConfigSection&)> simulates_scene = nullptr;
};

const std::vector<Experiment>& experiments();

/// Finds objects by reference ("soda_can", "ycb/013_apple", "household/*") in the datasets a config
/// names (`dataset`, `datasets`, and the --meshes option). Datasets load once, on first use.
class ObjectResolver {
 public:
  ObjectResolver(const io::ConfigSection& config, const std::optional<fs::path>& meshes);
  /// The objects a reference names; InputError listing the dataset's objects when none match.
  std::vector<io::ObjectSpec> resolve(const std::string& reference) const;
  const std::string& default_dataset() const { return default_dataset_; }

 private:
  const std::vector<io::ObjectSpec>& dataset(const std::string& name) const;
  io::DatasetPaths paths_;
  std::string ycb_origin_;  ///< which setting chose paths_.ycb_folder, for errors
  std::string default_dataset_;
  mutable std::map<std::string, std::vector<io::ObjectSpec>> cache_;
};

/// The objects of a config's `objects` list (every object of the default dataset when absent).
std::vector<io::ObjectSpec> resolve_objects(const io::ConfigSection& config, const ObjectResolver& resolver);

/// \brief The tuning / held-aside split of a run's objects (config key `split`).
/// \param specs the run's objects.
/// \param split "none" (no split: returns an empty vector) or "name-halves": the objects sorted by
///        name, the first ceil(n/2) "tuning", the others "held" (a parameter is chosen on the first
///        half and reported on both; the second never moves a default).
/// \return one entry per object, in the order of `specs`.
std::vector<std::string> object_halves(const std::vector<io::ObjectSpec>& specs, const std::string& split);

/// Options of `bench complete` (the pipeline's `complete` on a cloud or a depth frame).
struct CompleteOptions {
  /// --cloud (repeatable): the objects' clouds (PLY, PCD or text), or folders of them (their .ply,
  /// .pcd and .xyz files, sorted). One file: its outputs in `out`; more: in out/STEM/ each, with
  /// out/clouds.json listing every cloud's status, all completed in this one process.
  std::vector<fs::path> clouds;
  std::optional<fs::path> scene;         ///< --scene: a depth image (16-bit PNG mm, float TIFF m)
  std::string method = "superquadric+symmetry";  ///< a name of pipeline::methods()
  std::optional<bool> symmetry;          ///< --symmetry on|off: switches superquadric <-> superquadric+symmetry
  Vec3 viewpoint = Vec3::Zero();         ///< sensor position in the cloud's frame (a sensor-frame cloud: 0)
  std::optional<Vec3> up;                ///< table normal when no table is given (default 0,0,1)
  std::optional<Eigen::Vector4d> table;  ///< --table A,B,C,D: the plane in the cloud's frame and units
  std::optional<fs::path> table_file;    ///< --table-file: one line "a b c d"
  std::optional<fs::path> config;        ///< sections symmetry, superquadric, extrusion, perception
  std::vector<double> intrinsics;        ///< --intrinsics FX,FY,CX,CY of a --scene (default Kinect v1)
  std::optional<fs::path> camera_pose;   ///< --camera-pose: 4x4 world_T_camera of a --scene (default identity)
  std::uint64_t seed = 1;                ///< seed of the completion's random stream
  std::string units = "m";               ///< --units m | cm | mm | auto (io::CloudUnits)
  fs::path out;                          ///< folder for parameters.json, completed.ply, mesh.ply
};

/// `bench complete`: 0 a completion (ok or suspect) of every cloud, 4 the method could not complete
/// a cloud (reason on stderr and in parameters.json), 2 bad input (with several clouds: after the
/// others were completed), 1 internal error.
int complete_command(const CompleteOptions& options);

/// `bench complete --config`'s settings (shared with the Python module): the sections symmetry,
/// superquadric and extrusion into `spec` (read_completion_spec; the method is not read) and
/// perception into `perception`; the config's other sections are skipped (an experiment's config
/// may be given as it is), then any unknown key is an InputError naming file, line and key.
void read_complete_settings(const io::ConfigSection& config, pipeline::CompletionSpec& spec,
                            perception::PerceptionOptions& perception);

/// \brief One cloud completed as `bench complete --cloud` completes it once read (shared with the
/// Python module): `viewpoint` and `table` are in the cloud file's units and are scaled by
/// `metres_per_unit` with the points (`cloud` is already in metres), a warning naming `source` when
/// the cloud's centre lies outside a depth sensor's range (0.3-6 m from the viewpoint), then
/// pipeline::observe_cloud (up, perception.normal_neighbours) and pipeline::complete.
/// \param view_out when given, receives the View that was completed.
/// \throws InputError from observe_cloud (empty cloud, bad up, viewpoint at the centroid, ...).
pipeline::Completion complete_cloud(const Cloud& cloud, double metres_per_unit, const Vec3& viewpoint,
                                    const std::optional<Plane>& table, const Vec3& up,
                                    const pipeline::CompletionSpec& spec,
                                    const perception::PerceptionOptions& perception, const std::string& source,
                                    View* view_out = nullptr);

/// Options of `bench grasp`.
struct GraspOptions {
  fs::path mesh;                          ///< any format assimp reads; normalized like dataset meshes
  std::string units = "auto";             ///< mm | cm | m | auto (docs/CONVENTIONS.md §6)
  std::string location = "C3";            ///< table location the object stands at
  std::string family = "rotational";      ///< rotational | linear | none
  Vec3 axis_point = Vec3::Zero();         ///< family axis, object frame (normalized mesh), m
  Vec3 axis_direction = Vec3::UnitZ();    ///< object frame
  bool arm = true;                        ///< IK-filter with the LWA3 and run the eq. 4 search
  double opening_margin = 0.010;          ///< m, the jaws open to width + this
  std::uint64_t seed = 1;
  fs::path out;                           ///< folder for grasps.json
  /// none | physics | geometric | force-closure | all: execute the first `executions` grasps
  /// (without calibration error) and judge each (Table II's judges).
  std::string judge = "none";
  int executions = 5;
};

/// `bench grasp`: 0 ok, 1 internal error, 2 bad input.
int grasp_command(const GraspOptions& options);

/// `bench run`: returns the exit code (0 ok, 1 internal error, 2 bad input).
int run_command(const RunOptions& options);
/// `bench run` without the mapping of exceptions to exit codes (run_command wraps it; the Python
/// module calls it): 0 when the run finished; InputError for bad input (what `bench run` exits 2
/// on), any other exception for an internal error. `merged`: a merge's trials (nullptr for a run).
int execute_run(const RunOptions& options,
                const std::map<std::string, std::vector<results::TrialRecord>>* merged = nullptr);
/// `bench list WHAT` (all, experiments, datasets, objects, locations, metrics).
int list_command(const std::string& what, const std::optional<fs::path>& meshes);
/// `bench check`: compares results with a baseline; 3 on a regression. With `update`, writes the
/// baseline from the results instead (keeping the tolerances of an existing baseline).
int check_command(const fs::path& baseline, const fs::path& results, bool update, const std::string& reason);

/// \brief One `bench` invocation as its command line gives it: the verb and that verb's options.
/// The `bench` executable parses it without loading the pipeline's libraries (so that --version
/// and --help take milliseconds) and hands it to run_bench_command through the verbs library
/// (bench_verbs.cpp: libsymgrasp_bench_verbs.so beside the executable).
struct BenchCommand {
  enum class Verb { kRun, kComplete, kGrasp, kMerge, kList, kCheck };
  Verb verb = Verb::kRun;
  RunOptions run;
  CompleteOptions complete;
  GraspOptions grasp;
  MergeOptions merge;
  std::string list_what = "all";            ///< bench list WHAT
  std::optional<fs::path> list_meshes;      ///< bench list --meshes
  fs::path check_baseline, check_results;   ///< bench check -b, -r
  bool check_update = false;                ///< bench check --update
  std::string check_reason;                 ///< bench check --reason
};

/// Runs the command's verb: the verb's exit code.
int run_bench_command(const BenchCommand& command);

}  // namespace symgrasp::app
