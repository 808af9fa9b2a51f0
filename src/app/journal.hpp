// Internal: the run journal (trials.jsonl: resume, shards, merge) and the progress display.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "app/app.hpp"

namespace symgrasp::app {

/// A trial's row as JSON: its columns, then status and reason (as in results.json).
results::Json record_json(const results::TrialRecord& r);
results::TrialRecord record_from_json(const results::Json& j);

/// The journal's first line: which run wrote it. Two journals belong to one run when all but the
/// shard match.
struct JournalHeader {
  std::string experiment, config_path, config_hash;
  std::uint64_t seed = 0;
  std::string shard;  ///< "K/N", or "" for an unsharded run
  std::string line() const;
};
/// What stamps every trial line of a run's journal: config hash, seed and shard (as the header).
results::Json journal_stamp(const JournalHeader& header);
/// One trial's journal line (without the newline): key, the stamp's fields, records.
std::string journal_line(const std::string& key, const results::Json& stamp, const results::Json& records);
/// FNV-1a of the config file's text, hex: tells configs apart without storing them twice.
std::string config_hash(const std::string& text);

/// Reads a journal: its header and every complete trial line (a last line cut by a kill is
/// skipped with a warning). InputError naming the file when it is missing or has no header.
struct Journal {
  JournalHeader header;
  std::map<std::string, std::vector<results::TrialRecord>> trials;
};
Journal read_journal(const fs::path& path);

/// done / total, elapsed, ETA on stderr: a redrawn bar on a terminal, a log line every 10 s
/// otherwise (CI logs, batch jobs). Thread-safe.
class Progress {
 public:
  /// \param total trials to run; \param prior trials taken from a journal (reported once).
  Progress(std::size_t total, std::size_t prior);
  void done();
  void finish();

 private:
  void show(bool final);
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::chrono::steady_clock::time_point start_, last_;
  bool terminal_;
  std::mutex mutex_;
};

}  // namespace symgrasp::app
