// Construction, joint limits, reach and global configurations of the LWA3.
#include "arm/arm.hpp"

#include <cmath>
#include <string>

namespace symgrasp::arm {

Lwa3::Lwa3(Lwa3Geometry g) : g_(g) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(std::string("LWA3 geometry: ") + name + " must be a positive length, got " +
                       std::to_string(v));
  };
  positive(g_.shoulder_elbow, "shoulder_elbow");
  positive(g_.elbow_wrist, "elbow_wrist");
  positive(g_.wrist_flange, "wrist_flange");
  positive(g_.flange_tcp, "flange_tcp");
  auto limit = [](double v, const char* name) {
    if (!(v > 0.0 && v <= 2.0 * kPi))
      throw InputError(std::string("LWA3 geometry: ") + name + " must be in (0, 2 pi] rad, got " +
                       std::to_string(v));
  };
  limit(g_.roll_limit, "roll_limit");
  limit(g_.pitch_limit, "pitch_limit");
}

bool Lwa3::within_limits(const Joints& q) const {
  for (int i = 0; i < 7; ++i) {
    const double limit = (i % 2 == 0) ? g_.roll_limit : g_.pitch_limit;  // q1, q3, q5, q7 roll
    if (!(std::abs(q[i]) <= limit)) return false;                         // NaN fails too
  }
  return true;
}

bool Lwa3::reachable(const Pose& base_T_tcp) const {
  const Vec3 approach = base_T_tcp.linear().col(2);
  const double d = (base_T_tcp.translation() - g_.wrist_tcp() * approach).norm();
  return d <= g_.shoulder_elbow + g_.elbow_wrist &&
         d >= std::abs(g_.shoulder_elbow - g_.elbow_wrist);
}

int branch_of(const Joints& q) {
  return (q[1] < 0.0 ? 1 : 0) | (q[3] < 0.0 ? 2 : 0) | (q[5] < 0.0 ? 4 : 0);
}

}  // namespace symgrasp::arm
