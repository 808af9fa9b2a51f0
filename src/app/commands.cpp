// `bench list` and `bench check`.
#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "app/app.hpp"
#include "app/exit_codes.hpp"

namespace symgrasp::app {

int list_command(const std::string& what, const std::optional<fs::path>& meshes) {
  const std::vector<std::string> valid{"all", "experiments", "datasets", "objects", "locations", "metrics"};
  if (std::find(valid.begin(), valid.end(), what) == valid.end()) {
    spdlog::error("bench list: '{}' is not one of: {}", what, fmt::join(valid, ", "));
    return int(ExitCode::kBadInput);
  }
  const bool all = what == "all";
  try {
    io::DatasetPaths paths = io::DatasetPaths::defaults();
    if (meshes) paths.ycb_folder = *meshes;
    if (all || what == "experiments") {
      std::cout << "Experiments (config key `experiment`):\n";
      for (const auto& e : experiments()) std::cout << fmt::format("  {:<12} {}\n", e.name, e.description);
    }
    std::vector<io::ObjectSpec> household = io::load_household_dataset(paths.household_manifest);
    std::vector<io::ObjectSpec> ycb;
    std::string ycb_status;
    try {
      ycb = io::load_ycb_dataset(paths.ycb_folder);
      ycb_status = fmt::format("{} objects", ycb.size());
    } catch (const InputError& e) {
      ycb_status = std::string("not available: ") + e.what();
    }
    if (all || what == "datasets") {
      std::cout << "Datasets (config key `dataset`, or dataset/name in `objects`):\n";
      std::cout << fmt::format("  {:<10} {} objects, {}\n", "household", household.size(), paths.household_manifest.string());
      std::cout << fmt::format("  {:<10} {}, {}\n", "ycb", ycb_status, paths.ycb_folder.string());
    }
    if (all || what == "objects") {
      std::cout << "Objects:\n";
      for (const auto* list : {&household, &ycb})
        for (const auto& o : *list)
          std::cout << fmt::format("  {:<32} {:<11} {}\n", o.full_name(), o.truth.category,
                                   o.description.substr(0, 90));
    }
    if (all || what == "locations") {
      std::cout << "Locations (world frame, metres; yaw in degrees):\n";
      for (const auto& l : table_locations())
        std::cout << fmt::format("  {:<3} x {:.2f}  y {:+.2f}  yaw {:>5.1f}\n", l.name, l.xy.x(), l.xy.y(), l.yaw * 180 / kPi);
    }
    if (all || what == "metrics") {
      std::cout << "Metrics (name, unit, better, default tolerance):\n";
      for (const auto& m : results::metric_registry())
        std::cout << fmt::format("  {:<20} {:<4} {:<7} {:<8} {}\n", m.name, m.unit,
                                 m.timing ? "timing" : m.better == results::Better::kHigher ? "higher"
                                                      : m.better == results::Better::kLower ? "lower" : "neither",
                                 m.default_tolerance, m.description);
    }
    return int(ExitCode::kOk);
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return int(ExitCode::kBadInput);
  }
}

int check_command(const fs::path& baseline_path, const fs::path& results_path, bool update, const std::string& reason) {
  return run_verb([&] {
    const results::Json doc = results::Json::parse_file(results_path);
    const std::vector<results::SummaryEntry> measured = results::read_summaries(doc, results_path.string());
    if (update) {
      std::vector<results::SummaryEntry> kept;
      for (const auto& s : measured) {
        const auto* info = results::find_metric(s.metric);
        if (!(info && info->timing)) kept.push_back(s);
      }
      const results::Json* run = doc.find("run");
      const results::Json* config = run ? run->find("config") : nullptr;
      const results::Json* name = run ? run->find("name") : nullptr;
      results::Baseline b = results::make_baseline(name && name->is_string() ? name->as_string() : baseline_path.stem().string(),
                                                   config && config->is_string() ? config->as_string() : "", kept, reason);
      std::error_code ec;
      if (fs::exists(baseline_path, ec)) {  // keep the tolerances someone chose
        const results::Baseline old = results::read_baseline(baseline_path);
        for (auto& e : b.entries)
          for (const auto& o : old.entries)
            if (o.summary.key() == e.summary.key()) e.tolerance = o.tolerance;
      }
      write_file_atomic(baseline_path.string(), results::baseline_to_json(b).dump() + "\n");
      std::cout << fmt::format("wrote {} ({} metrics)\n", baseline_path.string(), b.entries.size());
      return int(ExitCode::kOk);
    }
    const results::Baseline baseline = results::read_baseline(baseline_path);
    const results::CheckReport report = results::check_against_baseline(baseline, measured);
    std::cout << fmt::format("baseline {} ({}; revision {})\n", baseline_path.string(), baseline.name, baseline.revision);
    std::cout << report.table();
    if (report.regressed()) {
      std::cout << "verdict: REGRESSION\n";
      return int(ExitCode::kRegression);
    }
    std::cout << (report.improved() ? "verdict: ok, with improvements: update the baseline (bench check --update)\n"
                                    : "verdict: ok\n");
    return int(ExitCode::kOk);
  });
}

}  // namespace symgrasp::app
