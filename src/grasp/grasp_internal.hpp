// Internal helpers shared by the grasp module's translation units.
#pragma once

#include "grasp/grasp.hpp"

#include <map>
#include <optional>
#include <utility>
#include <vector>

namespace symgrasp::grasp {

/// Whether an oriented box dips below the table top plus its clearance.
bool box_below_table(const OrientedBox& box, const Obstacles& obstacles);
/// The first collision of the gripper swept along its approach: table, then object, then clutter.
Verdict swept_gripper_collision(const GripperGeometry& gripper, const Pose& world_T_tcp, double opening, double sweep,
                                const CollisionMesh* object, const Obstacles& obstacles);
/// |(c − p)·(ĝ × u)|: gravity's lever about the contact axis u through p (ĝ = −z), m.
double gravity_lever(const Vec3& centre_of_mass, const Vec3& contact_midpoint, const Vec3& contact_axis);
/// Whether the outward normal lies within the friction cone of half-angle atan(μ) about `axis`.
bool within_cone(const Vec3& normal, const Vec3& axis, double friction);


/// \brief The members (φ rad, α m) a seed's family is swept through (GraspPlanner::plan's step 4):
/// k·δφ for k = 0 .. round(2π/δφ) − 1 about a rotational axis; k·δα along a linear one, every
/// lattice point from mid-extent within [alpha_min, alpha_max]; only (0, 0) for an end-cap grasp
/// (approach within 30° of a linear axis: moving along it leaves the cap).
std::vector<std::pair<double, double>> family_members(const Grasp& seed, const GraspFamily& family,
                                                      const PlannerOptions& options);

// The steps of one move of the eq. 4 search (optimize_manipulability, manipulability_search.cpp).

/// The grasps at the (Δφ, Δα) ∈ {−1, 0, 1}² neighbours of a family member, keyed by the steps.
using NeighbourMembers = std::map<std::pair<int, int>, std::optional<Grasp>>;

/// \brief The members at the 9 (φ, α) neighbours of `current` (itself at (0, 0)), each checked
/// once without the IK test (nullopt where invalid); φ moves only on rotational families, α on
/// rotational and linear ones, so the other neighbours are left out.
NeighbourMembers neighbour_members(const GraspPlanner& planner, const GraspFamily& family, const Grasp& seed,
                                   const Grasp& current, const FamilySteps& steps);

/// \brief The move to the neighbour of highest manipulability among the valid members' ψ − δψ, ψ,
/// ψ + δψ (the current one's ψ aside: 26 neighbours at most), solved on the current solution's
/// pose variant and IK branch; it must beat `best` by 1e-12, which then becomes its
/// manipulability. The earliest of equal ones wins. nullopt: no neighbour improves (the search
/// stops). Each solve is counted in `evaluations`.
std::optional<std::pair<Grasp, ArmReach::Solution>> best_move(const ArmReach& arm, const NeighbourMembers& grasps,
                                                              const ArmReach::Solution& current,
                                                              const FamilySteps& steps, double& best,
                                                              int& evaluations);

}  // namespace symgrasp::grasp
