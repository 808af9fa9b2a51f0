// symgrasp physics: a grasp executed on a physics engine (MuJoCo), the judge the field uses for
// grasps (a lift in simulation, as ACRONYM, VGN and GIGA judge theirs). The scene is built in
// memory from convex pieces; MuJoCo is private to physics.cpp. World frame as everywhere
// (docs/CONVENTIONS.md): metres, z up, the table's top the plane z = 0.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/core.hpp"
#include "grasp/grasp.hpp"
#include "io/io.hpp"

namespace symgrasp::physics {

/// One convex piece of a body: its vertices (m, in the body's frame); it collides as their convex
/// hull. A body is the union of its pieces, so a cup keeps its cavity when its wall is pieces.
struct ConvexPiece {
  std::vector<Vec3> vertices;
};

/// A rigid body of the scene.
struct RigidBody {
  std::vector<ConvexPiece> pieces;        ///< body frame
  Pose world_T_body = Pose::Identity();   ///< where the body starts
  double mass = 0.0;                      ///< kg; the free object's (> 0), ignored for static bodies
};

/// The table (z <= 0, infinite), static clutter and the free object to grasp.
struct PhysicsScene {
  RigidBody object;
  std::vector<RigidBody> obstacles;
};

/// \brief Every solver, contact and trial parameter, in one place, fixed from physical values and
/// the known-answer tests of tests/physics (never from Table II's outcome).
///
/// Solver: MuJoCo's elliptic friction cones with impratio 10 (pyramidal cones and low impratio let
/// a squeezed object creep), multi-contact convex collision (multiccd: one contact point per pair
/// jumps around on a flat pad and fakes slip), stiff contacts (solref 4 ms time constant, solimp
/// 0.95-0.99 over 1 mm): with MuJoCo's defaults light fingers pushed at 40 N sink centimetres into
/// the object and squeeze it out at any friction. Finger slides carry 0.5 kg of armature for the
/// same reason. With these the friction threshold of a lift matches Coulomb's (tests/physics).
struct PhysicsOptions {
  double timestep = 0.002;           ///< s. Default 0.002 (2 ms).
  double impratio = 10.0;            ///< frictional-to-normal constraint impedance ratio. Default 10.
  double solref_timeconst = 0.004;   ///< s, contact stiffness (solref[0]) on every geom. Default 0.004.
  double solref_dampratio = 1.0;     ///< contact damping ratio (solref[1]). Default 1.
  double solimp_d0 = 0.95, solimp_dwidth = 0.99, solimp_width = 0.001;  ///< contact impedance. Defaults 0.95, 0.99, 0.001 m.
  /// Sliding friction coefficient of every contact (object, table, pads, clutter); MuJoCo takes the
  /// larger of two touching geoms'. Default 0.5 (household objects on a rubber pad, a wooden table).
  double friction = 0.5;
  /// Torsional friction of the pads (m: the torque about the contact normal is at most this × the
  /// normal force). For a soft finger pressing a patch of radius a with uniform pressure it is
  /// (2/3) μ a; a = 6 mm with μ = 0.5 gives 0.002. Default 0.002. Each pad is a 5 mm sphere standing
  /// 1 mm proud of its finger's inner face at the grasp centre's height, so a squeezed face is
  /// touched at one point with this torsional friction (condim 4); two pads hold 2 × this × the
  /// finger force about the contact axis (0.16 N·m).
  double torsional_friction = 0.002;
  double finger_force = 40.0;        ///< N, force limit of each finger's position actuator. Default 40.
  double finger_armature = 0.5;      ///< kg, on each finger slide. Default 0.5.
  /// N·s/m on each finger slide: the closing speed is at most finger_force / this (0.1 m/s).
  double finger_damping = 400.0;
  double finger_mass = 0.05;         ///< kg per finger. Default 0.05.
  double hand_mass = 0.5;            ///< kg, palm. Default 0.5.
  /// N/m, N·s/m and N of the hand's three position-controlled slides (x, y, z of the world): the
  /// hand follows the path within about hand_mass·g / stiffness (1 mm) and pushes at most
  /// hand_force_limit, so a hand driven into the table stops there. Defaults 5000, 100, 100.
  double hand_stiffness = 5000.0, hand_damping = 100.0, hand_force_limit = 100.0;
  double object_density = 600.0;     ///< kg/m³ where a body's mass is not given. Default 600 (0.6 g/cm³).
  /// MuJoCo's nconmax and njmax for the hand and a one-piece object; each further piece adds 4
  /// contacts and 16 constraint rows (a roll's 24 wedges all stand on the table). A full buffer
  /// fails the trial. mjData grows with njmax's square (2000 rows cost about 0.2 s a trial).
  /// Defaults 150 and 600.
  int max_contacts = 150;
  int max_constraints = 600;

