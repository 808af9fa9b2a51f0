// The parallel-jaw gripper's collision boxes and the grasp frame.
#include "grasp/grasp.hpp"

namespace symgrasp::grasp {

Pose Grasp::world_T_tcp() const {
  Pose T = Pose::Identity();
  const Vec3 z = approach.normalized();
  const Vec3 y = (closing - closing.dot(z) * z).normalized();
  T.linear().col(0) = y.cross(z);
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = centre;
  return T;
}

std::array<OrientedBox, 3> gripper_boxes(const GripperGeometry& g, const Pose& world_T_tcp, double opening,
                                         double sweep) {
  auto box = [&](const Vec3& centre_tcp, const Vec3& half) {
    OrientedBox b;
    b.world_T_box = world_T_tcp;
    b.world_T_box.translation() = world_T_tcp * centre_tcp;
    b.half_extents = half;
    return b;
  };
  // Fingers: z in [tip - length - sweep, tip]; inner faces at |y| = opening / 2.
  const double finger_z0 = g.tip_depth - g.finger_length - sweep, finger_z1 = g.tip_depth;
  const Vec3 finger_half(0.5 * g.finger_width, 0.5 * g.finger_thickness, 0.5 * (finger_z1 - finger_z0));
  const double finger_y = 0.5 * opening + 0.5 * g.finger_thickness;
  const double finger_zc = 0.5 * (finger_z0 + finger_z1);
  // Palm: behind the fingers, spanning the full stroke.
  const double palm_z1 = g.tip_depth - g.finger_length, palm_z0 = palm_z1 - g.palm_depth - sweep;
  const Vec3 palm_half(0.5 * g.palm_width, 0.5 * g.max_aperture + g.finger_thickness, 0.5 * (palm_z1 - palm_z0));
  return {box(Vec3(0.0, -finger_y, finger_zc), finger_half), box(Vec3(0.0, finger_y, finger_zc), finger_half),
          box(Vec3(0.0, 0.0, 0.5 * (palm_z0 + palm_z1)), palm_half)};
}

}  // namespace symgrasp::grasp
