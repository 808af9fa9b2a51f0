// Dynamic hill climbing (Yuret & de la Maza 1993; completion/extrusion): the multimodal Shekel
// function, bounds, budget and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "completion/extrusion/extrusion.hpp"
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
