// Small numeric and geometric helpers every module shares: π and angle conversions, orthonormal
// bases, medians and quantiles. Header-only; units as named (radians unless a name says degrees).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace symgrasp {

/// π to double precision (the value of kPi, which the C++17 standard does not provide).
inline constexpr double kPi = 3.14159265358979323846;
/// Radians of `degrees`.
constexpr double radians(double degrees) { return degrees * (kPi / 180.0); }
/// Degrees of `radians`.
constexpr double degrees(double radians) { return radians * (180.0 / kPi); }

/// \brief Two unit vectors completing unit `d` to a right-handed orthonormal basis (d, e1, e2):
/// e1 is x (or y when d is within about 25° of x) made perpendicular to d, e2 = d × e1.
/// Deterministic: the same d always gives the same basis.
inline std::pair<Eigen::Vector3d, Eigen::Vector3d> perpendicular_basis(const Eigen::Vector3d& d) {
  const Eigen::Vector3d helper = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = (helper - helper.dot(d) * d).normalized();
  return {e1, d.cross(e1)};
}

/// \brief Two unit vectors completing unit `u` to a right-handed orthonormal basis (u, e1, e2):
/// e1 = u × (the coordinate axis along u's smallest component), normalized; e2 = u × e1.
inline std::pair<Eigen::Vector3d, Eigen::Vector3d> perpendicular_basis_from_smallest_axis(const Eigen::Vector3d& u) {
  Eigen::Index axis;
  u.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d e1 = u.cross(Eigen::Vector3d::Unit(axis)).normalized();
  return {e1, u.cross(e1)};
}

/// \brief Median of `v` (taken by value: it is partially reordered): the middle value, or the mean
/// of the two middle values for an even count. Expects a non-empty `v`.
inline double median_of(std::vector<double> v) {
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  const double hi = v[m];
  if (v.size() % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m));
  return 0.5 * (lo + hi);
}

/// \brief The upper median of `v`, reordering `v` in place: the element of rank ⌊n/2⌋ (0-based), with
/// no averaging; 0 for an empty `v`.
inline double upper_median_in_place(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// \brief Nearest-rank quantile of `v` (taken by value): the element of rank round(q·(n − 1)),
/// clamped to the last; 0 for an empty `v`. q in [0, 1].
inline double nearest_rank_quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace symgrasp
