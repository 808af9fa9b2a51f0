// Dynamic hill climbing (Yuret & de la Maza 1993): the refinement of the rotational axis on the
// paper's eq. 3 (§III-B), see extrusion.hpp for the contract.
#include "completion/extrusion/extrusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace symgrasp::completion {

HillClimbingResult dynamic_hill_climbing(const std::function<double(const Eigen::VectorXd&)>& f,
                                         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                         const Eigen::VectorXd& start,
                                         const HillClimbingOptions& options, RandomStream& rng) {
  const Eigen::Index d = lower.size();
  if (d < 1 || upper.size() != d || start.size() != d)
    throw std::invalid_argument("dynamic_hill_climbing: lower, upper and start must have the same size >= 1");
  if (!((upper - lower).array() > 0.0).all())
    throw std::invalid_argument("dynamic_hill_climbing: need lower < upper in every coordinate");
  if (options.max_evaluations < 1)
    throw std::invalid_argument("dynamic_hill_climbing: max_evaluations must be >= 1");
  if (!(options.initial_step > 0.0) || !(options.tolerance > 0.0))
    throw std::invalid_argument("dynamic_hill_climbing: initial_step and tolerance must be > 0");

  const Eigen::VectorXd range = upper - lower;
  auto to_world = [&](const Eigen::VectorXd& u) -> Eigen::VectorXd {
    return lower + u.cwiseProduct(range);
  };

  HillClimbingResult result;
  result.f = std::numeric_limits<double>::infinity();
  int evals = 0;
  auto eval = [&](const Eigen::VectorXd& u) {
    const Eigen::VectorXd x = to_world(u);
    const double v = f(x);
    ++evals;
    if (v < result.f || result.x.size() == 0) {
      result.f = v;
      result.x = x;
    }
    return v;
  };

  std::vector<Eigen::VectorXd> optima_u;  // recorded local optima, normalized
  std::vector<double> optima_f;           // and their values
  Eigen::VectorXd u = ((start - lower).cwiseQuotient(range)).cwiseMax(0.0).cwiseMin(1.0);

  const int n_vec = static_cast<int>(2 * d + 2);
  const int pair_plus = static_cast<int>(2 * d), pair_minus = pair_plus + 1;
  auto opposite = [&](int k) { return k ^ 1; };  // (2i, 2i+1) and (2d, 2d+1) are opposite pairs

  while (evals < options.max_evaluations) {
    // A climb from u.
    std::vector<Eigen::VectorXd> steps(n_vec, Eigen::VectorXd::Zero(d));
    for (Eigen::Index i = 0; i < d; ++i) {
      steps[2 * i](i) = options.initial_step;
      steps[2 * i + 1](i) = -options.initial_step;
    }
    Eigen::VectorXd recent = Eigen::VectorXd::Zero(d);  // sum of recent successful steps
    double fu = eval(u);
    int last_success = -1;
    bool revisited = false;
    while (evals < options.max_evaluations) {
      int best = -1;
      double best_len = -1.0;
      for (int k = 0; k < n_vec; ++k) {
        const double len = steps[k].norm();
        if (len > best_len) { best_len = len; best = k; }
      }
      if (best_len < options.tolerance) break;  // converged: every step below tolerance
      const Eigen::VectorXd trial = (u + steps[best]).cwiseMax(0.0).cwiseMin(1.0);
      bool success = false;
      if ((trial - u).norm() > 0.0) {
        const double ft = eval(trial);
        if (ft < fu) {
          success = true;
          const Eigen::VectorXd moved = trial - u;
          u = trial;
          fu = ft;
          if (last_success == best) steps[best] *= options.grow;
          steps[opposite(best)] = -options.shrink * steps[best];
          if (best < pair_plus) {
            // The pair follows the sum of the recent successful coordinate steps.
            recent += moved;
            steps[pair_plus] = recent;
            steps[pair_minus] = -options.shrink * recent;
          } else {
            recent = moved;
          }
          last_success = best;
          // Falling into a known basin: within revisit_radius of a recorded optimum and no better
          // than it. Stop this climb (it would only find that optimum again).
          bool known = false;
          for (std::size_t o = 0; o < optima_u.size() && !known; ++o)
            known = fu >= optima_f[o] && (u - optima_u[o]).norm() < options.revisit_radius;
          if (known) { revisited = true; break; }
        }
      }
      if (!success) {
        steps[best] *= options.shrink;
        if (best >= pair_plus) recent = steps[pair_plus];
        last_success = -1;
      }
    }
    if (!revisited) {
      optima_u.push_back(u);
      optima_f.push_back(fu);
      result.optima.push_back(to_world(u));
    }
    if (!options.restarts || evals >= options.max_evaluations) break;
    // Restart from the candidate farthest from all recorded optima.
    Eigen::VectorXd best_c;
    double best_dist = -1.0;
    for (int c = 0; c < std::max(1, options.restart_candidates); ++c) {
      Eigen::VectorXd cand(d);
      for (Eigen::Index i = 0; i < d; ++i) cand(i) = rng.uniform();
      double dmin = std::numeric_limits<double>::infinity();
      for (const Eigen::VectorXd& o : optima_u) dmin = std::min(dmin, (cand - o).squaredNorm());
      if (dmin > best_dist) { best_dist = dmin; best_c = cand; }
    }
    u = best_c;
    ++result.restarts;
  }
  result.evaluations = evals;
  return result;
}

}  // namespace symgrasp::completion
