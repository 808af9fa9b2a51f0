// symgrasp grasp: parallel-jaw grasp planning on completed meshes, grasp families along extrusion
// axes, the paper's eq. 4 manipulability search, and simulated execution on the ground truth.
// Units: metres and radians; every pose and point is in the world frame (docs/CONVENTIONS.md §2).
//
// Paper: Quispe, Milville, Gutiérrez, Erdogan, Stilman, Christensen, Ben Amor, "Exploiting
// Symmetries and Extrusions for Grasping Household Objects", ICRA 2015, §IV and §V-B. The paper
// leaves the planner's details open; ours are stated here and in docs/CONVENTIONS.md §12.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arm/arm.hpp"
#include "core/core.hpp"

namespace symgrasp::grasp {

// ---------------------------------------------------------------------------------------------
// Gripper (gripper.cpp)

/// \brief A Schunk-like parallel-jaw gripper, modelled as three boxes for collision.
///
/// Grasp frame (the arm's tool centre point, TCP): origin at the grasp centre between the
/// fingers, z = approach direction (palm toward fingertips), y = closing direction, x = y × z.
/// The fingertips reach `tip_depth` past the centre along z; each finger is a box
/// `finger_thickness` (along y) × `finger_width` (along x) × `finger_length` (along z) whose inner
/// face lies at |y| = opening / 2; the palm is a box behind the fingers spanning the full stroke.
struct GripperGeometry {
  double max_aperture = 0.070;      ///< m, largest opening between the finger pads (Schunk, paper §V)
  double finger_length = 0.060;     ///< m, along the approach
  double finger_thickness = 0.010;  ///< m, along the closing direction
  double finger_width = 0.020;      ///< m, along the grasp frame's x
  double tip_depth = 0.010;         ///< m, fingertips past the grasp centre along the approach
  double palm_depth = 0.040;        ///< m, along the approach, behind the fingers
  double palm_width = 0.040;        ///< m, along the grasp frame's x
  /// m, the jaws open to the planned width plus this before closing (capped at max_aperture): a
  /// completion smaller than the object then collides early, the failure the paper saw.
  double opening_margin = 0.010;
};

/// An oriented box: centre and axes from `world_T_box`, half extents along its x, y, z.
struct OrientedBox {
  Pose world_T_box = Pose::Identity();
  Vec3 half_extents = Vec3::Zero();
};

/// The gripper's boxes (two fingers, palm) at `world_T_tcp` with the jaws at `opening` metres,
/// each stretched backwards along the approach by `sweep` metres: the volume swept while the
/// gripper moves from `sweep` before the pose to the pose along its approach (0: the pose alone).
std::array<OrientedBox, 3> gripper_boxes(const GripperGeometry& gripper, const Pose& world_T_tcp, double opening,
                                         double sweep = 0.0);

// ---------------------------------------------------------------------------------------------
// Collision geometry (collision.cpp)

/// A crossing of a line with a mesh: parameter t along the line and the face's unit normal.
struct LineCrossing {
  double t = 0.0;
  Vec3 normal = Vec3::Zero();
};

/// \brief A triangle mesh in the world frame with a bounding-volume hierarchy, for exact
/// oriented-box overlap tests (separating axes, Akenine-Möller 2001) and line crossings.
///
/// Owns a copy of the triangles; queries are const and thread-safe. Degenerate faces are dropped.
class CollisionMesh {
 public:
  /// \param mesh world-frame mesh, copied.
  explicit CollisionMesh(const Mesh& mesh);
  ~CollisionMesh();
  CollisionMesh(CollisionMesh&&) noexcept;
  CollisionMesh& operator=(CollisionMesh&&) noexcept;
  CollisionMesh(const CollisionMesh&) = delete;
  CollisionMesh& operator=(const CollisionMesh&) = delete;

