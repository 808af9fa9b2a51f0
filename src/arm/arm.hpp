// symgrasp arm: kinematics of the 7-DoF Schunk LWA3 (spherical shoulder, elbow, spherical wrist:
// S-R-S). Forward kinematics, the geometric Jacobian and Yoshikawa's manipulability, the arm angle
// psi that parameterizes the redundancy, closed-form inverse kinematics at a given psi and the
// feasible psi intervals left by the joint limits (Shimizu, Kakuya, Yoon, Kitagaki and Kosuge,
// "Analytical inverse kinematic computation for 7-DOF redundant manipulators with joint limits and
// its application to redundancy resolution", IEEE T-RO 24(5), 2008).
//
// Units: metres and radians. Frames: everything is in the arm's base frame (origin at the shoulder
// centre, where axes 1-3 meet; axes parallel to the world's, see default_world_T_arm_base()), and
// poses are base_T_tcp (docs/CONVENTIONS.md §3, "The arm").
//
// Zero configuration: the arm hangs straight down along base -z, the tool point 0.9045 m below the
// shoulder. Roll joints (q1, q3, q5, q7) turn about the link they sit on, +z of the base at zero;
// pitch joints (q2, q4, q6) turn about base +y at zero (so q2 > 0 swings the arm toward -x).
// Rotations are right-handed: base_R_tcp = Rz(q1) Ry(q2) Rz(q3) Ry(q4) Rz(q5) Ry(q6) Rz(q7) Ry(pi).
//
// TCP frame: z = approach direction (wrist centre -> tool point, from the palm toward the
// fingertips), y = the jaws' closing direction, x = y × z. At zero: z = base -z, y = base +y,
// x = base -x.
//
// Arm angle psi: the elbow's rotation about the shoulder->wrist axis u, right-handed about u,
// measured from the reference elbow that lies in the vertical plane through u, below the
// shoulder->wrist line (elbow down). Where u is vertical (horizontal part below 1e-9) the reference
// is base +x instead. psi lies in [-pi, pi]. The paper's theta, "the angle between the
// wrist-elbow-shoulder plane and the ground", is 90° - |psi| when u is horizontal; we use the
// signed psi in its place.
#pragma once

#include "core/core.hpp"

#include <array>
#include <optional>
#include <vector>

namespace symgrasp::arm {

using symgrasp::kPi;      // core/math.hpp
using symgrasp::radians;  // core/math.hpp

using Joints = Eigen::Matrix<double, 7, 1>;   ///< q1..q7, radians
/// Geometric Jacobian at the tool point, base frame: rows 0-2 linear velocity (m/rad), rows 3-5
/// angular velocity (rad/rad); column i is joint i+1.
using Jacobian = Eigen::Matrix<double, 6, 7>;

/// Link lengths (metres) and symmetric joint limits (radians) of the LWA3 with its gripper.
struct Lwa3Geometry {
  double shoulder_elbow = 0.328;    ///< shoulder centre to elbow axis, m
  double elbow_wrist = 0.2765;      ///< elbow axis to wrist centre, m
  double wrist_flange = 0.200;      ///< wrist centre to tool flange, m
  double flange_tcp = 0.10;         ///< gripper: flange to tool centre point, m
  double roll_limit = radians(270);   ///< |q1|, |q3|, |q5|, |q7| at most this, rad
  double pitch_limit = radians(120);  ///< |q2|, |q4|, |q6| at most this, rad
  /// Wrist centre to tool point, m.
  double wrist_tcp() const { return wrist_flange + flange_tcp; }
};

/// One inverse-kinematics solution: joint values and the global configuration it belongs to.
struct IkSolution {
  Joints q;     ///< radians, within the limits; roll joints in [-pi, pi]
  int branch;   ///< global configuration in [0, 8), see branch_of()
};

/// Closed interval of arm angles, radians: -pi <= lo <= hi <= pi.
struct AngleInterval {
  double lo, hi;
};

/// Number of global configurations (Shimizu 2008): signs of q2, q4 and q6.
inline constexpr int kBranches = 8;

/// \brief Global configuration of `q` (Shimizu 2008, GC = signs of the pitch joints).
///
/// Bit 0: shoulder, set when q2 < 0; bit 1: elbow, set when q4 < 0; bit 2: wrist, set when q6 < 0.
/// At a pitch joint's singular value 0 both choices describe the same pose; 0 gives the clear bit.
int branch_of(const Joints& q);

/// \brief Reference elbow direction for the arm angle: unit vector perpendicular to
/// `shoulder_to_wrist`, in the vertical plane through it, pointing down; base +x (made
/// perpendicular) where `shoulder_to_wrist` is vertical. Base frame, any non-zero length.
Vec3 arm_angle_reference(const Vec3& shoulder_to_wrist);

/// Kinematics of one LWA3 arm (S-R-S, 7 DoF) in its base frame.
class Lwa3 {
 public:
  /// \throws InputError if a length is not positive or a limit not in (0, 2·pi].
  explicit Lwa3(Lwa3Geometry g = {});
  const Lwa3Geometry& geometry() const { return g_; }

