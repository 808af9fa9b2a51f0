// Feasible arm-angle intervals of one global configuration (Shimizu 2008, Sec. IV): the pitch
// joints' cosines are sinusoids in psi, so each pitch limit cuts one arc out of the circle of arm
// angles; the elbow bend q4 does not depend on psi at all.
#include "arm/arm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace symgrasp::arm {
namespace {

constexpr double kGridStep = radians(0.5);   // scan step for binding roll limits
constexpr double kBisectionTolerance = 1e-9;  // rad

const AngleInterval kWholeCircle{-kPi, kPi};

/// {psi in [-pi, pi] : A cos psi + B sin psi <= C}, sorted.
std::vector<AngleInterval> sinusoid_at_most(double A, double B, double C) {
  const double amplitude = std::hypot(A, B);
  if (amplitude <= 1e-15) {  // psi does not matter
    if (C >= 0.0) return {kWholeCircle};
    return {};
  }
  const double k = C / amplitude;  // amplitude · cos(psi - phase) <= C
  if (k >= 1.0) return {kWholeCircle};
  if (k < -1.0) return {};
  const double phase = std::atan2(B, A), half_gap = std::acos(k);
  // cos(psi - phase) <= k  <=>  psi - phase in [half_gap, 2 pi - half_gap] (mod 2 pi).
  double start = phase + half_gap;
  if (start >= kPi) start -= 2.0 * kPi;
  const double end = start + 2.0 * (kPi - half_gap);
  if (end <= kPi) return {{start, end}};
  return {{-kPi, end - 2.0 * kPi}, {start, kPi}};
}

/// Intersection of two sorted lists of disjoint intervals.
std::vector<AngleInterval> intersect(const std::vector<AngleInterval>& x,
                                     const std::vector<AngleInterval>& y) {
  std::vector<AngleInterval> out;
  std::size_t i = 0, j = 0;
  while (i < x.size() && j < y.size()) {
    const double lo = std::max(x[i].lo, y[j].lo), hi = std::min(x[i].hi, y[j].hi);
    if (lo <= hi) out.push_back({lo, hi});
    (x[i].hi < y[j].hi) ? ++i : ++j;
  }
  return out;
}

/// Sub-intervals of [lo, hi] where `ok` holds: a grid of at most kGridStep, every change of `ok`
/// between neighbours refined by bisection.
template <typename Predicate>
void scan(const AngleInterval& range, const Predicate& ok, std::vector<AngleInterval>& out) {
  const int n = std::max(1, static_cast<int>(std::ceil((range.hi - range.lo) / kGridStep)));
  auto at = [&](int j) { return j == n ? range.hi : range.lo + (range.hi - range.lo) * j / n; };
  auto boundary = [&](double a, double b, bool ok_a) {  // ok(a) == ok_a != ok(b)
    while (b - a > kBisectionTolerance) {
      const double m = 0.5 * (a + b);
      (ok(m) == ok_a ? a : b) = m;
    }
    return ok_a ? a : b;  // the feasible side
  };
  double prev = at(0), open_lo = prev;
  bool prev_ok = ok(prev);
  for (int j = 1; j <= n; ++j) {
    const double psi = at(j);
    const bool psi_ok = ok(psi);
    if (psi_ok != prev_ok) {
      const double t = boundary(prev, psi, prev_ok);
      if (prev_ok) out.push_back({open_lo, t});
      else open_lo = t;
    }
    prev = psi;
    prev_ok = psi_ok;
  }
  if (prev_ok) out.push_back({open_lo, range.hi});
}

}  // namespace

std::vector<AngleInterval> Lwa3::feasible_arm_angles(const Pose& base_T_tcp, int branch) const {
  if (branch < 0 || branch >= kBranches)
    throw std::invalid_argument("Lwa3: branch must be in [0, 8), got " + std::to_string(branch));
  const ElbowCircle c = elbow_circle(base_T_tcp);
  if (!c.reachable || c.elbow_bend > g_.pitch_limit) return {};
  const double l1 = g_.shoulder_elbow, l2 = g_.elbow_wrist, cos_limit = std::cos(g_.pitch_limit);

  // Upper arm a = cos_s u + sin_s (cos psi v0 + sin psi w0). |q2| <= limit: cos q2 = -a_z >= cos L.
  const std::vector<AngleInterval> shoulder =
      sinusoid_at_most(c.sin_shoulder * c.ref.z(), c.sin_shoulder * c.ref_perp.z(),
                       -cos_limit - c.cos_shoulder * c.axis.z());
  // Forearm f = (W - l1 a) / l2. |q6| <= limit: cos q6 = f·n >= cos L, n the approach.
  const Vec3& n = c.approach;
  const std::vector<AngleInterval> wrist = sinusoid_at_most(
      l1 * c.sin_shoulder * c.ref.dot(n), l1 * c.sin_shoulder * c.ref_perp.dot(n),
      c.wrist.dot(n) - l2 * cos_limit - l1 * c.cos_shoulder * c.axis.dot(n));
  std::vector<AngleInterval> pitch_ok = intersect(shoulder, wrist);

  // solve() wraps roll joints into [-pi, pi]: a roll limit of pi or more never binds.
  if (g_.roll_limit >= kPi) return pitch_ok;
  auto rolls_ok = [&](double psi) {
    const Joints q = solve(c, psi, branch);
    for (int i = 0; i < 7; i += 2)
      if (!(std::abs(q[i]) <= g_.roll_limit)) return false;
    return true;
  };
  std::vector<AngleInterval> out;
  for (const AngleInterval& range : pitch_ok) scan(range, rolls_ok, out);
  return out;
}

}  // namespace symgrasp::arm
