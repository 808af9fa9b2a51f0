// Dynamic hill climbing (Yuret & de la Maza 1993; completion/extrusion): the multimodal Shekel
// function, bounds, budget and determinism; its pieces (the normalized objective, the step
// vectors, one climb, the restart point) on their own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>

#include "completion/extrusion/hill_climbing.hpp"
#include "completion/extrusion/hill_climbing_steps.hpp"
#include "core/core.hpp"

using namespace symgrasp;
using namespace symgrasp::completion;

namespace {

/// Shekel's foxholes in 4-D, m = 10, the standard constants (Dixon & Szegő 1978): global minimum
/// −10.5364 at ≈ (4, 4, 4, 4) in [0, 10]^4, nine other local minima at the other rows of A.
double shekel10(const Eigen::VectorXd& x) {
  static const double A[10][4] = {{4, 4, 4, 4}, {1, 1, 1, 1}, {8, 8, 8, 8}, {6, 6, 6, 6}, {3, 7, 3, 7},
                                  {2, 9, 2, 9}, {5, 5, 3, 3}, {8, 1, 8, 1}, {6, 2, 6, 2}, {7, 3.6, 7, 3.6}};
  static const double c[10] = {0.1, 0.2, 0.2, 0.4, 0.4, 0.6, 0.3, 0.7, 0.5, 0.5};
  double f = 0;
  for (int i = 0; i < 10; ++i) {
    double s = c[i];
    for (int j = 0; j < 4; ++j) s += (x(j) - A[i][j]) * (x(j) - A[i][j]);
    f -= 1.0 / s;
  }
  return f;
}

RandomStream stream(std::int64_t trial, const std::string& stage = "hill_climbing") {
  return RandomStream(StreamKey{7, "test", "shekel", "", trial, stage});
}

}  // namespace

TEST(DynamicHillClimbing, FindsTheShekel10GlobalMinimumInNineOfTenSeeds) {
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(4), hi = Eigen::VectorXd::Constant(4, 10.0);
  HillClimbingOptions opt;  // 2000 evaluations, initial step 0.1, tolerance 1e-4
  int successes = 0;
  for (int seed = 0; seed < 10; ++seed) {
    RandomStream rng = stream(seed);
    Eigen::VectorXd start(4);
    for (int i = 0; i < 4; ++i) start(i) = rng.uniform(0.0, 10.0);
    const HillClimbingResult r = dynamic_hill_climbing(shekel10, lo, hi, start, opt, rng);
    EXPECT_LE(r.evaluations, opt.max_evaluations);
    const bool ok = r.f < -10.53 && (r.x - Eigen::VectorXd::Constant(4, 4.0)).norm() < 0.01;
    successes += ok;
    std::printf("shekel seed %d: f = %.5f at (%.4f %.4f %.4f %.4f), %d evaluations, %d restarts\n", seed, r.f,
                r.x(0), r.x(1), r.x(2), r.x(3), r.evaluations, r.restarts);
  }
  std::printf("shekel successes: %d / 10\n", successes);
  EXPECT_GE(successes, 9);
}

