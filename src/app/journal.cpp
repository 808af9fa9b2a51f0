// The run journal and the progress display.
#include "app/journal.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

namespace symgrasp::app {

using results::Json;

Json record_json(const results::TrialRecord& r) {
  Json::Object o = r.values;
  o.emplace_back("status", r.status);
  o.emplace_back("reason", r.reason);
  return Json(std::move(o));
}

results::TrialRecord record_from_json(const Json& j) {
  results::TrialRecord r;
  for (const auto& [k, v] : j.as_object()) {
    if (k == "status") r.status = v.as_string();
    else if (k == "reason") r.reason = v.as_string();
    else r.values.emplace_back(k, v);
  }
  return r;
}

std::string config_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

std::string JournalHeader::line() const {
  return Json(Json::Object{{"journal", 1.0},
                           {"experiment", experiment},
                           {"config", config_path},
                           {"config_hash", config_hash},
                           {"seed", double(seed)},
                           {"shard", shard}})
      .dump(0);
}

Journal read_journal(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": no journal to resume or merge (trials.jsonl of a bench run)");
  Journal j;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path.string() + ": empty journal");
  const Json h = Json::parse(line, path.string() + ":1");
  const Json* version = h.find("journal");
  if (!version || !version->is_number()) throw InputError(path.string() + ":1: not a symgrasp journal header");
  j.header.experiment = h.find("experiment")->as_string();
  j.header.config_path = h.find("config")->as_string();
  j.header.config_hash = h.find("config_hash")->as_string();
  j.header.seed = std::uint64_t(h.find("seed")->as_number());
  j.header.shard = h.find("shard")->as_string();
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    try {
      const Json t = Json::parse(line, path.string() + ":" + std::to_string(n));
      std::vector<results::TrialRecord> rows;
      for (const Json& r : t.find("records")->as_array()) rows.push_back(record_from_json(r));
      j.trials[t.find("key")->as_string()] = std::move(rows);
    } catch (const std::exception& e) {
      // Only a last line cut short by a kill is expected here.
      spdlog::warn("{}:{}: skipping an incomplete journal line ({})", path.string(), n, e.what());
    }
  }
  return j;
}

Progress::Progress(std::size_t total, std::size_t prior)
    : total_(total), start_(std::chrono::steady_clock::now()), last_(start_), terminal_(::isatty(STDERR_FILENO) == 1) {
  if (prior > 0) spdlog::info("{} trials taken from the journal, {} to run", prior, total);
}

void Progress::done() {
  ++done_;
  show(false);
}

void Progress::finish() {
  if (total_ > 0) show(true);
}

void Progress::show(bool final) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (!final && since_last < (terminal_ ? 0.1 : 10.0)) return;
  last_ = now;
  const std::size_t d = done_.load();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = d > 0 ? elapsed * double(total_ - d) / double(d) : 0.0;
  const auto clock = [](double s) { return fmt::format("{:02d}:{:02d}", int(s) / 60, int(s) % 60); };
  if (terminal_) {
    const int width = 30, filled = total_ ? int(width * d / total_) : width;
    std::fprintf(stderr, "\r  %zu/%zu [%s%s] %s elapsed, ETA %s%s", d, total_, std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), clock(elapsed).c_str(), clock(eta).c_str(),
                 final ? "\n" : "");
    std::fflush(stderr);
  } else if (!final) {
    spdlog::info("progress: {}/{} trials, {} elapsed, ETA {}", d, total_, clock(elapsed), clock(eta));
  }
}

}  // namespace symgrasp::app
