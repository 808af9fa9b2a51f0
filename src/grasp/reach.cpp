// Whether the LWA3 can take a grasp: closed-form IK on the δψ lattice of arm angles.
#include <cmath>

#include "grasp/grasp.hpp"

namespace symgrasp::grasp {

std::array<Pose, 2> ArmReach::base_T_tcp(const Grasp& grasp) const {
  const Pose base_T_world = world_T_base.inverse();
  const Pose planned = base_T_world * grasp.world_T_tcp();
  // The jaws are symmetric: turning the gripper 180° about its approach is the same grasp.
  Pose turned = planned;
  turned.linear() = planned.linear() * Eigen::AngleAxisd(kPi, Vec3::UnitZ()).toRotationMatrix();
  return {planned, turned};
}

std::optional<ArmReach::Solution> ArmReach::solve(const Grasp& grasp, int variant, int branch, double psi) const {
  const Pose pose = base_T_tcp(grasp)[std::size_t(variant)];
  const auto s = lwa3.inverse(pose, psi, branch);
  if (!s) return std::nullopt;
  Solution out;
  out.variant = variant;
  out.branch = branch;
  out.psi = psi;
  out.q = s->q;
  out.manipulability = lwa3.manipulability(s->q);
  return out;
}

bool ArmReach::reachable(const Grasp& grasp, double delta_psi) const {
  const auto poses = base_T_tcp(grasp);
  if (!lwa3.reachable(poses[0])) return false;  // the wrist centre is the same for both variants
  // Reachable when a feasible arm-angle interval holds a point of the δψ lattice the eq. 4 search
  // moves on (the intervals are closed form, so this costs a few microseconds).
  for (int variant = 0; variant < 2; ++variant)
    for (int branch = 0; branch < arm::kBranches; ++branch)
      for (const arm::AngleInterval& i : lwa3.feasible_arm_angles(poses[std::size_t(variant)], branch)) {
        const double psi = std::ceil(i.lo / delta_psi - 1e-9) * delta_psi;
        if (psi <= i.hi + 1e-9 && lwa3.inverse(poses[std::size_t(variant)], std::min(psi, i.hi), branch)) return true;
      }
  return false;
}

std::vector<ArmReach::Feasible> ArmReach::feasible(const Grasp& grasp) const {
  std::vector<Feasible> out;
  const auto poses = base_T_tcp(grasp);
  if (!lwa3.reachable(poses[0])) return out;
  for (int variant = 0; variant < 2; ++variant)
    for (int branch = 0; branch < arm::kBranches; ++branch)
      for (const arm::AngleInterval& i : lwa3.feasible_arm_angles(poses[std::size_t(variant)], branch))
        out.push_back({variant, branch, i});
  return out;
}

}  // namespace symgrasp::grasp
