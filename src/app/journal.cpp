// The run journal and the progress display.
#include "app/journal.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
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
    if (k == "status" || k == "reason") {
      if (!v.is_string()) throw InputError("field '" + k + "': expected a string");
      (k == "status" ? r.status : r.reason) = v.as_string();
    } else {
      r.values.emplace_back(k, v);
    }
  }
  return r;
}

std::string config_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

results::Json journal_stamp(const JournalHeader& h) {
  return Json(Json::Object{{"config_hash", h.config_hash}, {"seed", double(h.seed)}, {"shard", h.shard}});
}

std::string journal_line(const std::string& key, const Json& stamp, const Json& records) {
  Json::Object o{{"key", key}};
  if (stamp.is_object())
    for (const auto& kv : stamp.as_object()) o.push_back(kv);
  o.emplace_back("records", records);
  return Json(std::move(o)).dump(0);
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
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(name + ": no journal to resume or merge (trials.jsonl of a bench run)");
  if (fs::file_size(path, ec) > results::kMaxJsonBytes)
    throw InputError(fmt::format("{}: larger than {} bytes: not a journal this run wrote", name, results::kMaxJsonBytes));
  std::ifstream in(path);
  if (!in) throw InputError(name + ": cannot read the journal");
  Journal j;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  if (lines.empty()) throw InputError(name + ": empty journal");
  const std::string where = name + ":1";
  const Json h = Json::parse(lines[0], where);
  if (!h.is_object() || !h.find("journal")) throw InputError(where + ": not a symgrasp journal header");
  if (results::json_number(h, "journal", where) != 1) throw InputError(where + ": journal version 1 expected");
  j.header.experiment = results::json_string(h, "experiment", where);
  j.header.config_path = results::json_string(h, "config", where);
  j.header.config_hash = results::json_string(h, "config_hash", where);
  const double seed = results::json_number(h, "seed", where);
  if (!(seed >= 0 && seed < 9.007199254740992e15 && seed == std::floor(seed)))
    throw InputError(where + ": field 'seed': expected a whole number >= 0");
  j.header.seed = std::uint64_t(seed);
  j.header.shard = results::json_string(h, "shard", where);
  for (std::size_t n = 1; n < lines.size(); ++n) {
    if (lines[n].empty()) continue;
    const std::string at = name + ":" + std::to_string(n + 1);
    try {
      const Json t = Json::parse(lines[n], at);
      // Every line says which run wrote it: lines of another run in the same folder are refused.
      if (results::json_string(t, "config_hash", at) != j.header.config_hash ||
          results::json_number(t, "seed", at) != double(j.header.seed) || results::json_string(t, "shard", at) != j.header.shard)
        throw InputError(at + ": a trial of another run (config, seed or shard differ from the header's)");
      std::vector<results::TrialRecord> rows;
      for (const Json& r : results::json_array(t, "records", at)) {
        if (!r.is_object()) throw InputError(at + ": a record is not an object");
        results::TrialRecord rec = record_from_json(r);
        if (rec.status != "ok" && rec.status != "suspect" && rec.status != "failed" && rec.status != "skipped")
          throw InputError(at + ": field 'status': '" + rec.status + "' is not ok, suspect, failed or skipped");
        rows.push_back(std::move(rec));
      }
      j.trials[results::json_string(t, "key", at)] = std::move(rows);
    } catch (const InputError& e) {
      // Only the last line may be cut short (by a kill); anything else is not this run's journal.
      if (n + 1 != lines.size()) throw;
      spdlog::warn("{}: skipping an incomplete last journal line ({})", at, e.what());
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
