// The paper's eq. 4: hill climbing on Yoshikawa's manipulability over the grasp family's (φ, α)
// and the arm angle ψ, all 26 neighbours checked at every move.
#include <cmath>
#include <map>

#include "grasp/grasp.hpp"
#include "grasp/grasp_internal.hpp"

namespace symgrasp::grasp {

namespace {
double wrap_angle(double a) { return std::remainder(a, 2.0 * kPi); }
}  // namespace

NeighbourMembers neighbour_members(const GraspPlanner& planner, const GraspFamily& family, const Grasp& seed,
                                   const Grasp& current, const FamilySteps& steps) {
  const bool move_phi = family.kind == GraspFamily::Kind::kRotational;
  const bool move_alpha = family.kind != GraspFamily::Kind::kNone;
  NeighbourMembers grasps;
  for (int dp = -1; dp <= 1; ++dp)
    for (int da = -1; da <= 1; ++da) {
      if ((dp && !move_phi) || (da && !move_alpha)) continue;
      if (!dp && !da) {
        grasps[{0, 0}] = current;
        continue;
      }
      Grasp g;
      const Verdict v = planner.member(seed, family, current.phi + dp * steps.delta_phi,
                                       current.alpha + da * steps.delta_alpha, g, false);
      grasps[{dp, da}] = v == Verdict::kOk ? std::optional<Grasp>(g) : std::nullopt;
    }
  return grasps;
}

std::optional<std::pair<Grasp, ArmReach::Solution>> best_move(const ArmReach& arm, const NeighbourMembers& grasps,
                                                              const ArmReach::Solution& current,
                                                              const FamilySteps& steps, double& best,
                                                              int& evaluations) {
  std::optional<std::pair<Grasp, ArmReach::Solution>> move;
  for (const auto& [key, g] : grasps) {
    if (!g) continue;
    for (int ds = -1; ds <= 1; ++ds) {
      if (!key.first && !key.second && !ds) continue;
      ++evaluations;
      const auto s = arm.solve(*g, current.variant, current.branch, wrap_angle(current.psi + ds * steps.delta_psi));
      if (s && s->manipulability > best + 1e-12) {
        best = s->manipulability;
        move = std::make_pair(*g, *s);
      }
    }
  }
  return move;
}

SearchResult optimize_manipulability(const GraspPlanner& planner, const GraspFamily& family, const Grasp& seed,
                                     const Grasp& start, const ArmReach::Solution& start_solution,
                                     const SearchOptions& options) {
  if (!planner.arm()) throw std::invalid_argument("optimize_manipulability: the planner has no arm");
  const ArmReach& arm = *planner.arm();
  SearchResult r;
  r.grasp = start;
  r.solution = start_solution;
  r.manipulability_initial = r.manipulability_final = start_solution.manipulability;
  for (; r.moves < options.max_moves;) {
    const NeighbourMembers grasps = neighbour_members(planner, family, seed, r.grasp, planner.options().steps);
    double best = r.manipulability_final;
    const auto move = best_move(arm, grasps, r.solution, planner.options().steps, best, r.evaluations);
    if (!move) break;
    r.grasp = move->first;
    r.solution = move->second;
    r.manipulability_final = best;
    ++r.moves;
  }
  return r;
}

std::optional<SearchStart> random_start(const GraspPlan& plan, const ArmReach& arm, const FamilySteps& steps,
                                        RandomStream& rng) {
  if (plan.grasps.empty()) return std::nullopt;
  const Grasp& g = plan.grasps[rng.uniform_int(plan.grasps.size())];
  const auto feasible = arm.feasible(g);
  if (feasible.empty()) return std::nullopt;
  const std::size_t first = rng.uniform_int(feasible.size());
  for (std::size_t k = 0; k < feasible.size(); ++k) {
    const auto& f = feasible[(first + k) % feasible.size()];
    // ψ on the search's lattice inside the interval (its middle when the interval is narrower).
    const long lo = long(std::ceil(f.interval.lo / steps.delta_psi - 1e-9));
    const long hi = long(std::floor(f.interval.hi / steps.delta_psi + 1e-9));
    const double psi = hi >= lo ? double(lo + long(rng.uniform_int(std::uint64_t(hi - lo + 1)))) * steps.delta_psi
                                : 0.5 * (f.interval.lo + f.interval.hi);
    if (const auto s = arm.solve(g, f.variant, f.branch, psi)) return SearchStart{g, *s};
  }
  return std::nullopt;
}

}  // namespace symgrasp::grasp