  /// Whether any triangle overlaps the box (surface contact; a box wholly inside a closed mesh is
  /// reported by `contains`, not here).
  bool intersects(const OrientedBox& box) const;
  /// Whether `p` lies inside the closed mesh: the parity of a ray's crossings, voted over three
  /// ray directions so that a ray grazing an edge cannot decide alone.
  bool contains(const Vec3& p) const;
  /// Every crossing of the line origin + t·direction (unit direction) with t in [t_min, t_max],
  /// sorted by t.
  std::vector<LineCrossing> crossings(const Vec3& origin, const Vec3& direction, double t_min,
                                      double t_max) const;
  Box3 bounds() const;
  std::size_t triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What surrounds the object being grasped: the table top and other (clutter) objects.
struct Obstacles {
  bool table = true;         ///< the table top z = table_z as a half-space below
  double table_z = 0.0;      ///< m
  /// m, the gripper's boxes keep at least this above the table top (a finger may not scrape it).
  double table_clearance = 0.002;
  std::vector<const CollisionMesh*> clutter;  ///< not owned; outlive the planner
};

// ---------------------------------------------------------------------------------------------
// Grasps and their checks (grasp_check.cpp)

/// One planned parallel-jaw grasp.
struct Grasp {
  Vec3 centre = Vec3::Zero();           ///< midpoint between the contacts, m
  Vec3 approach = -Vec3::UnitZ();       ///< unit, palm toward fingertips
  Vec3 closing = Vec3::UnitY();         ///< unit, perpendicular to approach
  double width = 0.0;                   ///< m, distance between the contacts
  double opening = 0.0;                 ///< m, jaw opening before closing (width + margin, capped)
  std::array<Vec3, 2> contacts;         ///< on the −closing and +closing sides
  std::array<Vec3, 2> normals;          ///< outward surface normals at the contacts
  double phi = 0.0;                     ///< rad, member of a rotational family: angle about the axis
  double alpha = 0.0;                   ///< m, member of a family: offset along the axis
  int family = -1;                      ///< index of the seed grasp it was swept from (−1: none)
  /// The TCP pose of this grasp (z = approach, y = closing, x = y × z).
  Pose world_T_tcp() const;
};

/// Why a candidate was rejected (or `kOk`); `kCount` counts the verdicts (arrays indexed by them).
enum class Verdict {
  kOk,
  kNoContact,         ///< the closing line leaves the object on one side within the stroke
  kCentreOutside,     ///< the grasp centre is not inside the object's material
  kTooWide,           ///< width over the maximum aperture
  kFriction,          ///< a contact normal outside the friction cone about the closing line
  kPivot,             ///< gravity's lever about the contact axis over CheckOptions::max_moment_arm
  kBlockedStroke,     ///< more material between the contacts and the open jaws
  kCollisionObject,   ///< the swept gripper hits the object itself
  kCollisionTable,
  kCollisionClutter,
  kNoIk,              ///< no arm configuration within the joint limits
  kCount
};
/// "ok", "no_contact", ... (the names in results tables); "unknown" for kCount.
const char* to_string(Verdict v);
/// False (and `v` untouched) for a name that is no verdict.
bool StringToVerdict(const std::string& name, Verdict* v);

/// The contact and approach rules of a grasp: the planner's checks use them on the completion, the
/// simulated execution (ExecutionOptions::contact) on the true object.
struct CheckOptions {
  double friction = 0.5;           ///< Coulomb μ: cone half-angle atan(μ) = 26.6° (docs/CONVENTIONS.md §12)
  double approach_sweep = 0.10;    ///< m, the gripper approaches from this far back along the approach
  /// m, reject grasps whose contact axis passes farther than this (horizontally, across the axis)
  /// from the completed shape's centre of mass: the object would pivot out when lifted (the same
  /// rule as execution's, on the completion). A negative value disables the check.
  double max_moment_arm = 0.015;
};

/// \brief Checks a grasp candidate on `object` and fills its contacts, width and opening.
///
/// The closing line through `candidate.centre` along `candidate.closing` must lie in the object's
/// material at the centre; the contacts are where that material interval ends on each side, the
/// centre is moved to their midpoint; the width must fit the aperture, both contact normals must
/// lie within the friction cone about the closing line, gravity's lever about the contact axis must
/// stay within max_moment_arm (when a centre of mass is given), no other material may lie within the open
/// jaws on that line, and the gripper swept along its approach with the jaws at `opening` must not
/// touch the object, the table or the clutter.
/// \return the verdict; on `ok`, `candidate` holds the contacts, width and opening.
/// \param centre_of_mass of the object (world), for the pivot check; nullptr skips it.
Verdict check_grasp(Grasp& candidate, const CollisionMesh& object, const Obstacles& obstacles,
                    const GripperGeometry& gripper, const CheckOptions& options,
                    const Vec3* centre_of_mass = nullptr);

// ---------------------------------------------------------------------------------------------
// The arm that executes grasps (reach.cpp)

/// The LWA3 at its base pose, with the grasp-to-IK rules: a parallel jaw is symmetric, so a grasp
/// is reachable if its TCP pose or the pose turned 180° about the approach has a solution.
struct ArmReach {
  arm::Lwa3 lwa3;
  Pose world_T_base = default_world_T_arm_base();