TEST(DynamicHillClimbing, ConvergesOnAQuadraticAndStaysInTheBox) {
  // Minimum outside the box at (2, -1): the answer is the box corner (1, 0).
  auto f = [](const Eigen::VectorXd& x) { return (x(0) - 2) * (x(0) - 2) + (x(1) + 1) * (x(1) + 1); };
  Eigen::VectorXd lo(2), hi(2), start(2);
  lo << -1, 0;
  hi << 1, 3;
  start << 0, 2;
  HillClimbingOptions opt;
  opt.max_evaluations = 500;
  opt.restarts = false;
  RandomStream rng = stream(0);
  bool inside = true;
  auto g = [&](const Eigen::VectorXd& x) {
    inside = inside && (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
    return f(x);
  };
  const HillClimbingResult r = dynamic_hill_climbing(g, lo, hi, start, opt, rng);
  EXPECT_TRUE(inside);
  EXPECT_NEAR(r.x(0), 1.0, 1e-9);
  EXPECT_NEAR(r.x(1), 0.0, 1e-9);
  EXPECT_EQ(r.restarts, 0);
  EXPECT_LT(r.evaluations, 500);  // converged (steps below tolerance) before the budget
  ASSERT_EQ(r.optima.size(), 1u);
}

TEST(DynamicHillClimbing, SameStreamSameResultAndBudgetRespected) {
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(4), hi = Eigen::VectorXd::Constant(4, 10.0);
  HillClimbingOptions opt;
  opt.max_evaluations = 700;
  int calls = 0;
  auto counted = [&](const Eigen::VectorXd& x) { ++calls; return shekel10(x); };
  RandomStream a = stream(3), b = stream(3);
  const Eigen::VectorXd start = Eigen::VectorXd::Constant(4, 5.0);
  const HillClimbingResult ra = dynamic_hill_climbing(counted, lo, hi, start, opt, a);
  EXPECT_EQ(calls, ra.evaluations);
  EXPECT_EQ(ra.evaluations, 700);  // restarts use the whole budget
  const HillClimbingResult rb = dynamic_hill_climbing(shekel10, lo, hi, start, opt, b);
  EXPECT_EQ(ra.f, rb.f);
  EXPECT_EQ(ra.x, rb.x);
  EXPECT_EQ(ra.restarts, rb.restarts);
  EXPECT_GE(ra.restarts, 1);
}

TEST(DynamicHillClimbing, RejectsBadInput) {
  RandomStream rng = stream(0);
  auto f = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  EXPECT_THROW(dynamic_hill_climbing(f, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2),
                                     Eigen::VectorXd::Zero(2), {}, rng),
               std::invalid_argument);
  EXPECT_THROW(dynamic_hill_climbing(f, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(3),
                                     Eigen::VectorXd::Zero(2), {}, rng),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The pieces. The normalized objective maps [0, 1]^d onto the box, counts evaluations against the
// budget and keeps the best point in the caller's units.
TEST(HillClimbingSteps, NormalizedObjectiveMapsTheBoxCountsAndKeepsTheBest) {
  Eigen::VectorXd lo(2), hi(2);
  lo << -1, 2;
  hi << 3, 4;
  const std::function<double(const Eigen::VectorXd&)> f = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  HillClimbingResult best;
  detail::NormalizedObjective objective(f, lo, hi, 2, best);
  EXPECT_EQ(objective.to_world(Eigen::Vector2d(0, 0)), lo);
  EXPECT_EQ(objective.to_world(Eigen::Vector2d(1, 1)), hi);
  EXPECT_EQ(objective.to_world(Eigen::Vector2d(0.25, 0.5)), Eigen::Vector2d(0, 3));
  EXPECT_FALSE(objective.spent());
  EXPECT_EQ(objective(Eigen::Vector2d(1, 1)), 25.0);  // (3, 4)
  EXPECT_EQ(objective(Eigen::Vector2d(0.25, 0)), 4.0);  // (0, 2): better, kept
  EXPECT_TRUE(objective.spent());
  EXPECT_EQ(objective.evaluations(), 2);
  EXPECT_EQ(best.f, 4.0);
  EXPECT_EQ(best.x, Eigen::Vector2d(0, 2));
}

// The step vectors: ±initial_step per coordinate, the longest tried first (lowest index on ties);
// a success sets the opposite to −shrink·v and the pair to the recent steps, a second success in
// a row grows v, a failure shrinks it.
TEST(HillClimbingSteps, StepVectorsGrowOnRepeatedSuccessAndShrinkOnFailure) {
  HillClimbingOptions o;
  detail::StepVectors v(2, 0.1);
  ASSERT_EQ(v.steps.size(), 6u);
  EXPECT_EQ(v.pair_plus, 4);
  EXPECT_EQ(v.steps[1], Eigen::Vector2d(-0.1, 0));
  EXPECT_EQ(v.steps[3], Eigen::Vector2d(0, -0.1));
  EXPECT_EQ(v.longest(), std::make_pair(0, 0.1));
  v.succeeded(0, Eigen::Vector2d(0.1, 0), o);
  EXPECT_EQ(v.steps[0], Eigen::Vector2d(0.1, 0));  // first success: no growth
  EXPECT_EQ(v.steps[1], Eigen::Vector2d(-o.shrink * 0.1, 0));
  EXPECT_EQ(v.steps[4], Eigen::Vector2d(0.1, 0));  // the pair follows the recent steps
  v.succeeded(0, Eigen::Vector2d(0.1, 0), o);
  EXPECT_EQ(v.steps[0], Eigen::Vector2d(0.1 * o.grow, 0));
  EXPECT_EQ(v.steps[4], Eigen::Vector2d(0.2, 0));
  EXPECT_EQ(v.longest().first, 0);
  v.failed(0, o.shrink);
  EXPECT_EQ(v.steps[0], Eigen::Vector2d(0.1 * o.grow * o.shrink, 0));
  EXPECT_EQ(v.last_success, -1);
}

// One climb from a corner of the box reaches the interior minimum of a quadratic within the
// tolerance and records its value; started inside a known basin (within revisit_radius of a
// recorded optimum that it cannot beat) it stops after its first step.
TEST(HillClimbingSteps, AClimbReachesTheMinimumOrStopsInAKnownBasin) {
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(2, -1.0), hi = Eigen::VectorXd::Constant(2, 1.0);
  const std::function<double(const Eigen::VectorXd&)> f = [](const Eigen::VectorXd& x) {
    return (x(0) - 0.3) * (x(0) - 0.3) + (x(1) + 0.2) * (x(1) + 0.2);
  };
  HillClimbingOptions o;
  HillClimbingResult best;
  detail::NormalizedObjective objective(f, lo, hi, 2000, best);
  const detail::ClimbEnd end = detail::climb_from(Eigen::Vector2d(1, 1), objective, {}, o);
  EXPECT_FALSE(end.revisited);
  const Eigen::VectorXd x = objective.to_world(end.u);
  EXPECT_NEAR(x(0), 0.3, 1e-3);
  EXPECT_NEAR(x(1), -0.2, 1e-3);
  EXPECT_EQ(end.f, best.f);
  EXPECT_LT(objective.evaluations(), 2000);  // converged before the budget

  detail::KnownOptima known;
  known.u.push_back(end.u);
  known.f.push_back(end.f);
  HillClimbingResult again;
  detail::NormalizedObjective second(f, lo, hi, 2000, again);
  const detail::ClimbEnd revisit = detail::climb_from(end.u + Eigen::Vector2d(0.02, 0.02), second, known, o);
  EXPECT_TRUE(revisit.revisited);
  EXPECT_LT(second.evaluations(), objective.evaluations());
  EXPECT_TRUE(detail::in_known_basin(end.u, end.f, known, o.revisit_radius));
  EXPECT_FALSE(detail::in_known_basin(end.u, end.f - 1.0, known, o.revisit_radius));  // better: not known
}

// The restart point is, of the candidates the stream draws (d uniforms each, in order), the one
// farthest from its nearest recorded optimum; at least one candidate is drawn.
TEST(HillClimbingSteps, RestartPointIsTheCandidateFarthestFromTheOptima) {
  detail::KnownOptima known;
  known.u = {Eigen::Vector3d(0.1, 0.1, 0.1), Eigen::Vector3d(0.9, 0.5, 0.2)};
  known.f = {0.0, 0.0};
  RandomStream rng = stream(11, "restart"), replay = stream(11, "restart");
  const Eigen::VectorXd chosen = detail::restart_point(known, 3, 5, rng);
  double best = -1.0;
  Eigen::VectorXd expected;
  for (int c = 0; c < 5; ++c) {
    Eigen::VectorXd cand(3);
    for (int i = 0; i < 3; ++i) cand(i) = replay.uniform();
    const double d = std::min((cand - known.u[0]).squaredNorm(), (cand - known.u[1]).squaredNorm());
    if (d > best) best = d, expected = cand;
  }
  EXPECT_EQ(chosen, expected);
  EXPECT_EQ(rng.uniform(), replay.uniform());  // both streams drew 15 numbers

  RandomStream one = stream(12, "restart"), one_replay = stream(12, "restart");
  const Eigen::VectorXd first = detail::restart_point(detail::KnownOptima{}, 2, 0, one);
  EXPECT_EQ(first(0), one_replay.uniform());
  EXPECT_EQ(first(1), one_replay.uniform());
}
