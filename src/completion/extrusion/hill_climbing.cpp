// Dynamic hill climbing (Yuret & de la Maza 1993): the refinement of the rotational axis on the
// paper's eq. 3 (§III-B), see hill_climbing.hpp for the contract.
#include "completion/extrusion/hill_climbing.hpp"

#include "completion/extrusion/hill_climbing_steps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace symgrasp::completion {
namespace detail {

NormalizedObjective::NormalizedObjective(const std::function<double(const Eigen::VectorXd&)>& f,
                                         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int budget,
                                         HillClimbingResult& best)
    : f_(f), lower_(lower), range_(upper - lower), budget_(budget), best_(best) {
  best_.f = std::numeric_limits<double>::infinity();
}

Eigen::VectorXd NormalizedObjective::to_world(const Eigen::VectorXd& u) const {
  return lower_ + u.cwiseProduct(range_);
}

double NormalizedObjective::operator()(const Eigen::VectorXd& u) {
  const Eigen::VectorXd x = to_world(u);
  const double v = f_(x);
  ++evaluations_;
  if (v < best_.f || best_.x.size() == 0) {
    best_.f = v;
    best_.x = x;
  }
  return v;
}

bool in_known_basin(const Eigen::VectorXd& u, double fu, const KnownOptima& optima, double radius) {
  bool known = false;
  for (std::size_t o = 0; o < optima.u.size() && !known; ++o)
    known = fu >= optima.f[o] && (u - optima.u[o]).norm() < radius;
  return known;
}

StepVectors::StepVectors(Eigen::Index d, double initial_step)
    : steps(static_cast<std::size_t>(2 * d + 2), Eigen::VectorXd::Zero(d)),
      recent(Eigen::VectorXd::Zero(d)),
      pair_plus(static_cast<int>(2 * d)) {
  for (Eigen::Index i = 0; i < d; ++i) {
    steps[2 * i](i) = initial_step;
    steps[2 * i + 1](i) = -initial_step;
  }
}

std::pair<int, double> StepVectors::longest() const {
  int best = -1;
  double best_len = -1.0;
  for (int k = 0; k < static_cast<int>(steps.size()); ++k) {
    const double len = steps[k].norm();
    if (len > best_len) { best_len = len; best = k; }
  }
  return {best, best_len};
}

void StepVectors::succeeded(int k, const Eigen::VectorXd& moved, const HillClimbingOptions& options) {
  if (last_success == k) steps[k] *= options.grow;
  steps[k ^ 1] = -options.shrink * steps[k];  // (2i, 2i+1) and (2d, 2d+1) are opposite pairs
  if (k < pair_plus) {
    // The pair follows the sum of the recent successful coordinate steps.
    recent += moved;
    steps[pair_plus] = recent;
    steps[pair_plus + 1] = -options.shrink * recent;
  } else {
    recent = moved;
  }
  last_success = k;
}

void StepVectors::failed(int k, double shrink) {
  steps[k] *= shrink;
  if (k >= pair_plus) recent = steps[pair_plus];
  last_success = -1;
}

ClimbEnd climb_from(Eigen::VectorXd u, NormalizedObjective& objective, const KnownOptima& optima,
                    const HillClimbingOptions& options) {
  StepVectors v(u.size(), options.initial_step);
  ClimbEnd end;
  double fu = objective(u);
  while (!objective.spent()) {
    const auto [best, best_len] = v.longest();
    if (best_len < options.tolerance) break;  // converged: every step below tolerance
    const Eigen::VectorXd trial = (u + v.steps[best]).cwiseMax(0.0).cwiseMin(1.0);
    bool success = false;
    if ((trial - u).norm() > 0.0) {
      const double ft = objective(trial);
      if (ft < fu) {
        success = true;
        const Eigen::VectorXd moved = trial - u;
        u = trial;
        fu = ft;
        v.succeeded(best, moved, options);
        if (in_known_basin(u, fu, optima, options.revisit_radius)) { end.revisited = true; break; }
      }
    }
    if (!success) v.failed(best, options.shrink);
  }
  end.u = std::move(u);
  end.f = fu;
  return end;
}

Eigen::VectorXd restart_point(const KnownOptima& optima, Eigen::Index d, int candidates, RandomStream& rng) {
  Eigen::VectorXd best_c;
  double best_dist = -1.0;
  for (int c = 0; c < std::max(1, candidates); ++c) {
    Eigen::VectorXd cand(d);
    for (Eigen::Index i = 0; i < d; ++i) cand(i) = rng.uniform();
    double dmin = std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd& o : optima.u) dmin = std::min(dmin, (cand - o).squaredNorm());
    if (dmin > best_dist) { best_dist = dmin; best_c = cand; }
  }
  return best_c;
}

}  // namespace detail

namespace {

/// The argument checks of `dynamic_hill_climbing` (see its \throws).
void check_arguments(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const Eigen::VectorXd& start,
                     const HillClimbingOptions& options) {
  const Eigen::Index d = lower.size();
  if (d < 1 || upper.size() != d || start.size() != d)
    throw std::invalid_argument("dynamic_hill_climbing: lower, upper and start must have the same size >= 1");
  if (!((upper - lower).array() > 0.0).all())
    throw std::invalid_argument("dynamic_hill_climbing: need lower < upper in every coordinate");
  if (options.max_evaluations < 1)
    throw std::invalid_argument("dynamic_hill_climbing: max_evaluations must be >= 1");
  if (!(options.initial_step > 0.0) || !(options.tolerance > 0.0))
    throw std::invalid_argument("dynamic_hill_climbing: initial_step and tolerance must be > 0");
}

}  // namespace

HillClimbingResult dynamic_hill_climbing(const std::function<double(const Eigen::VectorXd&)>& f,
                                         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                         const Eigen::VectorXd& start,
                                         const HillClimbingOptions& options, RandomStream& rng) {
  check_arguments(lower, upper, start, options);
  HillClimbingResult result;
  detail::NormalizedObjective objective(f, lower, upper, options.max_evaluations, result);
  const Eigen::VectorXd range = upper - lower;
  Eigen::VectorXd u = ((start - lower).cwiseQuotient(range)).cwiseMax(0.0).cwiseMin(1.0);
  detail::KnownOptima optima;
  while (!objective.spent()) {
    const detail::ClimbEnd end = detail::climb_from(u, objective, optima, options);
    if (!end.revisited) {
      optima.u.push_back(end.u);
      optima.f.push_back(end.f);
      result.optima.push_back(objective.to_world(end.u));
    }
    if (!options.restarts || objective.spent()) break;
    // Restart from the candidate farthest from all recorded optima.
    u = detail::restart_point(optima, lower.size(), options.restart_candidates, rng);
    ++result.restarts;
  }
  result.evaluations = objective.evaluations();
  return result;
}

}  // namespace symgrasp::completion