  /// The arm-base-frame TCP poses of a grasp (as planned, and turned 180° about the approach).
  std::array<Pose, 2> base_T_tcp(const Grasp& grasp) const;
  /// One arm configuration for the grasp: pose variant (0/1), branch, ψ and joints.
  struct Solution {
    int variant = 0, branch = 0;
    double psi = 0.0;
    arm::Joints q = arm::Joints::Zero();
    double manipulability = 0.0;
  };
  /// The solution at arm angle ψ on (variant, branch), if within the joint limits.
  std::optional<Solution> solve(const Grasp& grasp, int variant, int branch, double psi) const;
  /// Whether any variant and branch has a feasible arm angle on the lattice k·`delta_psi` (rad) the
  /// eq. 4 search moves on (FamilySteps::delta_psi).
  bool reachable(const Grasp& grasp, double delta_psi) const;
  /// Every (variant, branch, interval) with a feasible arm angle.
  struct Feasible {
    int variant = 0, branch = 0;
    arm::AngleInterval interval;
  };
  std::vector<Feasible> feasible(const Grasp& grasp) const;
};

// ---------------------------------------------------------------------------------------------
// Planning (planner.cpp)

/// The symmetry a completion offers for sweeping grasps: none (a superquadric), rotation φ about
/// an axis, or translation α along one (the paper §IV, docs/CONVENTIONS.md §12).
struct GraspFamily {
  enum class Kind { kNone, kRotational, kLinear };
  Kind kind = Kind::kNone;
  Line axis;                       ///< world frame; direction unit
  double alpha_min = 0.0;          ///< m, extent of the completed shape along the axis (from axis.point)
  double alpha_max = 0.0;
};

/// The lattice grasps move on (the paper §IV, eq. 4): a family's members k·δφ about and k·δα along
/// its axis, and the arm angle's k·δψ. One home for the planner's families, the arm's IK filter and
/// the eq. 4 search, which must move on the same lattice.
struct FamilySteps {
  double delta_phi = 5.0 * kPi / 180.0;  ///< rad, family step about a rotational axis. Default 5°.
  double delta_alpha = 0.01;             ///< m, family step along an axis. Default 10 mm.
  double delta_psi = 5.0 * kPi / 180.0;  ///< rad, arm-angle step of the IK filter and the search. Default 5°.
};

/// Parameters of the planner; defaults are the project's (docs/CONVENTIONS.md §12).
struct PlannerOptions {
  GripperGeometry gripper;
  CheckOptions check;
  FamilySteps steps;
  /// Approach sites: area-weighted surface samples kept in the seed slice (one δφ sector of a
  /// rotational shape; the δα slab at mid-extent and the end caps of a linear one; all of a shape
  /// without a family). Samples are drawn in batches until this many lie in the slice (at most
  /// 200 batches of 10 000).
  int sites = 500;
  int closing_directions = 4;         ///< closing directions per approach, over 180°
  /// m, grasp centre below the approach site; the middle of the material under the site along
  /// the approach (the axis of a can, the middle of a cup's wall) is always tried as well.
  std::vector<double> depths{0.005, 0.015, 0.025, 0.035};
  /// Superquadric candidates: offsets of the grasp centre along the up-most shape axis, as
  /// fractions of the half extent (three heights; docs/CONVENTIONS.md §12).
  std::vector<double> superquadric_heights{-0.5, 0.0, 0.5};
  /// Seeds closer than these in centre (m) and direction (rad) count as one grasp.
  double duplicate_distance = 0.004;
  double duplicate_angle = 0.1;
};

/// The planner's result: the valid grasps after collision, aperture and IK filtering, and why the
/// others were rejected.
struct GraspPlan {
  std::vector<Grasp> grasps;
  std::vector<Grasp> seeds;                 ///< valid seed grasps (family representatives)
  std::size_t candidates = 0;               ///< every candidate checked (seeds and family members)
  std::array<std::size_t, std::size_t(Verdict::kCount)> rejected{};  ///< per Verdict (index by int(Verdict))
  double plan_ms = 0.0;
};

/// \brief Plans grasps on one completed object among obstacles, for one arm.
///
/// Owns the completed mesh's collision structure; the obstacles and the arm are not owned and must
/// outlive the planner. Planning is deterministic for a given random stream; const methods are
/// thread-safe.
class GraspPlanner {
 public:
  /// \param completed world-frame completed mesh (closed, outward oriented)
  /// \param arm when not null, grasps without an arm configuration are rejected (`no_ik`)
  GraspPlanner(const Mesh& completed, Obstacles obstacles, PlannerOptions options, const ArmReach* arm);

