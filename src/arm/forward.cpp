// Forward kinematics of the LWA3: the chain of joint rotations from the base to the tool point.
#include "arm/arm.hpp"

namespace symgrasp::arm {
namespace {

Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

}  // namespace

Lwa3::Chain Lwa3::chain(const Joints& q) const {
  // Roll joints (even index) turn about the local z axis, pitch joints about the local y axis;
  // every link runs along local -z (the arm hangs down at zero).
  Chain c;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 7; ++i) {
    R = R * ((i % 2 == 0) ? rot_z(q[i]) : rot_y(q[i]));
    c.frames[i] = R;
  }
  c.elbow = -g_.shoulder_elbow * c.frames[2].col(2);
  c.wrist = c.elbow - g_.elbow_wrist * c.frames[3].col(2);
  c.tcp = c.wrist - g_.wrist_tcp() * c.frames[6].col(2);
  return c;
}

Pose Lwa3::forward(const Joints& q) const {
  const Chain c = chain(q);
  Pose T = Pose::Identity();
  // Ry(pi) turns the last link's frame into the TCP frame: z = approach (along the last link,
  // away from the wrist), y kept (the jaws close along it), x = y × z.
  Eigen::Matrix3d R = c.frames[6];
  R.col(0) = -R.col(0);
  R.col(2) = -R.col(2);
  T.linear() = R;
  T.translation() = c.tcp;
  return T;
}

Vec3 Lwa3::elbow(const Joints& q) const {
  return -g_.shoulder_elbow * (rot_z(q[0]) * rot_y(q[1])).col(2);
}

Vec3 Lwa3::wrist(const Joints& q) const { return chain(q).wrist; }

std::array<Vec3, 4> Lwa3::joint_centres(const Joints& q) const {
  const Chain c = chain(q);
  return {Vec3::Zero(), c.elbow, c.wrist, c.tcp};
}

}  // namespace symgrasp::arm
