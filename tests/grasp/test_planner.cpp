// The planner on solids of known shape: antipodal widths, the aperture limit, an obstacle's
// blocked arc computed in closed form, IK filtering, and the eq. 4 search against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "grasp/grasp_internal.hpp"
#include "grasp_fixtures.hpp"

namespace symgrasp::grasp {
namespace {

using testing::box;
using testing::cylinder;
using testing::side_grasp;
using testing::vertical_family;

constexpr double kDeg = M_PI / 180.0;

RandomStream stream(const std::string& stage) { return RandomStream(StreamKey{7, "test_grasp", "", "", 0, stage}); }

TEST(Planner, FiveCentimetreCylinderGetsAntipodalGraspsOfItsDiameter) {
  const double R = 0.025, H = 0.15;
  const GraspPlanner planner(cylinder(R, H), Obstacles{}, PlannerOptions{}, nullptr);
  auto rng = stream("five");
  const GraspPlan plan = planner.plan(vertical_family(0, 0, H), rng);
  ASSERT_FALSE(plan.grasps.empty());
  int across_diameter = 0;
  for (const Grasp& g : plan.grasps) {
    EXPECT_LE(g.width, 2 * R + 1e-3);
    // Antipodal: both normals within the μ = 0.5 cone about the closing line.
    EXPECT_GE(g.normals[1].dot(g.closing), std::cos(std::atan(0.5)) - 1e-9);
    EXPECT_GE(-g.normals[0].dot(g.closing), std::cos(std::atan(0.5)) - 1e-9);
    if (std::abs(g.closing.z()) < 0.1 && std::abs(g.width - 2 * R) < 0.5e-3) ++across_diameter;
  }
  EXPECT_GT(across_diameter, 72) << "side grasps across the diameter, swept about the axis";
  // Rotational families: every seed is swept through 72 steps of 5°.
  EXPECT_GE(plan.candidates, plan.seeds.size() * 72);
}

TEST(Planner, NineCentimetreCylinderHasNoGraspAcrossItsBody) {
  const double R = 0.045, H = 0.15;
  const GraspPlanner planner(cylinder(R, H), Obstacles{}, PlannerOptions{}, nullptr);
  auto rng = stream("nine");
  const GraspPlan plan = planner.plan(vertical_family(0, 0, H), rng);
  EXPECT_TRUE(plan.grasps.empty());
  EXPECT_GT(plan.rejected[std::size_t(Verdict::kTooWide)], 0u);
}

// 2-D separating-axis test of two rectangles (centre, unit axis u, half extents along u and u⊥).
struct Rect {
  Vec2 c, u;
  double hu, hv;
};
bool rects_overlap(const Rect& a, const Rect& b) {
  const Vec2 axes[4] = {a.u, {-a.u.y(), a.u.x()}, b.u, {-b.u.y(), b.u.x()}};
  for (const Vec2& n : axes) {
    auto radius = [&](const Rect& r) {
      const Vec2 v(-r.u.y(), r.u.x());
      return r.hu * std::abs(r.u.dot(n)) + r.hv * std::abs(v.dot(n));
    };
    if (std::abs((a.c - b.c).dot(n)) > radius(a) + radius(b)) return false;
  }
  return true;
}

// The gripper's top view for a horizontal side grasp through the axis (origin) from direction β,
// swept along its approach: two finger strips and the palm.
bool analytically_blocked(double beta, double opening, const GripperGeometry& g, double sweep, const Rect& obstacle) {
  const Vec2 d(std::cos(beta), std::sin(beta)), l(-d.y(), d.x());
  const double f0 = -g.tip_depth, f1 = g.finger_length - g.tip_depth + sweep;  // radial span of the fingers
  const double p0 = g.finger_length - g.tip_depth, p1 = p0 + g.palm_depth + sweep;  // of the palm
  const double fy = 0.5 * opening + 0.5 * g.finger_thickness;
  const Rect finger_a{0.5 * (f0 + f1) * d + fy * l, d, 0.5 * (f1 - f0), 0.5 * g.finger_thickness};
  const Rect finger_b{0.5 * (f0 + f1) * d - fy * l, d, 0.5 * (f1 - f0), 0.5 * g.finger_thickness};
  const Rect palm{0.5 * (p0 + p1) * d, d, 0.5 * (p1 - p0), 0.5 * g.max_aperture + g.finger_thickness};
  return rects_overlap(finger_a, obstacle) || rects_overlap(finger_b, obstacle) || rects_overlap(palm, obstacle);
}

TEST(Planner, ClutterBoxRemovesTheBlockedArcOfPhi) {
  const double R = 0.025, H = 0.12, z = 0.06;
  const Mesh can = cylinder(R, H);
  // A tall box beside the can: centre 0.12 m along +x, 4 cm square.
  const double D = 0.12, s = 0.02;
  const CollisionMesh clutter(box(D - s, D + s, -s, s, 0.25));
  Obstacles obstacles;
  obstacles.clutter = {&clutter};
  PlannerOptions options;
  const GraspPlanner planner(can, obstacles, options, nullptr);
  const GraspFamily family = vertical_family(0, 0, H);
  const Grasp seed = side_grasp(0, 0, z, Vec3::UnitX());
  const Rect obstacle{Vec2(D, 0.0), Vec2(1.0, 0.0), s, s};
  const double opening = 2 * R + options.gripper.opening_margin;
  int blocked = 0, mismatches = 0;
  const int steps = 72;
  for (int k = 0; k < steps; ++k) {
    const double phi = k * options.steps.delta_phi;
    Grasp g;
    const Verdict v = planner.member(seed, family, phi, 0.0, g);
    ASSERT_TRUE(v == Verdict::kOk || v == Verdict::kCollisionClutter) << to_string(v) << " at φ = " << phi / kDeg;
    const bool expected = analytically_blocked(phi, opening, options.gripper, options.check.approach_sweep, obstacle);
    blocked += expected;
    if ((v == Verdict::kCollisionClutter) != expected) {
      ++mismatches;
      // Only where the analytic arc ends: a neighbour within δφ has the other answer.
      const bool before = analytically_blocked(phi - options.steps.delta_phi, opening, options.gripper,
                                               options.check.approach_sweep, obstacle);
      const bool after = analytically_blocked(phi + options.steps.delta_phi, opening, options.gripper,
                                              options.check.approach_sweep, obstacle);
      EXPECT_TRUE(before != expected || after != expected) << "mismatch inside the arc at φ = " << phi / kDeg;
    }
  }
  EXPECT_GT(blocked, 6) << "the box must block a real arc for the test to mean something";
  EXPECT_LT(blocked, 36);
  EXPECT_LE(mismatches, 2);
}

TEST(Planner, ArmFiltersUnreachableGrasps) {
  const double R = 0.03, H = 0.12;
  const ArmReach arm;
  // At C3 (0.35, 0) the arm reaches part of the family; 1.2 m away, none of it.
  for (const Vec2& xy : {Vec2(0.35, 0.0), Vec2(1.2, 0.0)}) {
    const GraspPlanner planner(cylinder(R, H, xy.x(), xy.y()), Obstacles{}, PlannerOptions{}, &arm);
    auto rng = stream("reach");
    const GraspPlan plan = planner.plan(vertical_family(xy.x(), xy.y(), H), rng);
    if (xy.x() < 1.0) {
      EXPECT_FALSE(plan.grasps.empty());
      EXPECT_GT(plan.rejected[std::size_t(Verdict::kNoIk)], 0u);
      for (const Grasp& g : plan.grasps) EXPECT_TRUE(arm.reachable(g, PlannerOptions{}.steps.delta_psi));
    } else {
      EXPECT_TRUE(plan.grasps.empty());
      EXPECT_GT(plan.rejected[std::size_t(Verdict::kNoIk)], 0u);
    }
  }
}

// The IK filter moves on the configured arm-angle lattice: a grasp is reachable at step δψ exactly
// when some pose variant and IK branch has a solution at a multiple of δψ (brute force over the
// lattice), and a planner configured with that step keeps only such grasps. (At C3 ψ = 0, on every
// lattice, is feasible for every reachable grasp, so the kept set equals the 5° one here.)
TEST(Planner, ArmFilterUsesTheConfiguredArmAngleLattice) {
  const double R = 0.03, H = 0.12;
  const ArmReach arm;
  PlannerOptions coarse;
  coarse.steps.delta_psi = 40.0 * kPi / 180.0;
  const GraspPlanner unfiltered(cylinder(R, H, 0.35, 0.0), Obstacles{}, coarse, nullptr);
  const GraspPlanner filtered(cylinder(R, H, 0.35, 0.0), Obstacles{}, coarse, &arm);
  auto rng = stream("lattice");
  const GraspPlan all = unfiltered.plan(vertical_family(0.35, 0.0, H), rng);
  ASSERT_FALSE(all.grasps.empty());
  auto on_lattice = [&](const Grasp& g, double step) {
    const int n = int(std::lround(2.0 * kPi / step));
    for (int variant = 0; variant < 2; ++variant)
      for (int branch = 0; branch < arm::kBranches; ++branch)
        for (int k = -n; k <= n; ++k)
          if (std::abs(k * step) <= kPi + 1e-9 && arm.solve(g, variant, branch, k * step)) return true;
    return false;
  };
  for (const Grasp& g : all.grasps)
    EXPECT_EQ(arm.reachable(g, coarse.steps.delta_psi), on_lattice(g, coarse.steps.delta_psi));
  auto rng2 = stream("lattice");
  const GraspPlan kept = filtered.plan(vertical_family(0.35, 0.0, H), rng2);
  for (const Grasp& g : kept.grasps) EXPECT_TRUE(arm.reachable(g, coarse.steps.delta_psi));
}

TEST(Planner, SuperquadricCandidatesAreTensAlongPrincipalAxes) {
  // A superquadric-like box 5 × 4 × 10 cm at C3; its frame is the world's.
  const Mesh shape = box(0.325, 0.375, -0.02, 0.02, 0.10);
  Pose world_T_shape = Pose::Identity();
  world_T_shape.translation() = Vec3(0.35, 0.0, 0.05);
  const GraspPlanner planner(shape, Obstacles{}, PlannerOptions{}, nullptr);
  const GraspPlan plan = planner.plan_superquadric(world_T_shape, Vec3(0.025, 0.02, 0.05));
  // 5 approaches (not from below) × 2 closing axes × 3 heights.
  EXPECT_EQ(plan.candidates, 30u);
  ASSERT_FALSE(plan.grasps.empty());
  for (const Grasp& g : plan.grasps) {
    EXPECT_LE(g.approach.z(), 0.5);
    // Closing along a box axis: the width is the box's extent along it.
    const Vec3 c = g.closing.cwiseAbs();
    const double expected = c.x() > 0.9 ? 0.05 : c.y() > 0.9 ? 0.04 : 0.10;
    EXPECT_NEAR(g.width, expected, 1e-9);
  }
}

// Step 4 of the planner: a rotational family is swept through the whole turn in δφ steps, a linear
// one through every δα lattice point of its extent (counted from mid-extent), an end cap not at all.
TEST(PlannerSteps, FamilyMembersCoverTheTurnOrTheExtent) {
  const PlannerOptions o;
  const Grasp side = side_grasp(0, 0, 0.06, Vec3::UnitX());
  const auto turn = family_members(side, vertical_family(0, 0, 0.12), o);
  ASSERT_EQ(turn.size(), 72u);
  for (std::size_t k = 0; k < turn.size(); ++k) {
    EXPECT_EQ(turn[k].first, double(k) * o.steps.delta_phi);
    EXPECT_EQ(turn[k].second, 0.0);
  }
  GraspFamily prism = vertical_family(0, 0, 0.12);
  prism.kind = GraspFamily::Kind::kLinear;
  prism.alpha_min = 0.013;  // extent [1.3, 12] cm: mid-extent 6.65 cm
  const auto slide = family_members(side, prism, o);
  const double mid = 0.5 * (prism.alpha_min + prism.alpha_max);
  ASSERT_EQ(slide.size(), 11u);  // α = −5 .. 5 cm
  for (const auto& [phi, alpha] : slide) {
    EXPECT_EQ(phi, 0.0);
    EXPECT_GE(mid + alpha, prism.alpha_min);
    EXPECT_LE(mid + alpha, prism.alpha_max);
  }
  EXPECT_NEAR(slide.front().second, -0.05, 1e-12);
  EXPECT_NEAR(slide.back().second, 0.05, 1e-12);
  Grasp cap = side;
  cap.approach = Vec3(0.3, 0.0, -1.0).normalized();  // 17° off the axis: an end-cap grasp
  const auto stay = family_members(cap, prism, o);
  ASSERT_EQ(stay.size(), 1u);
  EXPECT_EQ(stay.front(), std::make_pair(0.0, 0.0));
}

// One move of the eq. 4 search: the neighbours of a member are its family's (Δφ, Δα) ∈ {−1, 0, 1}²
// (Δφ only on a rotational family), and the move goes to the neighbour of highest manipulability
// over those members and ψ − δψ, ψ, ψ + δψ, as brute force over the same 26 neighbours finds it;
// with nothing better, no move.
TEST(ManipulabilitySearchSteps, BestMoveIsTheBestOfTheNeighbours) {
  const double R = 0.03, H = 0.12, x = 0.35, y = 0.0;
  const ArmReach arm;
  const GraspPlanner planner(cylinder(R, H, x, y), Obstacles{}, PlannerOptions{}, &arm);
  const GraspFamily family = vertical_family(x, y, H);
  const Grasp seed = side_grasp(x, y, 0.06, Vec3::UnitY());
  const FamilySteps options;  // the planner's default lattice
  int moves_checked = 0;
  for (int k = 0; k < 72; k += 9) {
    Grasp g;
    if (planner.member(seed, family, k * options.delta_phi, 0.0, g, false) != Verdict::kOk) continue;
    const auto feasible = arm.feasible(g);
    if (feasible.empty()) continue;
    const auto start = arm.solve(g, feasible[0].variant, feasible[0].branch,
                                 0.5 * (feasible[0].interval.lo + feasible[0].interval.hi));
    if (!start) continue;
    const NeighbourMembers n = neighbour_members(planner, family, seed, g, options);
    ASSERT_EQ(n.size(), 9u) << "a rotational family moves in φ and α";
    for (const auto& [key, member] : n) {
      if (!member) continue;
      EXPECT_NEAR(member->phi, g.phi + key.first * options.delta_phi, 1e-12);
      EXPECT_NEAR(member->alpha, g.alpha + key.second * options.delta_alpha, 1e-12);
    }
    double brute = start->manipulability;
    int solves = 0;
    for (const auto& [key, member] : n)
      for (int ds = -1; ds <= 1; ++ds) {
        if (!member || (!key.first && !key.second && !ds)) continue;
        ++solves;
        const auto s = arm.solve(*member, start->variant, start->branch,
                                 std::remainder(start->psi + ds * options.delta_psi, 2.0 * kPi));
        if (s) brute = std::max(brute, s->manipulability);
      }
    double best = start->manipulability;
    int evaluations = 0;
    const auto move = best_move(arm, n, *start, options, best, evaluations);
    EXPECT_EQ(evaluations, solves);
    if (brute > start->manipulability + 1e-12) {
      ASSERT_TRUE(move);
      EXPECT_EQ(best, brute);
      EXPECT_EQ(move->second.manipulability, brute);
      EXPECT_EQ(move->second.variant, start->variant);
      EXPECT_EQ(move->second.branch, start->branch);
      ++moves_checked;
    } else {
      EXPECT_FALSE(move);
    }
    double unbeatable = brute + 1.0;
    EXPECT_FALSE(best_move(arm, n, *start, options, unbeatable, evaluations)) << "nothing beats the best by 1";
  }
  EXPECT_GE(moves_checked, 2);
  GraspFamily prism = family;
  prism.kind = GraspFamily::Kind::kLinear;
  Grasp g;
  ASSERT_EQ(planner.member(seed, prism, 0.0, 0.0, g, false), Verdict::kOk);
  EXPECT_EQ(neighbour_members(planner, prism, seed, g, options).size(), 3u) << "a linear family moves in α only";
}

TEST(ManipulabilitySearch, EndsAtLatticeMaximaAndFindsTheBruteForceMaximum) {
  // A can at C3 and one seed: a side grasp at mid-height. Brute force over (φ, α, ψ) on the
  // search's lattice for one pose variant and IK branch; then the search from starts spread over
  // the family. Every search must end at a lattice local maximum (no neighbour better: eq. 4's
  // stopping rule), and the best of them at the brute-force maximum, within one step.
  const double R = 0.03, H = 0.12, x = 0.35, y = 0.0;
  const ArmReach arm;
  const GraspPlanner planner(cylinder(R, H, x, y), Obstacles{}, PlannerOptions{}, &arm);
  const GraspFamily family = vertical_family(x, y, H);
  const Grasp seed = side_grasp(x, y, 0.06, Vec3::UnitY());
  const FamilySteps options;  // the planner's default lattice
  const int variant = 0;
  int branch = -1;
  // w on the lattice: φ index k in [0, 72), α index a in [-7, 7], ψ index p in [-36, 36).
  std::map<std::array<int, 3>, double> w;
  for (int k = 0; k < 72; ++k)
    for (int a = -7; a <= 7; ++a) {
      Grasp g;
      if (planner.member(seed, family, k * options.delta_phi, a * options.delta_alpha, g, false) != Verdict::kOk) continue;
      if (branch < 0)
        for (const auto& f : arm.feasible(g))
          if (f.variant == variant) branch = f.branch;
      if (branch < 0) continue;
      for (int p = -36; p < 36; ++p)
        if (const auto s = arm.solve(g, variant, branch, p * options.delta_psi)) w[{k, a, p}] = s->manipulability;
    }
  ASSERT_GT(w.size(), 100u);
  const auto best = std::max_element(w.begin(), w.end(), [](const auto& l, const auto& r) { return l.second < r.second; });
  const auto wrap = [](int i) { return ((i % 72) + 72) % 72; };
  const auto wrap_psi = [](int i) { return ((i + 36) % 72 + 72) % 72 - 36; };
  const auto index = [&](const Grasp& g, double psi) {
    return std::array<int, 3>{wrap(int(std::lround(g.phi / options.delta_phi))), int(std::lround(g.alpha / options.delta_alpha)),
                              wrap_psi(int(std::lround(psi / options.delta_psi)))};
  };
  double best_end = 0.0;
  std::array<int, 3> best_end_at{};
  int searches = 0;
  for (int k = 0; k < 72; k += 6) {
    Grasp g;
    if (planner.member(seed, family, k * options.delta_phi, 0.0, g, false) != Verdict::kOk) continue;
    std::optional<ArmReach::Solution> s;
    for (int p = -36; p < 36 && !s; ++p) s = arm.solve(g, variant, branch, p * options.delta_psi);
    if (!s) continue;
    const SearchResult r = optimize_manipulability(planner, family, seed, g, *s, SearchOptions{});
    ++searches;
    EXPECT_GE(r.manipulability_final, r.manipulability_initial);
    const auto end = index(r.grasp, r.solution.psi);
    ASSERT_TRUE(w.count(end));
    EXPECT_NEAR(w[end], r.manipulability_final, 1e-9);
    for (int dk = -1; dk <= 1; ++dk)
      for (int da = -1; da <= 1; ++da)
        for (int dp = -1; dp <= 1; ++dp) {
          const std::array<int, 3> n{wrap(end[0] + dk), end[1] + da, wrap_psi(end[2] + dp)};
          if (w.count(n)) {
            EXPECT_LE(w[n], r.manipulability_final + 1e-12) << "a better neighbour was left";
          }
        }
    if (r.manipulability_final > best_end) best_end = r.manipulability_final, best_end_at = end;
  }
  ASSERT_GE(searches, 3);
  const std::array<int, 3> at = best->first;
  EXPECT_LE(std::min(wrap(best_end_at[0] - at[0]), wrap(at[0] - best_end_at[0])), 1);
  EXPECT_LE(std::abs(best_end_at[1] - at[1]), 1);
  EXPECT_LE(std::abs(wrap_psi(best_end_at[2] - at[2])), 1);
  EXPECT_NEAR(best_end, best->second, 1e-12);
}

}  // namespace
}  // namespace symgrasp::grasp