  /// Tool point pose base_T_tcp of joint values `q` (radians).
  Pose forward(const Joints& q) const;
  /// Elbow centre (on the elbow axis), base frame, metres.
  Vec3 elbow(const Joints& q) const;
  /// Wrist centre (where axes 5-7 meet), base frame, metres.
  Vec3 wrist(const Joints& q) const;
  /// Shoulder, elbow, wrist and tool point, base frame, metres (for drawing the arm).
  std::array<Vec3, 4> joint_centres(const Joints& q) const;

  /// Geometric Jacobian at the tool point in the base frame, computed from the joint axes
  /// (column i = [axis_i × (tcp − p_i); axis_i]), not by finite differences.
  Jacobian jacobian(const Joints& q) const;
  /// \brief Manipulability sqrt(det(J Jᵀ)) of the tool-point Jacobian (Yoshikawa, "Manipulability
  /// of robotic mechanisms", IJRR 4(2), 1985). Mixed units (linear rows in m); 0 at a singularity.
  double manipulability(const Joints& q) const;
  /// Arm angle psi of `q`, radians in [-pi, pi]; 0 when the elbow is straight (psi undefined).
  double arm_angle(const Joints& q) const;
  /// Every joint within its limit (|q_i| <= limit, closed).
  bool within_limits(const Joints& q) const;
  /// Whether the wrist centre of `base_T_tcp` is within reach: |l1 − l2| <= |SW| <= l1 + l2.
  /// Says nothing about the joint limits (see feasible_arm_angles()).
  bool reachable(const Pose& base_T_tcp) const;

  /// \brief All global configurations that reach `base_T_tcp` at arm angle `psi` within the joint
  /// limits, in increasing branch order. Closed form (Shimizu 2008), no iteration.
  /// \param base_T_tcp tool point pose, base frame.
  /// \param psi arm angle, radians (any value; taken modulo 2·pi).
  /// \return empty when unreachable or every branch violates a limit.
  std::vector<IkSolution> inverse(const Pose& base_T_tcp, double psi) const;
  /// \brief The solution of global configuration `branch` (see branch_of()) at arm angle `psi`.
  /// \return nullopt when unreachable or outside the joint limits.
  /// \throws std::invalid_argument if `branch` is not in [0, 8).
  std::optional<IkSolution> inverse(const Pose& base_T_tcp, double psi, int branch) const;

  /// \brief Arm angles at which `branch` reaches `base_T_tcp` within the joint limits: sorted,
  /// disjoint closed intervals in [-pi, pi] (an interval across ±pi comes as two).
  ///
  /// Analytic, after Shimizu 2008: each pitch joint's cosine is a sinusoid in psi
  /// (cos q2 = −a_z, cos q6 = f·n with a, f the upper-arm and forearm directions and n the
  /// approach), so |q| <= limit is A cos psi + B sin psi <= C, an arc solved with atan2 and acos.
  /// q4 does not depend on psi. Roll joints are wrapped into [-pi, pi], so a roll limit of pi or
  /// more never binds (the LWA3's ±270°); for a smaller roll limit the pitch intervals are
  /// scanned on a 0.5° grid and every change of feasibility refined by bisection to 1e-9 rad
  /// (a feasible or infeasible sliver narrower than the grid, next to a singular psi where a
  /// roll joint's atan2 arguments vanish and its value jumps, can be missed there). With the
  /// symmetric pitch limits all eight branches share the pitch intervals: a branch flip maps
  /// (q_i, q_{i+1}, q_{i+2}) to (q_i + pi, -q_{i+1}, q_{i+2} + pi) with the same elbow.
  /// \throws std::invalid_argument if `branch` is not in [0, 8).
  std::vector<AngleInterval> feasible_arm_angles(const Pose& base_T_tcp, int branch) const;

 private:
  /// Everything of an IK query that depends on neither psi nor the branch: the circle the elbow
  /// moves on as psi turns, base frame.
  struct ElbowCircle {
    bool reachable = false;
    Vec3 wrist;                ///< wrist centre W, m
    Vec3 axis;                 ///< u = W / |W|
    Vec3 ref, ref_perp;        ///< v0 = arm_angle_reference(u), w0 = u × v0
    double cos_shoulder = 1;   ///< cosine of the angle between the upper arm and u
    double sin_shoulder = 0;
    double elbow_bend = 0;     ///< |q4|, rad
    Vec3 approach;             ///< n, the tool's approach direction
    Eigen::Matrix3d tool_rotation;  ///< base_R_tcp · Ry(pi)ᵀ = R of joints 1-7
  };
  ElbowCircle elbow_circle(const Pose& base_T_tcp) const;
  /// Joint values of `branch` at `psi`, roll joints in [-pi, pi]; no limit check. Needs a
  /// reachable circle.
  Joints solve(const ElbowCircle& circle, double psi, int branch) const;
  /// Rotations after each joint (frames[i] = Rz(q1)···R(q_{i+1})) and the joint centres.
  struct Chain {
    std::array<Eigen::Matrix3d, 7> frames;
    Vec3 elbow, wrist, tcp;
  };
  Chain chain(const Joints& q) const;

  Lwa3Geometry g_;
};

}  // namespace symgrasp::arm