  /// \brief Candidates approach along inward normals of surface samples of the completed mesh,
  /// closing perpendicular (`closing_directions` over 180°), centres at `depths` below the site.
  /// With a rotational or linear family, sites come from one slice of the shape (one δφ sector, or
  /// the δα slab at mid-extent plus the end caps), and each valid seed is swept by k·δφ about, or
  /// k·δα along, the axis: every member is checked again (collisions, width, IK).
  GraspPlan plan(const GraspFamily& family, RandomStream& rng) const;

  /// \brief Superquadric candidates (docs/CONVENTIONS.md §12): approaches along the shape's principal axes that do
  /// not come up from below the table, closing along each perpendicular axis, centres at
  /// `superquadric_heights` along the up-most axis: tens of candidates, checked on the mesh.
  /// \param world_T_shape the superquadric's frame; \param half_extents its half axes, m.
  GraspPlan plan_superquadric(const Pose& world_T_shape, const Vec3& half_extents) const;

  /// The member of `seed`'s family at rotation φ about / offset α along the family's axis,
  /// checked like any candidate (the IK lattice test too when the planner has an arm and `with_ik`).
  Verdict member(const Grasp& seed, const GraspFamily& family, double phi, double alpha, Grasp& out,
                 bool with_ik = true) const;

  const CollisionMesh& object() const { return object_; }
  const Obstacles& obstacles() const { return obstacles_; }
  const PlannerOptions& options() const { return options_; }
  const ArmReach* arm() const { return arm_; }

