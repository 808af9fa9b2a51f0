// Geometric Jacobian at the tool point and Yoshikawa's manipulability.
#include "arm/arm.hpp"

#include <algorithm>
#include <cmath>

namespace symgrasp::arm {

Jacobian Lwa3::jacobian(const Joints& q) const {
  const Chain c = chain(q);
  Jacobian J;
  for (int i = 0; i < 7; ++i) {
    // Joint i turns about an axis of the frame before it (z for roll, y for pitch), through the
    // shoulder (joints 1-3), the elbow (4) or the wrist (5-7).
    const Eigen::Matrix3d before = (i == 0) ? Eigen::Matrix3d::Identity() : c.frames[i - 1];
    const Vec3 axis = before.col(i % 2 == 0 ? 2 : 1);
    const Vec3 centre = (i < 3) ? Vec3::Zero() : (i == 3 ? c.elbow : c.wrist);
    J.block<3, 1>(0, i) = axis.cross(c.tcp - centre);
    J.block<3, 1>(3, i) = axis;
  }
  return J;
}

double Lwa3::manipulability(const Joints& q) const {
  const Jacobian J = jacobian(q);
  const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
  // J Jᵀ is positive semi-definite; rounding can push its determinant just below 0 at a
  // singularity.
  return std::sqrt(std::max(0.0, JJt.determinant()));
}

}  // namespace symgrasp::arm
