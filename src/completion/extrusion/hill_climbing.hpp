// symgrasp completion/extrusion: dynamic hill climbing (Yuret & de la Maza 1993), a generic
// bounded minimizer. The rotational extrusion refines its axis with it on the paper's eq. 3
// (§III-B); nothing here knows about axes.
//
// Every random draw comes from the caller's RandomStream (docs/CONVENTIONS.md §5): the same stream
// key gives the same result.
//
// References
//  - D. Yuret and M. de la Maza, "Dynamic hill climbing: overcoming the limitations of optimization
//    techniques", Second Turkish Symposium on Artificial Intelligence and Neural Networks, 1993.
#pragma once

#include "core/rng.hpp"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace symgrasp::completion {

/// Settings of `dynamic_hill_climbing`. Step lengths and the tolerance are in NORMALIZED units:
/// every parameter is mapped to [0, 1] over its bounds.
struct HillClimbingOptions {
  /// Total number of objective evaluations, restarts included. Default 2000.
  int max_evaluations = 2000;
  /// Initial length of every coordinate step vector (normalized units). Default 0.1 (a tenth of
  /// each parameter's range). Restarts begin with it again.
  double initial_step = 0.1;
  /// A climb ends (a local optimum is recorded) when every step vector is shorter than this
  /// (normalized units). Default 1e-4.
  double tolerance = 1e-4;
  /// Factor applied to a step vector that succeeded twice in a row. Default 2.1 (Yuret & de la
  /// Maza's "double", slightly more so that grow/shrink cycles do not repeat exactly).
  double grow = 2.1;
  /// Factor applied to a step vector that failed; the opposite of a successful vector v becomes
  /// −shrink·v. Default 0.47.
  double shrink = 0.47;
  /// Random candidate points drawn for each restart; the one farthest from every recorded optimum
  /// (largest minimum distance) is taken. Default 3: with many candidates the farthest point is
  /// nearly always on the box's boundary (maximin), which starves the interior. Measured on
  /// Shekel-10 with 2000 evaluations over 200 seeds: 16 candidates found the global minimum in
  /// 62 % of them, 3 in 85 % (without `revisit_radius`); with revisit_radius 0.05, 3 candidates 97 %.
  int restart_candidates = 3;
  /// A climb that comes within this distance (normalized units) of a recorded optimum without a
  /// better value stops early, recording nothing: it is falling into a known basin, and the saved
  /// evaluations buy more restarts. 0 disables. Default 0.05.
  double revisit_radius = 0.05;
  /// Whether to restart at all when a climb converges before the budget is spent. Default true.
  bool restarts = true;
};

/// What `dynamic_hill_climbing` found.
struct HillClimbingResult {
  Eigen::VectorXd x;     ///< best point found, in the caller's (unnormalized) coordinates
  double f = 0.0;        ///< objective at `x`
  int evaluations = 0;   ///< objective evaluations used (<= max_evaluations)
  int restarts = 0;      ///< climbs started after the first one
  std::vector<Eigen::VectorXd> optima;  ///< the local optimum of every finished climb (caller's units)
};

/// \brief Minimizes `f` over the box [lower, upper] by dynamic hill climbing (Yuret & de la Maza
/// 1993; the refinement step of paper §III-B, on eq. 3).
///
/// Parameters are normalized to [0, 1]^d. There are 2d + 2 step vectors: ±s·e_i for each
/// coordinate and a pair (+u, −shrink·u) along u, the sum of the recent successful steps. Each
/// iteration tries the LONGEST vector v (ties: lowest index): the trial x + v is clamped to the box.
/// On success x moves there; v grows (×grow) if it also succeeded last time, and its opposite is
/// set to −shrink·v. On failure v shrinks (×shrink). When every vector is shorter than
/// `tolerance`, the climb's optimum is recorded and, if budget remains and `restarts` is set, a new
/// climb starts at the best of `restart_candidates` uniform random points by distance to the
/// nearest recorded optimum, with fresh steps. Stops after `max_evaluations` evaluations.
/// \param f objective (to be minimized); called with unnormalized points inside the box.
/// \param lower, upper box bounds, same size d >= 1, lower < upper componentwise.
/// \param start first point (clamped into the box).
/// \param options see HillClimbingOptions.
/// \param rng stream for the restart candidates only (a run without restarts draws nothing).
/// \throws std::invalid_argument on mismatched sizes, an empty or inverted box, or a budget < 1.
HillClimbingResult dynamic_hill_climbing(const std::function<double(const Eigen::VectorXd&)>& f,
                                         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                         const Eigen::VectorXd& start,
                                         const HillClimbingOptions& options, RandomStream& rng);

}  // namespace symgrasp::completion
