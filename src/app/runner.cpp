// `bench run`: config -> objects -> experiment -> results.json + tables. Input errors abort
// before any work with exit code 2; failures inside trials become rows.
#include <spdlog/spdlog.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <set>

#include "app/app.hpp"
#include "app/exit_codes.hpp"
#include "app/journal.hpp"

namespace symgrasp::app {

namespace {

// index.html: the run's metadata, the experiment's tables and figures, and the YCB attribution
// where YCB meshes were used (their licence, CC BY 4.0, asks for it).
void write_page(ExperimentContext& ctx, const Experiment& experiment, const results::RunInfo& run, std::size_t failed) {
  report::Page page;
  page.title = fmt::format("{} — {}", ctx.name(), experiment.name);
  page.intro = experiment.description + ".";
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  page.metadata = {{"config", run.config_path},
                   {"experiment", experiment.name},
                   {"seed", std::to_string(ctx.seed())},
                   {"threads", std::to_string(ctx.threads())},
                   {"revision", build_info().revision},
                   {"date", date},
                   {"rows", fmt::format("{} ({} failed)", ctx.records.size(), failed)},
                   {"wall time", fmt::format("{:.1f} s", run.wall_ms / 1000.0)},
                   {"files", fmt::format("{}", fmt::join(ctx.outputs(), ", "))}};
  page.sections = ctx.page_sections();
  bool ycb = false;
  for (const auto& o : ctx.objects) ycb = ycb || o.spec.dataset == "ycb";
  for (const auto& r : ctx.records) ycb = ycb || r.text("object").rfind("ycb/", 0) == 0;
  if (ycb)
    page.attribution = {"YCB object meshes: B. Calli, A. Walsman, A. Singh, S. Srinivasa, P. Abbeel, A. M. Dollar, "
                        "\"The YCB Object and Model Set\", ICAR 2015, and \"Benchmarking in Manipulation Research\", "
                        "IEEE Robotics & Automation Magazine 2015; licensed under CC BY 4.0, "
                        "https://creativecommons.org/licenses/by/4.0/ (used unmodified apart from unit and frame "
                        "normalization)."};
  report::write_html_page(page, ctx.out_dir() / "index.html");
  ctx.note_output("index.html");
}

/// An exclusive flock on OUT/.lock for as long as it lives; a second holder is bad input. Where
/// the file system cannot lock, a warning.
class OutputLock {
 public:
  explicit OutputLock(const fs::path& out) {
    const fs::path path = out / ".lock";
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(fmt::format("{}: cannot create the lock file: {}", path.string(), std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
    const int e = errno;
    if (e == EWOULDBLOCK) {
      ::close(fd_);
      throw InputError(fmt::format("{}: another bench run is writing this folder (it holds {}); wait for it to end "
                                   "or give another --out", out.string(), path.string()));
    }
    spdlog::warn("{}: cannot lock the output folder ({}): concurrent runs into it are not detected", out.string(),
                 std::strerror(e));
  }
  ~OutputLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
  }
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

/// Temporaries a killed or failed run left behind (write_file_atomic's names): under the lock no
/// other writer can own them.
void remove_temporaries(const fs::path& out) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(out, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec) && is_temporary_file(it->path().filename().string())) stale.push_back(it->path());
  for (const auto& p : stale) {
    fs::remove(p, ec);
    spdlog::info("removed {}, left by an earlier run", p.string());
  }
}

}  // namespace

std::vector<std::string> object_halves(const std::vector<io::ObjectSpec>& specs, const std::string& split) {
  if (split == "none") return {};
  if (split != "name-halves") throw std::logic_error("object_halves: unknown split " + split);
  std::vector<std::size_t> order(specs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return specs[a].name < specs[b].name; });
  std::vector<std::string> halves(specs.size(), "held");
  for (std::size_t k = 0; k < (specs.size() + 1) / 2; ++k) halves[order[k]] = "tuning";
  return halves;
}

