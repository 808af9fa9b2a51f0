// Closed-form inverse kinematics of the S-R-S arm at a given arm angle (Shimizu, Kakuya, Yoon,
// Kitagaki and Kosuge, IEEE T-RO 24(5), 2008). The wrist centre fixes the elbow bend q4 and a circle
// of elbow positions; psi picks the elbow on it. The shoulder joints then point the upper arm at
// the elbow and turn the elbow's plane through the wrist; the wrist joints take what rotation is
// left. Each joint is an atan2 of terms linear in sin psi and cos psi; nothing iterates.
#include "arm/arm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace symgrasp::arm {
namespace {

// Below this, an atan2's arguments are treated as both zero: the joint is at a singularity and
// the next joint in the chain takes the whole rotation.
constexpr double kSingular = 1e-12;

double clamp_unit(double c) { return std::clamp(c, -1.0, 1.0); }

Eigen::Matrix3d rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return (Eigen::Matrix3d() << c, -s, 0, s, c, 0, 0, 0, 1).finished();
}
Eigen::Matrix3d rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return (Eigen::Matrix3d() << c, 0, s, 0, 1, 0, -s, 0, c).finished();
}

void check_branch(int branch) {
  if (branch < 0 || branch >= kBranches)
    throw std::invalid_argument("Lwa3: branch must be in [0, 8), got " + std::to_string(branch));
}

}  // namespace

Lwa3::ElbowCircle Lwa3::elbow_circle(const Pose& base_T_tcp) const {
  ElbowCircle c;
  const double l1 = g_.shoulder_elbow, l2 = g_.elbow_wrist;
  // The TCP frame is the last link's frame turned by Ry(pi): undo that to get joints 1-7's R.
  c.tool_rotation = base_T_tcp.linear();
  c.tool_rotation.col(0) = -c.tool_rotation.col(0);
  c.tool_rotation.col(2) = -c.tool_rotation.col(2);
  c.approach = base_T_tcp.linear().col(2);
  c.wrist = base_T_tcp.translation() - g_.wrist_tcp() * c.approach;
  const double d = c.wrist.norm();
  // A relative slack of 1e-12 keeps poses made by forward() with the elbow straight reachable.
  const double slack = 1e-12 * (l1 + l2);
  if (!(d <= l1 + l2 + slack) || d < std::abs(l1 - l2) - slack || d <= 0.0) return c;
  c.reachable = true;
  c.axis = c.wrist / d;
  c.ref = arm_angle_reference(c.wrist);
  c.ref_perp = c.axis.cross(c.ref);
  c.cos_shoulder = clamp_unit((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d));
  c.sin_shoulder = std::sqrt(1.0 - c.cos_shoulder * c.cos_shoulder);
  c.elbow_bend = std::acos(clamp_unit((d * d - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)));
  return c;
}

Joints Lwa3::solve(const ElbowCircle& c, double psi, int branch) const {
  const double shoulder = (branch & 1) ? -1.0 : 1.0;  // sign of q2
  const double elbow = (branch & 2) ? -1.0 : 1.0;     // sign of q4
  const double wrist = (branch & 4) ? -1.0 : 1.0;     // sign of q6
  Joints q;

  // Upper arm direction a (shoulder -> elbow) and forearm direction f (elbow -> wrist).
  const Vec3 radial = std::cos(psi) * c.ref + std::sin(psi) * c.ref_perp;
  const Vec3 a = c.cos_shoulder * c.axis + c.sin_shoulder * radial;
  const Vec3 f = (c.wrist - g_.shoulder_elbow * a).normalized();

  // Shoulder: Rz(q1) Ry(q2) (0, 0, -1) = (-cos q1 sin q2, -sin q1 sin q2, -cos q2) = a.
  const double a_horizontal = std::hypot(a.x(), a.y());
  q[1] = std::atan2(shoulder * a_horizontal, -a.z());
  q[0] = a_horizontal > kSingular ? std::atan2(-shoulder * a.y(), -shoulder * a.x()) : 0.0;
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);

  // Elbow: (Rz(q1) Ry(q2))ᵀ f = Rz(q3) (-sin q4, 0, -cos q4).
  const double fx = c1 * f.x() + s1 * f.y(), fy = -s1 * f.x() + c1 * f.y();
  const Vec3 g(c2 * fx - s2 * f.z(), fy, s2 * fx + c2 * f.z());
  q[3] = elbow * c.elbow_bend;
  q[2] = std::sin(c.elbow_bend) > kSingular ? std::atan2(-elbow * g.y(), -elbow * g.x()) : 0.0;

  // Wrist: M = R4ᵀ R = Rz(q5) Ry(q6) Rz(q7) (ZYZ Euler angles).
  const Eigen::Matrix3d R4 = rot_z(q[0]) * rot_y(q[1]) * rot_z(q[2]) * rot_y(q[3]);
  const Eigen::Matrix3d M = R4.transpose() * c.tool_rotation;
  const double m_horizontal = std::hypot(M(0, 2), M(1, 2));
  q[5] = std::atan2(wrist * m_horizontal, M(2, 2));
  q[4] = m_horizontal > kSingular ? std::atan2(wrist * M(1, 2), wrist * M(0, 2)) : 0.0;
  // q7 from what Rz(q5) Ry(q6) leaves (N = Rz(q7)): well conditioned even next to q6 = 0.
  const Eigen::Matrix3d N = (rot_z(q[4]) * rot_y(q[5])).transpose() * M;
  q[6] = std::atan2(N(1, 0), N(0, 0));
  return q;
}

std::optional<IkSolution> Lwa3::inverse(const Pose& base_T_tcp, double psi, int branch) const {
  check_branch(branch);
  if (!std::isfinite(psi)) return std::nullopt;
  const ElbowCircle c = elbow_circle(base_T_tcp);
  if (!c.reachable) return std::nullopt;
  const Joints q = solve(c, psi, branch);
  if (!within_limits(q)) return std::nullopt;
  return IkSolution{q, branch};
}

std::vector<IkSolution> Lwa3::inverse(const Pose& base_T_tcp, double psi) const {
  std::vector<IkSolution> solutions;
  if (!std::isfinite(psi)) return solutions;
  const ElbowCircle c = elbow_circle(base_T_tcp);
  if (!c.reachable) return solutions;
  for (int branch = 0; branch < kBranches; ++branch) {
    const Joints q = solve(c, psi, branch);
    if (within_limits(q)) solutions.push_back({q, branch});
  }
  return solutions;
}

}  // namespace symgrasp::arm
