// Simulated execution of a planned grasp on the ground-truth object, replacing the paper's
// physical trials (docs/CONVENTIONS.md §12): calibration error, approach, closing, friction and lifting.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "grasp/grasp.hpp"
#include "grasp/grasp_internal.hpp"

namespace symgrasp::grasp {

Pose sample_calibration_error(RandomStream& rng, const ExecutionOptions& options, const Vec3& about) {
  const Vec3 axis = rng.unit_vector();
  const double angle = rng.gaussian(0.0, options.sigma_rotation);
  const Vec3 t(rng.gaussian(0.0, options.sigma_translation), rng.gaussian(0.0, options.sigma_translation),
               rng.gaussian(0.0, options.sigma_translation));
  Pose rotate = Pose::Identity();
  rotate.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  Pose about_T = Pose::Identity();
  about_T.translation() = about;
  Pose translate = Pose::Identity();
  translate.translation() = t;
  return translate * about_T * rotate * about_T.inverse();
}

namespace {

/// The executed grasp: `planned` moved by `error`, the jaws at the planned opening (the full
/// aperture when none is planned), and where each jaw first meets the object on the closing line
/// (the outermost crossing on its side).
struct Jaws {
  Pose world_T_tcp;
  Vec3 centre, closing;
  double opening = 0.0;
  std::optional<LineCrossing> minus, plus;
};

Jaws close_jaws(const Grasp& planned, const CollisionMesh& truth, const GripperGeometry& gripper, const Pose& error) {
  Jaws j;
  j.world_T_tcp = error * planned.world_T_tcp();
  j.centre = j.world_T_tcp.translation();
  j.closing = j.world_T_tcp.linear().col(1);
  j.opening = planned.opening > 0.0 ? planned.opening : gripper.max_aperture;
  for (const LineCrossing& h : truth.crossings(j.centre, j.closing, -0.5 * j.opening, 0.5 * j.opening)) {
    if (h.t < 0.0 && !j.minus) j.minus = h;
    if (h.t > 0.0) j.plus = h;
  }
  return j;
}

}  // namespace

Execution execute_grasp(const Grasp& planned, const CollisionMesh& truth, const Vec3& com, const Obstacles& obstacles,
                        const GripperGeometry& gripper, const ExecutionOptions& options, const Pose& error) {
  Execution e;
  const Jaws j = close_jaws(planned, truth, gripper, error);
  // 1. Open and approach: any contact before the jaws close is premature.
  switch (swept_gripper_collision(gripper, j.world_T_tcp, j.opening, options.contact.approach_sweep, &truth, obstacles)) {
    case Verdict::kCollisionObject: e.failure = "contact while approaching the object"; return e;
    case Verdict::kCollisionTable: e.failure = "contact while approaching the table"; return e;
    case Verdict::kCollisionClutter: e.failure = "contact while approaching clutter"; return e;
    default: break;
  }
  // 2. Close: each jaw stops at the first material it meets on the closing line.
  if (!j.minus || !j.plus) {
    e.failure = "a finger missed the object";
    return e;
  }
  e.width = j.plus->t - j.minus->t;
  // 3. Friction: both contact normals within the cone about the closing line.
  if (!within_cone(j.minus->normal, -j.closing, options.contact.friction) || !within_cone(j.plus->normal, j.closing, options.contact.friction)) {
    e.failure = "contacts outside the friction cone";
    return e;
  }
  // 4. Lift: gravity's moment about the contact axis must not turn the object out of the jaws.
  const Vec3 p = j.centre + 0.5 * (j.minus->t + j.plus->t) * j.closing;
  e.moment_arm = gravity_lever(com, p, j.closing);
  if (e.moment_arm > options.contact.max_moment_arm) {
    e.failure = "the object would pivot out";
    return e;
  }
  e.success = true;
  return e;
}

ForceClosure force_closure(const Grasp& planned, const CollisionMesh& truth, const GripperGeometry& gripper,
                           const Pose& error) {
  ForceClosure f;
  const Jaws j = close_jaws(planned, truth, gripper, error);
  if (!j.minus || !j.plus) return f;
  f.contact = true;
  // Contact i's inward normal −n_i must lie within atan(μ) of the line toward the other contact:
  // along the closing line, +closing at the − contact and −closing at the + contact.
  auto needed = [](const Vec3& outward, const Vec3& toward_other) {
    const double c = std::clamp(-outward.normalized().dot(toward_other), -1.0, 1.0);
    if (c <= 0.0) return std::numeric_limits<double>::infinity();
    return std::sqrt(std::max(0.0, 1.0 - c * c)) / c;
  };
  f.mu_needed = std::max(needed(j.minus->normal, j.closing), needed(j.plus->normal, -j.closing));
  for (int k = 1; k <= 12; ++k)
    if (0.1 * k + 1e-12 >= f.mu_needed) {
      f.mu_grid = 0.1 * k;
      break;
    }
  return f;
}

}  // namespace symgrasp::grasp