int execute_run(const RunOptions& options, const std::map<std::string, std::vector<results::TrialRecord>>* merged);

int run_command(const RunOptions& options) {
  return run_verb([&] { return execute_run(options, nullptr); });
}

int merge_command(const MergeOptions& options) {
  return run_verb([&] {
    if (options.shards.empty()) throw InputError("bench merge: no shard folder given");
    std::map<std::string, std::vector<results::TrialRecord>> all;
    std::optional<JournalHeader> first;
    std::set<int> seen;
    int count = 0;
    for (const fs::path& dir : options.shards) {
      const Journal j = read_journal(dir / "trials.jsonl");
      const JournalHeader& h = j.header;
      if (!first) first = h;
      if (h.experiment != first->experiment || h.config_hash != first->config_hash || h.seed != first->seed)
        throw InputError(fmt::format("{}: shard of another run (experiment {}, seed {}, config {}) than {} "
                                     "(experiment {}, seed {}, config {})", dir.string(), h.experiment, h.seed,
                                     h.config_path, options.shards.front().string(), first->experiment, first->seed,
                                     first->config_path));
      int k = 0, n = 0;
      if (h.shard.empty() || std::sscanf(h.shard.c_str(), "%d/%d", &k, &n) != 2)
        throw InputError(dir.string() + ": not a shard (run with --shard K/N)");
      if (count && n != count) throw InputError(fmt::format("{}: shard {} of a {}-way split, others are {}-way", dir.string(), h.shard, n, count));
      count = n;
      if (!seen.insert(k).second) throw InputError(fmt::format("{}: shard {} given twice", dir.string(), h.shard));
      for (auto& [key, rows] : j.trials)
        if (!all.emplace(key, rows).second) throw InputError(dir.string() + ": trial " + key + " is in two shards");
    }
    if (int(seen.size()) != count)
      throw InputError(fmt::format("{} of {} shards given: merge all of them", seen.size(), count));
    RunOptions run;
    run.config = first->config_path;
    run.out = options.out;
    run.seed = first->seed;
    run.report = options.report;
    run.meshes = options.meshes;
    if (!fs::exists(run.config)) throw InputError(run.config.string() + ": the shards' config is gone");
    return execute_run(run, &all);
  });
}

