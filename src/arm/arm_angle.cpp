// The arm angle psi: where the elbow sits on its circle about the shoulder->wrist axis.
#include "arm/arm.hpp"

#include <cmath>

namespace symgrasp::arm {

Vec3 arm_angle_reference(const Vec3& shoulder_to_wrist) {
  const Vec3 u = shoulder_to_wrist.normalized();
  // Below the line, in the vertical plane through it: -z minus its component along u.
  const double horizontal = std::hypot(u.x(), u.y());
  if (horizontal > 1e-9) return (u.z() * u - Vec3::UnitZ()) / horizontal;
  // Vertical shoulder->wrist: no vertical plane is distinguished; use base +x.
  return (Vec3::UnitX() - u.x() * u).normalized();
}

double Lwa3::arm_angle(const Joints& q) const {
  const Chain c = chain(q);
  const Vec3 u = c.wrist.normalized();
  const Vec3 off_axis = c.elbow - c.elbow.dot(u) * u;
  if (off_axis.norm() < 1e-12) return 0.0;  // straight elbow: psi undefined
  const Vec3 v0 = arm_angle_reference(c.wrist);
  return std::atan2(off_axis.dot(u.cross(v0)), off_axis.dot(v0));
}

}  // namespace symgrasp::arm
