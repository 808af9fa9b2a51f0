// symgrasp completion/extrusion, module-internal: the pieces of `dynamic_hill_climbing` (Yuret &
// de la Maza 1993), declared for the module's tests. Callers use hill_climbing.hpp.
#pragma once

#include "completion/extrusion/hill_climbing.hpp"
#include "core/rng.hpp"

#include <Eigen/Core>

#include <functional>
#include <utility>
#include <vector>

namespace symgrasp::completion::detail {

/// \brief The objective on normalized points u in [0, 1]^d: maps u into the caller's box, counts
/// the evaluations against the budget and keeps the best point seen in `best` (caller's units).
class NormalizedObjective {
 public:
  /// `f` and `best` are held by reference and must outlive the objective. `best.f` starts at
  /// +infinity; the first evaluation sets `best.x` whatever its value.
  NormalizedObjective(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& lower,
                      const Eigen::VectorXd& upper, int budget, HillClimbingResult& best);
  /// f at the caller's point of `u`; counts one evaluation.
  double operator()(const Eigen::VectorXd& u);
  /// The caller's point of normalized `u`: lower + u·(upper − lower) componentwise.
  Eigen::VectorXd to_world(const Eigen::VectorXd& u) const;
  bool spent() const { return evaluations_ >= budget_; }
  int evaluations() const { return evaluations_; }

 private:
  const std::function<double(const Eigen::VectorXd&)>& f_;
  Eigen::VectorXd lower_, range_;
  int budget_;
  int evaluations_ = 0;
  HillClimbingResult& best_;
};

/// The local optima of the finished climbs (normalized) and their values.
struct KnownOptima {
  std::vector<Eigen::VectorXd> u;
  std::vector<double> f;
};

/// Whether a climb at `u` (value `fu`) is falling into a known basin: within `radius` of a
/// recorded optimum and no better than it (it would only find that optimum again).
bool in_known_basin(const Eigen::VectorXd& u, double fu, const KnownOptima& optima, double radius);

/// \brief The 2d + 2 step vectors of one climb: ±initial_step·e_i at indices (2i, 2i + 1) and the
/// pair (+u, −shrink·u) along u, the sum of the recent successful steps, at (2d, 2d + 1). The
/// opposite of vector k is k ^ 1.
struct StepVectors {
  StepVectors(Eigen::Index d, double initial_step);
  /// Index of the longest vector (ties: lowest index) and its length.
  std::pair<int, double> longest() const;
  /// Vector k moved the climb by `moved`: k grows (×grow) when it also succeeded last time, its
  /// opposite becomes −shrink·k, and the pair follows the recent successful coordinate steps.
  void succeeded(int k, const Eigen::VectorXd& moved, const HillClimbingOptions& options);
  /// Vector k failed: it shrinks (×shrink); after a pair vector fails, the recent sum restarts
  /// from the pair's + vector.
  void failed(int k, double shrink);

  std::vector<Eigen::VectorXd> steps;
  Eigen::VectorXd recent;  ///< sum of the recent successful steps
  int pair_plus = 0;       ///< index of the pair's + vector (2d)
  int last_success = -1;   ///< index of the vector that succeeded last (−1: the last try failed)
};

/// Where a climb ended: its point (normalized), its value, and whether it stopped early in a
/// known basin (then nothing is recorded).
struct ClimbEnd {
  Eigen::VectorXd u;
  double f = 0.0;
  bool revisited = false;
};

/// \brief One climb from `u` with fresh step vectors: tries the longest vector (clamped to the
/// box) until every vector is shorter than `tolerance`, the budget is spent, or the climb enters a
/// known basin (`revisit_radius`).
ClimbEnd climb_from(Eigen::VectorXd u, NormalizedObjective& objective, const KnownOptima& optima,
                    const HillClimbingOptions& options);

/// \brief The next climb's start: of max(1, `candidates`) uniform random points of [0, 1]^d (d
/// draws each, in order), the one whose nearest recorded optimum is farthest (the first on ties).
Eigen::VectorXd restart_point(const KnownOptima& optima, Eigen::Index d, int candidates, RandomStream& rng);

}  // namespace symgrasp::completion::detail