namespace {

/// What a run's config asks for, read and checked before any work (every config error first).
struct RunPlan {
  std::string name, experiment_name;
  const Experiment* experiment = nullptr;
  std::uint64_t seed = 0;
  int threads = 0;
  std::vector<std::string> locations{"-"};
  int trials = 1;
  std::function<void(ExperimentContext&)> work;
  std::shared_ptr<const ObjectResolver> resolver;
  std::vector<io::ObjectSpec> specs;
  std::string split;
  std::vector<std::string> halves;
};

/// Reads the run's keys in the order their errors are reported: name, experiment, seed, threads,
/// locations and trials, the experiment's own keys, the objects, the split; then any unknown key.
RunPlan read_run_plan(const RunOptions& options, const io::ConfigSection& config) {
  RunPlan p;
  p.name = config.string("name", options.config.stem().string(),
                         "run name: default output folder results/<name>/ (default: file stem)");
  std::vector<std::string> names;
  for (const auto& e : experiments()) names.push_back(e.name);
  p.experiment_name = config.required_string("experiment", "which experiment runs", names);
  p.experiment = &*std::find_if(experiments().begin(), experiments().end(),
                                [&](const Experiment& e) { return e.name == p.experiment_name; });
  const Experiment& experiment = *p.experiment;
  const long config_seed = config.integer("seed", 1, "seed of every random stream", 0, std::numeric_limits<long>::max());
  p.seed = options.seed ? *options.seed : std::uint64_t(config_seed);
  const long config_threads = config.integer("threads", 0, "worker threads for trials; 0 = all cores", 0, 4096);
  p.threads = options.threads ? *options.threads : int(config_threads);
  if (p.threads <= 0) p.threads = tbb::info::default_concurrency();

  const bool scene = experiment.simulates_scene && experiment.simulates_scene(config);
  if (experiment.uses_locations || scene) {
    p.locations = config.strings("locations", {"C3"}, "table locations: grid cells A1..D5 or placements P1..P5");
    if (p.locations.empty()) config.fail("locations", "is empty: expected at least one table location");
    for (const auto& l : p.locations) {
      try {
        (void)table_location(l);
      } catch (const InputError& e) {
        config.fail("locations", e.what());
      }
    }
    p.trials = int(config.integer("trials", 1, "trials per object and location", 1, 1000000));
  }
  p.work = experiment.prepare(config);
  p.resolver = std::make_shared<const ObjectResolver>(config, options.meshes);
  if (experiment.uses_objects || scene) p.specs = resolve_objects(config, *p.resolver);
  p.split = config.string("split", "none",
                          "none, or name-halves: the objects sorted by name, the first half (rounded up) the "
                          "tuning half, the rest held aside; rows carry `half` and `category` and the tables "
                          "report each half apart",
                          {"none", "name-halves"});
  p.halves = object_halves(p.specs, p.split);
  config.check_no_unknown_keys();
  return p;
}

/// Output files are named by safe_file_stem(name): two objects must not share one.
void check_distinct_file_stems(const io::ConfigSection& config, const std::vector<io::ObjectSpec>& specs) {
  std::map<std::string, std::string> stems;
  for (const auto& spec : specs) {
    const auto [it, fresh] = stems.emplace(spec.file_stem(), spec.full_name());
    if (!fresh && it->second != spec.full_name())
      config.fail("objects", fmt::format("'{}' and '{}' would write the same files (as '{}'): rename one",
                                         it->second, spec.full_name(), spec.file_stem()));
  }
}

/// The journal (docs/RESULTS.md): a merge writes its shards' trials as the journal and takes them
/// all from it; a resume takes the trials of a journal of the same config, seed and shard; a fresh
/// run truncates it.
void open_journal(ExperimentContext& ctx, const RunOptions& options, const JournalHeader& header, const fs::path& journal,
                  const std::map<std::string, std::vector<results::TrialRecord>>* merged) {
  if (merged) {
    ctx.set_prior(*merged, false);
    std::string text = header.line() + "\n";
    for (const auto& [key, rows] : *merged) {
      results::Json recs = results::Json::array();
      for (const auto& r : rows) recs.push_back(record_json(r));
      text += journal_line(key, journal_stamp(header), recs) + "\n";
    }
    write_file_atomic(journal.string(), text);
    ctx.set_journal(journal, header.line(), false, journal_stamp(header));
  } else if (options.resume && fs::exists(journal)) {
    Journal j = read_journal(journal);
    if (j.header.experiment != header.experiment || j.header.config_hash != header.config_hash ||
        j.header.seed != header.seed || j.header.shard != header.shard)
      throw InputError(journal.string() + ": written by another config, seed or shard; run without --resume or "
                       "with another --out");
    spdlog::info("resuming {}: {} trials done", ctx.out_dir().string(), j.trials.size());
    ctx.set_prior(std::move(j.trials), true);
    ctx.set_journal(journal, header.line(), false, journal_stamp(header));
  } else {
    if (options.resume) spdlog::warn("{}: nothing to resume, starting the run", journal.string());
    ctx.set_journal(journal, header.line(), true, journal_stamp(header));
  }
}

/// Every mesh loads before any trial, on `threads` threads: a broken file is bad input (exit 2),
/// not a failed row.
void load_objects(ExperimentContext& ctx, const std::vector<io::ObjectSpec>& specs, int threads) {
  std::vector<std::string> errors(specs.size());
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(std::size_t(0), specs.size(), [&](std::size_t i) {
      try {
        LoadedObject& o = ctx.objects[i];
        o.spec = specs[i];
        const Stopwatch load;
        o.mesh = io::load_object_mesh(o.spec, ctx.out_dir() / "meshes");
        o.load_ms = load.elapsed_ms();
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    });
  });
  for (const auto& e : errors)
    if (!e.empty()) throw InputError(e);
}

