// Internal: the tables of a run whose objects are split into a tuning and a held-aside half
// (config `split: name-halves`, ExperimentContext::halves): every method on each half and
// category, and each object's methods side by side.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/app.hpp"

namespace symgrasp::app {

/// What the split tables compare.
struct SplitTables {
  /// The label of a row's method (e.g. its `input`, or `view/method`); rows whose label is not in
  /// `variants` are left out.
  std::function<std::string(const results::TrialRecord&)> variant_of;
  std::vector<std::string> variants;  ///< in table order
  /// A pair (a, b) of variants whose per-object completeness difference a − b is shown (e.g.
  /// symmetry − plain); none by default.
  std::optional<std::pair<std::string, std::string>> difference;
};

/// \brief With a split, adds the section "Tuning and held-aside halves" to the page and the
/// summaries HALF/CATEGORY/VARIANT (completeness and accuracy means over the ok and over all
/// completed rows, F@5mm over the ok rows, symmetry_found's fraction where rows carry it, and the
/// count of ok rows with accuracy above 15 mm), and returns the tables as markdown. Without a
/// split (ctx.halves empty) does nothing and returns "".
std::string split_tables(ExperimentContext& ctx, const SplitTables& what);

/// The halves in table order ("tuning", "held").
const std::vector<std::string>& split_halves();
/// The category rows of a split table: each category, and "rotational+linear", the two the
/// thresholds are stated on, together.
const std::vector<std::string>& split_categories();
/// Whether an object of `category` belongs to the row `group` of split_categories().
bool in_split_group(const std::string& category, const std::string& group);

/// `columns` with `half` and `category` after `trial` when the run has a split; unchanged otherwise.
std::vector<std::string> split_columns(const ExperimentContext& ctx, std::vector<std::string> columns);

}  // namespace symgrasp::app