 private:
  Verdict check(Grasp& g, bool with_ik = true) const;
  Mesh mesh_;
  Vec3 centre_of_mass_;
  CollisionMesh object_;
  Obstacles obstacles_;
  PlannerOptions options_;
  const ArmReach* arm_;
};

// ---------------------------------------------------------------------------------------------
// The paper's eq. 4 manipulability search (manipulability_search.cpp)

/// Bounds of the search over (φ, α, θ); θ is the signed arm angle ψ (docs/CONVENTIONS.md §3). Its
/// steps are the planner's (PlannerOptions::steps).
struct SearchOptions {
  int max_moves = 500;  ///< safety bound; the search stops earlier when no neighbour improves
};

/// A grasp with its arm configuration and the manipulability the search reached.
struct SearchResult {
  Grasp grasp;
  ArmReach::Solution solution;
  double manipulability_initial = 0.0;
  double manipulability_final = 0.0;
  int moves = 0;        ///< accepted moves
  int evaluations = 0;  ///< neighbours checked
};

/// \brief Paper eq. 4: from a feasible start, moves to the neighbour of highest manipulability
/// √det(J Jᵀ) among all 26 neighbours {−δ, 0, +δ}³ of (φ, α, ψ), re-checking width, collisions and
/// IK at every neighbour (same pose variant and IK branch), until none improves.
/// φ moves only on rotational families, α on rotational and linear ones, ψ always.
/// \param seed the family representative (φ = α = 0); \param start a member of its family
/// (its phi, alpha) with an arm solution.
SearchResult optimize_manipulability(const GraspPlanner& planner, const GraspFamily& family, const Grasp& seed,
                                     const Grasp& start, const ArmReach::Solution& start_solution,
                                     const SearchOptions& options);

/// A random feasible start for the search: a grasp of the plan drawn uniformly, then a
/// (variant, branch, interval) uniformly among its feasible ones and ψ uniformly on the δψ lattice
/// inside it. nullopt when the plan has no grasp.
struct SearchStart {
  Grasp grasp;
  ArmReach::Solution solution;
};
/// \param steps the planner's lattice (its δψ).
std::optional<SearchStart> random_start(const GraspPlan& plan, const ArmReach& arm, const FamilySteps& steps,
                                        RandomStream& rng);

// ---------------------------------------------------------------------------------------------
// Simulated execution on the ground truth (execution.cpp)

/// Calibration noise and success rules of a simulated grasp execution (docs/CONVENTIONS.md §12).
struct ExecutionOptions {
  double sigma_translation = 0.005;                ///< m, per axis
  double sigma_rotation = 2.0 * kPi / 180.0;       ///< rad, about a random axis
  /// The real contacts' rules: μ and the approach as planned; max_moment_arm is gravity's lever
  /// about the contact axis before the object pivots out (m).
  CheckOptions contact;
};

/// Outcome of one simulated execution.
struct Execution {
  bool success = false;
  /// Empty on success, else one of: "contact while approaching the object|table|clutter",
  /// "a finger missed the object", "contacts outside the friction cone",
  /// "the object would pivot out" (gravity's lever over ExecutionOptions::contact.max_moment_arm).
  std::string failure;
  double width = 0.0;        ///< m, between the real contacts (0 if none)
  double moment_arm = 0.0;   ///< m
};

/// The calibration error of one execution: a rotation of N(0, σ_r) about a uniformly random axis
/// through `about` (the grasp centre), then a translation N(0, σ_t) per axis. Applied to the
/// gripper in the true world: the arm's idea of where the object is, off by this.
Pose sample_calibration_error(RandomStream& rng, const ExecutionOptions& options, const Vec3& about);

/// \brief Executes `planned` on the true object (world-frame mesh) with the gripper pose moved by
/// `error`: the jaws open to the planned opening, approach along the approach direction, close on
/// the first material along the closing line, and lift.
/// \param centre_of_mass the true object's, world frame.
Execution execute_grasp(const Grasp& planned, const CollisionMesh& truth, const Vec3& centre_of_mass,
                        const Obstacles& obstacles, const GripperGeometry& gripper,
                        const ExecutionOptions& options, const Pose& error);

/// Two-contact force closure of an executed grasp on the true surface.
struct ForceClosure {
  bool contact = false;  ///< both jaws meet the object on the closing line
  /// The least friction coefficient at which the two contacts are antipodal within their friction
  /// cones: max over the contacts of tan(angle between the inward normal and the line to the other
  /// contact). NaN without contact.
  double mu_needed = std::numeric_limits<double>::quiet_NaN();
  /// The smallest μ of the grid {0.1, 0.2, ..., 1.2} (as GraspNet-1Billion scores grasps) at which
  /// the grasp is in force closure; NaN when none is (or without contact).
  double mu_grid = std::numeric_limits<double>::quiet_NaN();
};

/// \brief Force closure of `planned` executed with `error` on the true mesh: the contacts are where
/// the closing jaws first meet the surface along the closing line (as execute_grasp closes). The
/// approach is not part of this judge.
ForceClosure force_closure(const Grasp& planned, const CollisionMesh& truth, const GripperGeometry& gripper,
                           const Pose& error);

/// The centre of mass of a closed mesh of uniform density (divergence theorem), world frame.
Vec3 centre_of_mass(const Mesh& mesh);

}  // namespace symgrasp::grasp
