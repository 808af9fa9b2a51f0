// Internal helpers shared by the grasp module's translation units.
#pragma once

#include "grasp/grasp.hpp"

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

}  // namespace symgrasp::grasp
