// The experiment context: streams, trial scheduling over TBB, outputs.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "app/app.hpp"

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

void ExperimentContext::run_trials(const std::vector<TrialSpec>& trials,
                                   const std::function<results::TrialRecord(const TrialSpec&)>& body) {
  std::vector<results::TrialRecord> out(trials.size());
  auto one = [&](std::size_t i) {
    const TrialSpec& t = trials[i];
    try {
      out[i] = body(t);
    } catch (const std::exception& e) {
      out[i] = results::TrialRecord{};
      out[i].status = "failed";
      out[i].reason = e.what();
    }
    // Every row names its trial, whatever the body set.
    results::TrialRecord& r = out[i];
    results::TrialRecord keyed;
    keyed.set("object", objects.at(t.object).spec.full_name());
    keyed.set("location", t.location);
    keyed.set("trial", t.trial);
    for (auto& [k, v] : r.values)
      if (k != "object" && k != "location" && k != "trial") keyed.set(k, v);
    keyed.status = r.status;
    keyed.reason = r.reason;
    r = std::move(keyed);
  };
  tbb::task_arena arena(threads_);
  arena.execute([&] {
    tbb::parallel_for(std::size_t(0), trials.size(), one, tbb::simple_partitioner());
  });
  records.insert(records.end(), std::make_move_iterator(out.begin()), std::make_move_iterator(out.end()));
}

report::Section& ExperimentContext::section(const std::string& heading) {
  for (auto& s : sections_)
    if (s.heading == heading) return s;
  sections_.push_back({});
  sections_.back().heading = heading;
  return sections_.back();
}

void ExperimentContext::add_paragraph(const std::string& heading, const std::string& text) {
  std::lock_guard<std::mutex> lock(page_mutex_);
  section(heading).paragraphs.push_back(text);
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