  // The trial (durations in s of simulated time, speeds in m/s).
  double settle_time = 0.2;          ///< the object settles on the table first. Default 0.2.
  double pregrasp_distance = 0.10;   ///< m back along the approach where the hand starts. Default 0.10.
  double approach_speed = 0.2;       ///< m/s. Default 0.2 (0.5 s for 10 cm).
  double close_timeout = 1.0;        ///< s, the closing ends at this if the fingers never stall.
  double stall_speed = 0.005;        ///< m/s: both fingers slower than this ...
  double stall_time = 0.1;           ///< ... for this long end the closing. Default 0.1 s.
  double lift_height = 0.10;         ///< m. Default 0.10.
  double lift_speed = 0.2;           ///< m/s. Default 0.2.
  /// m/s², the lift speeds up and slows down at this (a trapezoidal profile): the jaws must hold
  /// m (g + a). Default 1.
  double lift_acceleration = 1.0;
  double hold_time = 1.0;            ///< s. Default 1.
  double success_rise = 0.08;        ///< m the object must have risen at the end. Default 0.08.
  /// m and degrees: an object moved or tilted more than this before the fingers close was
  /// "pushed or knocked over while approaching". Defaults 0.01, 20.
  double approach_displacement_max = 0.01, approach_tilt_max_deg = 20.0;
};

/// What happened in one simulated grasp.
struct TrialOutcome {
  bool success = false;
  /// Empty on success, else one of: "the hand hit the table", "the hand hit clutter", "pushed or
  /// knocked over while approaching", "a finger missed the object", "slipped while lifting",
  /// "dropped while holding", or "simulation: ..." (a MuJoCo error or warning: the trial is void).
  std::string failure;
  double rise = 0.0;                   ///< m, the object's rise at the end
  double approach_displacement = 0.0;  ///< m, how far the object moved before the fingers closed
  double tilt_deg = 0.0;               ///< the object's tilt at the end
  double closed_width = 0.0;           ///< m between the finger pads when the closing ended
  double simulated_s = 0.0;            ///< simulated time
  double wall_ms = 0.0;                ///< compile + simulation
  /// The scene after each stage (settled, approached, closed, lifted, held): the object's pose
  /// (its body frame, as PhysicsScene::object.world_T_body), the TCP's pose and the distance
  /// between the fingers' inner faces.
  struct Frame {
    Pose world_T_object = Pose::Identity();
    Pose world_T_tcp = Pose::Identity();
    double opening = 0.0;
  };
  std::vector<Frame> frames;
};

/// \brief The exact convex decomposition of a solid of revolution: the (r, z) profile (closed
/// polygon, r >= 0, inner walls allowed) cut into slabs at its vertices' heights; within a slab the
/// region is intervals [r_in(z), r_out(z)] with straight ends. Intervals on the axis form runs of
/// consecutive slabs whose outer radius is concave in z, each run one convex piece (the hull of its
/// `segments`-gon rings: a spheroid is one piece); an interval off the axis is `segments` annular
/// wedges, each the hull of its 8 corners, exactly a faceted mesh's wall between two meridians.
/// The cavity of a cup or the hole of a roll lies outside every piece. Slabs thinner than 0.3 mm
/// are dropped (the engine cannot hull such slivers).
/// \param profile (r, z) polygon, metres, either orientation.
/// \param segments meridians, >= 3 (the procedural mesh's).
/// \return pieces in the profile's frame (axis z).
std::vector<ConvexPiece> revolved_pieces(const std::vector<Vec2>& profile, int segments);

/// Volume (m³) of a piece's convex hull (the hull MuJoCo builds, `hull_faces`).
double convex_volume(const ConvexPiece& piece);

/// \brief The faces of each piece's convex hull as MuJoCo builds it (its collision geometry):
/// triangles (m, the pieces' frame), outward by the hull's centroid.
std::vector<std::vector<std::array<Vec3, 3>>> hull_faces(const std::vector<ConvexPiece>& pieces);

/// How well a set of pieces stands for a mesh (the quality test physics_model applies).
struct ModelQuality {
  double union_volume = 0.0;   ///< m³, Monte Carlo over the pieces' bounding box
  double mesh_volume = 0.0;    ///< m³ enclosed by the mesh
  double volume_error = 0.0;   ///< union / mesh − 1
  double boundary_p95 = 0.0;   ///< m, 95th percentile of the distance of outer-boundary samples to the mesh
  std::vector<Vec3> probes;    ///< points inside the object's cavities or holes (empty: none known)
  bool probes_outside = true;  ///< every probe lies outside every piece
  bool passes = false;         ///< |volume_error| <= 3 %, boundary_p95 <= 2 mm, probes outside
};

/// \brief The quality test of a physics model against its object's mesh: the pieces' union
/// volume (`samples` uniform points in their bounding box), the distance to the mesh of 20 000
/// samples of the union's outer boundary (hull faces not inside another piece), and, for a
/// procedural solid of revolution with inner walls, a probe on the axis in every cavity or hole
/// (heights where the profile does not reach the axis), which must lie outside all pieces.
/// \param pieces object frame. \param mesh the object's mesh, same frame.
/// \param spec the object (for its procedural profile). \param rng the samples' stream.
ModelQuality model_quality(const std::vector<ConvexPiece>& pieces, const Mesh& mesh, const io::ObjectSpec& spec,
                           RandomStream& rng, std::size_t samples = 50000);

/// An object as the physics engine sees it, or why it cannot be simulated.
struct PhysicsModel {
  std::vector<ConvexPiece> pieces;  ///< object frame; empty when `reason` is set
  double volume = 0.0;              ///< m³ of the pieces (disjoint: their sum)
  std::string reason;               ///< "" when simulated; else why not ("no physics model: ...")
  ModelQuality quality;             ///< the pieces against the mesh (model_quality)
};

/// \brief The physics model of an object. Procedural solids get their exact decomposition (a solid
/// of revolution `revolved_pieces` with 24 meridians, within 1.1 % of the volume of a thin wall; a
/// convex prism itself); any other mesh (a scan) its convex hull. Every model must pass
/// `model_quality` (union volume within 3 % of the mesh's, outer boundary within 2 mm at the 95th
/// percentile, cavities open; a fixed stream keyed by the object's name); a mug's or a bowl's hull
/// fills the cavity and is refused ("no physics model: ...", with the measures), as is a mesh of
/// more than 200 000 vertices (its hull and test would take minutes).
/// \param spec the object (its procedural shape, where it has one).
/// \param mesh the object's mesh in its object frame (as loaded, normalized).
PhysicsModel physics_model(const io::ObjectSpec& spec, const Mesh& mesh);

/// \brief Simulates one grasp: the object settles on the table; the hand (GripperGeometry: palm
/// and two force-limited fingers, each with a spherical pad) starts `pregrasp_distance` back along the approach with the jaws
/// at `opening`, moves to `world_T_tcp` at approach_speed, closes until both fingers stall, lifts
/// by lift_height at lift_speed and holds for hold_time. Success: the object rose at least
/// success_rise and both fingers touch it at the end. Deterministic: the same inputs give the same
/// trajectory bit for bit; each call builds its own model and data (thread-safe).
/// \param scene the object (free) and static clutter; the table is z <= 0.
/// \param gripper the planner's gripper.
/// \param world_T_tcp the grasp pose as executed (calibration error already applied): z the
///        approach, y the closing direction (grasp::Grasp::world_T_tcp).
/// \param opening m between the pads before closing, within (0, gripper.max_aperture].
/// \param options solver and trial parameters.
/// \throws std::invalid_argument for an object without pieces or mass, a piece with fewer than 4
///         vertices, non-finite input or an opening out of range.
TrialOutcome simulate_grasp(const PhysicsScene& scene, const grasp::GripperGeometry& gripper, const Pose& world_T_tcp,
                            double opening, const PhysicsOptions& options = {});

/// \brief The MJCF text of the scene with the hand at `world_T_tcp` backed off by the pre-grasp
/// distance (what simulate_grasp loads; for inspection with MuJoCo's viewer). Element names are
/// generated (piece_K, obstacle_J_K), never taken from user strings.
std::string scene_mjcf(const PhysicsScene& scene, const grasp::GripperGeometry& gripper, const Pose& world_T_tcp,
                       double opening, const PhysicsOptions& options = {});

}  // namespace symgrasp::physics