/// After the work: the run-wide summaries, results.json, the page, and the log of failed rows.
void finish_run(ExperimentContext& ctx, const RunOptions& options, const io::ConfigSection& config, const RunPlan& plan,
                const Stopwatch& wall) {
  std::size_t failed = 0, suspect = 0;
  for (const auto& r : ctx.records) failed += r.status == "failed", suspect += r.status == "suspect";
  ctx.summaries.push_back({"all", "failed_trials", "value", double(failed), ctx.records.size()});
  ctx.summaries.push_back({"all", "suspect_trials", "value", double(suspect), ctx.records.size()});
  ctx.summaries.push_back({"all", "ok_fraction", "value",
                           ctx.records.empty() ? 0.0 : double(ctx.records.size() - failed - suspect) / double(ctx.records.size()),
                           ctx.records.size()});
  results::RunInfo run{plan.name, plan.experiment_name, options.config.string(), config.text(), plan.seed, plan.threads,
                       wall.elapsed_ms()};
  ctx.summaries.push_back({"all", "wall_ms", "value", run.wall_ms, ctx.records.size()});
  ctx.write_output("results.json", results::make_results_json(run, ctx.records, ctx.summaries).dump() + "\n");
  if (ctx.report()) write_page(ctx, *plan.experiment, run, failed);
  for (const auto& r : ctx.records)
    if (r.status == "failed") spdlog::warn("failed: {} {} t{}: {}", r.text("object"),
                                            r.text("location"), r.number("trial"), r.reason);
  spdlog::info("{} trials, {} suspect, {} failed, {:.0f} ms; wrote {}", ctx.records.size(), suspect, failed, run.wall_ms,
               fmt::join(ctx.outputs(), ", "));
}

}  // namespace

int execute_run(const RunOptions& options, const std::map<std::string, std::vector<results::TrialRecord>>* merged) {
  const Stopwatch wall;
  const io::ConfigSection config = io::ConfigSection::load_file(options.config);
  const RunPlan plan = read_run_plan(options, config);
  check_distinct_file_stems(config, plan.specs);

  const fs::path out_dir = options.out ? *options.out : fs::path("results") / plan.name;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir.string() + ": cannot create the output folder: " + ec.message());
  // One writer per output folder: a second run into it (another seed, a resume while the first
  // still runs) is refused instead of mixing their journals.
  const OutputLock lock(out_dir);
  remove_temporaries(out_dir);
  spdlog::info("run '{}': experiment {}, {} objects, seed {}, {} threads -> {}", plan.name, plan.experiment_name,
               plan.specs.size(), plan.seed, plan.threads, out_dir.string());

  ExperimentContext ctx(config, plan.name, plan.experiment_name, out_dir, plan.seed, plan.threads);
  ctx.resolver = plan.resolver;
  ctx.locations = plan.locations;
  ctx.trials = plan.trials;
  ctx.split = plan.split;
  ctx.halves = plan.halves;
  ctx.objects.resize(plan.specs.size());
  ctx.set_report(options.report);
  const JournalHeader header{plan.experiment_name, fs::absolute(options.config).lexically_normal().string(),
                             config_hash(config.text()), plan.seed,
                             options.shard ? fmt::format("{}/{}", options.shard->first, options.shard->second) : ""};
  open_journal(ctx, options, header, out_dir / "trials.jsonl", merged);
  if (options.shard) ctx.set_shard(options.shard->first, options.shard->second);
  load_objects(ctx, plan.specs, plan.threads);

  plan.work(ctx);
  finish_run(ctx, options, config, plan, wall);
  return int(ExitCode::kOk);
}

}  // namespace symgrasp::app
