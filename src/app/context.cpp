// The experiment context: streams, trial scheduling over TBB, outputs.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>

#include "app/app.hpp"
#include "app/journal.hpp"

namespace symgrasp::app {

ExperimentContext::ExperimentContext(io::ConfigSection config, std::string name, std::string experiment,
                                     fs::path out_dir, std::uint64_t seed, int threads)
    : config_(std::move(config)), name_(std::move(name)), experiment_(std::move(experiment)),
      out_dir_(std::move(out_dir)), seed_(seed), threads_(threads) {}

RandomStream ExperimentContext::stream(const TrialSpec& t, const std::string& stage) const {
  return RandomStream(StreamKey{seed_, experiment_, objects.at(t.object).spec.full_name(), t.location, t.trial, stage});
}

std::vector<TrialSpec> ExperimentContext::all_trials(const std::vector<std::string>& variants) const {
  std::vector<TrialSpec> out;
  for (std::size_t o = 0; o < objects.size(); ++o)
    for (const auto& loc : locations)
      for (int t = 0; t < trials; ++t)
        for (const auto& v : variants) out.push_back({o, loc, t, v});
  return out;
}

std::string trial_key(int call, const std::string& object, const TrialSpec& t) {
  return fmt::format("{}|{}|{}|{}|{}", call, object, t.location, t.trial, t.variant);
}

void ExperimentContext::set_prior(std::map<std::string, std::vector<results::TrialRecord>> prior, bool compute_missing) {
  prior_ = std::move(prior);
  compute_missing_ = compute_missing;
}

void ExperimentContext::set_journal(const fs::path& path, const std::string& header_line, bool truncate,
                                    results::Json stamp) {
  journal_ = path;
  journal_stamp_ = std::move(stamp);
  if (truncate || !fs::exists(path)) write_file_atomic(path.string(), header_line + "\n");
}

void ExperimentContext::run_trials(const std::vector<TrialSpec>& trials,
                                   const std::function<results::TrialRecord(const TrialSpec&)>& body) {
  run_trials_multi(trials, [&](const TrialSpec& t) { return std::vector<results::TrialRecord>{body(t)}; });
}

void ExperimentContext::run_trials_multi(
    const std::vector<TrialSpec>& trials,
    const std::function<std::vector<results::TrialRecord>(const TrialSpec&)>& body) {
  const int call = calls_++;
  std::vector<std::vector<results::TrialRecord>> out(trials.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (int(i % std::size_t(shard_count_)) != shard_index_ - 1) continue;  // another shard's
    const std::string key = trial_key(call, objects.at(trials[i].object).spec.full_name(), trials[i]);
    const auto it = prior_.find(key);
    if (it != prior_.end()) out[i] = it->second;
    else if (compute_missing_) todo.push_back(i);
    else throw InputError("no shard holds trial " + key + ": merge every shard of the run");
  }
  Progress progress(todo.size(), trials.size() - todo.size());
  auto one = [&](std::size_t n) {
    const std::size_t i = todo[n];
    const TrialSpec& t = trials[i];
    std::vector<results::TrialRecord> rows;
    try {
      rows = body(t);
    } catch (const std::exception& e) {
      rows.assign(1, results::TrialRecord{});
      rows[0].status = "failed";
      rows[0].reason = e.what();
    }
    // Every row names its trial, whatever the body set.
    for (results::TrialRecord& r : rows) {
      results::TrialRecord keyed;
      keyed.set("object", objects.at(t.object).spec.full_name());
      keyed.set("location", t.location);
      keyed.set("trial", t.trial);
      if (!halves.empty()) {
        keyed.set("half", halves.at(t.object));
        keyed.set("category", objects.at(t.object).spec.truth.category);
      }
      for (auto& [k, v] : r.values)
        if (!keyed.get(k)) keyed.set(k, v);
      keyed.status = r.status;
      keyed.reason = r.reason;
      r = std::move(keyed);
    }
    if (!journal_.empty()) append_journal(trial_key(call, objects.at(t.object).spec.full_name(), t), rows);
    out[i] = std::move(rows);
    progress.done();
  };
  tbb::task_arena arena(threads_);
  arena.execute([&] { tbb::parallel_for(std::size_t(0), todo.size(), one, tbb::simple_partitioner()); });
  progress.finish();
  for (auto& rows : out)
    records.insert(records.end(), std::make_move_iterator(rows.begin()), std::make_move_iterator(rows.end()));
}

void ExperimentContext::append_journal(const std::string& key, const std::vector<results::TrialRecord>& rows) {
  results::Json recs = results::Json::array();
  for (const auto& r : rows) recs.push_back(record_json(r));
  const std::string line = journal_line(key, journal_stamp_, recs) + "\n";
  // One write per line, appended and flushed before the trial counts as done: a run killed at
  // any moment leaves whole lines, at most the last one cut (and ignored on resume).
  std::lock_guard<std::mutex> lock(journal_mutex_);
  append_file(journal_.string(), line);  // checked to the last byte and flushed
}

report::Section& ExperimentContext::section(const std::string& heading) {
  for (auto& s : sections_)
    if (s.heading == heading) return s;
  sections_.push_back({});
  sections_.back().heading = heading;
  return sections_.back();
}

void ExperimentContext::add_table(const std::string& heading, const std::string& caption,
                                  const std::vector<std::string>& header,
                                  const std::vector<std::vector<std::string>>& rows) {
  std::lock_guard<std::mutex> lock(page_mutex_);
  section(heading).tables.push_back({caption, header, rows});
}

void ExperimentContext::add_figure(const std::string& heading, const Image<report::Rgb>& image,
                                   const std::string& file, const std::string& caption) {
  if (!report_) return;
  const report::Figure f = report::write_figure(image, out_dir_, "figures/" + file, caption);
  std::lock_guard<std::mutex> lock(page_mutex_);
  section(heading).figures.push_back(f);
}

void ExperimentContext::add_figure_file(const std::string& heading, const std::string& file, const std::string& caption) {
  if (!report_) return;
  const auto figures = report::write_thumbnails(out_dir_, {report::FigureFile{"figures/" + file, caption}});
  std::lock_guard<std::mutex> lock(page_mutex_);
  for (const auto& f : figures) section(heading).figures.push_back(f);
}

std::vector<report::Section> ExperimentContext::page_sections() const {
  std::lock_guard<std::mutex> lock(page_mutex_);
  std::vector<report::Section> out = sections_;
  for (auto& s : out)
    std::sort(s.figures.begin(), s.figures.end(),
              [](const report::Figure& a, const report::Figure& b) { return a.image < b.image; });
  return out;
}

void ExperimentContext::write_output(const std::string& file, const std::string& content) {
  write_file_atomic((out_dir_ / file).string(), content);
  outputs_.push_back(file);
}

}  // namespace symgrasp::app
