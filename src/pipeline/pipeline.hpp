// symgrasp pipeline: the one path from a sensor's output to a completed shape, between the
// algorithms (perception, completion/*) and the app. `observe` turns a depth frame or a cloud into
// `View`s with their table; `complete` runs one registered method on a View with one set of
// defaults (`CompletionSpec`), and judges the result from what a user has (the cloud, the table
// and the completion, never the truth). `bench complete`, every experiment and any binding call
// these functions, so the same View gives the same completion through any entry point.
//
// Units: metres, radians and milliseconds (timings). Frames: a View's frame (the world frame of a
// simulated scene, the camera frame of a real capture); the table plane is in that frame with its
// unit normal pointing toward the viewpoint. Ownership: every result is a value.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "completion/extrusion/extrusion.hpp"
#include "completion/superquadric/superquadric.hpp"
#include "completion/surface/surface.hpp"
#include "completion/symmetry/symmetry.hpp"
#include "core/core.hpp"
#include "grasp/grasp.hpp"
#include "io/io.hpp"
#include "perception/perception.hpp"
#include "results/results.hpp"

namespace symgrasp::pipeline {

// ---------------------------------------------------------------------------------------------
// Methods, kinds and statuses.

/// A completion method of the registry (`methods()`).
enum class Method {
  kSuperquadric,          ///< "superquadric": a superquadric fitted to the observed cloud (paper §III-A, "plain")
  kSuperquadricSymmetry,  ///< "superquadric+symmetry": mirrored (Bohg et al. 2011), then the fit
  kExtrusion,             ///< "extrusion": rotational or linear extrusion (paper §III-B)
  kVisibleOnly,           ///< "visible-only": the observed points alone (the reference)
  kCount
};
std::string MethodToString(Method method);
/// False (and `method` untouched) for a name that is no method.
bool StringToMethod(const std::string& name, Method* method);
/// The registry: each method with its name and a one-line description, in a fixed order.
struct MethodInfo {
  Method method;
  std::string name, description;
};
const std::vector<MethodInfo>& methods();
/// "superquadric, superquadric+symmetry, extrusion, visible-only" for messages.
std::string method_names();

/// What a completion is.
enum class Kind {
  kNone,                  ///< "none": nothing completed (status failed)
  kSuperquadric,          ///< "superquadric"
  kSuperquadricMirrored,  ///< "superquadric+mirror": fitted to the observed ∪ mirrored cloud
  kRotational,            ///< "rotational"
  kLinear,                ///< "linear"
  kVisible,               ///< "visible": the observed cloud
  kCount
};
std::string KindToString(Kind kind);
bool StringToKind(const std::string& name, Kind* kind);

/// The verdict on a completion (`judge`).
enum class Status {
  kOk,       ///< "ok": a completion that no rule flags
  kSuspect,  ///< "suspect": a completion, flagged by a rule (the reason says which)
  kFailed,   ///< "failed": the method could not complete the cloud
  kCount
};
std::string StatusToString(Status status);
bool StringToStatus(const std::string& name, Status* status);

/// Mesh of an extrusion completion.
enum class ExtrusionMesh {
  kLathe,    ///< "lathe": the profile revolved (or the linear profile's prism): exact, instant
  kPoisson,  ///< "poisson": CGAL Poisson reconstruction of the completed cloud (the paper's)
  kNone,     ///< "none": the completed cloud alone
  kCount
};
std::string ExtrusionMeshToString(ExtrusionMesh mesh);
bool StringToExtrusionMesh(const std::string& name, ExtrusionMesh* mesh);

// ---------------------------------------------------------------------------------------------
// Options: the one home of the completion defaults.

/// \brief Rules of `judge`. A completion is suspect when — and only when — one of them fires.
struct VerdictOptions {
  /// A known table: the completion extends more than this below it (m). Default 0.005.
  double below_table = 0.005;
  /// The completion's largest size exceeds this times the observed cloud's largest extent (both
  /// along their own principal axes). Default 2.
  double oversize_factor = 2.0;
  /// A superquadric half-axis within this relative distance of its bound counts as at the bound
  /// (Ceres stops on the bound up to rounding). Default 1e-3.
  double bound_tolerance = 1e-3;
  /// More than this share of the completion's surface lies where the sensor saw through
  /// (free_space_violation). Default 0.20, chosen on the tuning half of benchmarks/captures-sim
  /// (completions within 5 mm accuracy: at most 0.169; beyond 15 mm: at least 0.246).
  double free_space_max = 0.20;
};

/// \brief Everything `complete` needs besides the View and the table; defaults are the project's.
///
/// A config's sections `symmetry`, `superquadric` and `extrusion` fill it (`read_completion_spec`,
/// keys in docs/CONFIG.md); `bench complete`, every experiment and the bindings use the same
/// defaults. Table-dependent options (superquadric.rest_on_table, the extrusions' table) apply only
/// when `complete` is given a table.
struct CompletionSpec {
  Method method = Method::kSuperquadricSymmetry;
  completion::SymmetryOptions symmetry;
  /// size_max is set per View: size_max_factor × the observed cloud's largest extent; table and up
  /// come from the View. rest_on_table and table_contact default to true here (an object stands
  /// on its table), applied only with a known table.
  completion::SuperquadricOptions superquadric = [] {
    completion::SuperquadricOptions o;
    o.rest_on_table = true;
    o.table_contact = true;
    return o;
  }();
  /// Upper bound of each half-axis as a multiple of the observed cloud's largest extent (axis-
  /// aligned box). Default 1.5.
  double size_max_factor = 1.5;
  completion::RotationalOptions rotational;
  completion::LinearOptions linear;
  completion::ExtrusionChoiceOptions choice;
  ExtrusionMesh extrusion_mesh = ExtrusionMesh::kLathe;
  int lathe_segments = 72;              ///< facets around a lathe mesh's axis. Default 72.
  completion::PoissonOptions poisson;   ///< with extrusion_mesh = poisson
  std::size_t poisson_max_points = 20000;  ///< Poisson meshes the cloud thinned to this (0: all)
  /// mesh_superquadric's resolution (subdivisions per box edge: 2 × 32² triangles on each of the
  /// six box faces, 12 288 in all). Default 32: 64 gave the same accuracy and completeness to
  /// 0.03 mm on both halves of the generalization configs at four times the meshing time.
  int superquadric_mesh_resolution = 32;
  std::size_t superquadric_samples = 5000;  ///< points of a superquadric's completed cloud
  VerdictOptions verdict;
  /// Seed of the completion's random stream (with the View's digest: `completion_stream`).
  std::uint64_t seed = 1;
};

/// \brief Reads a CompletionSpec from a config's `symmetry`, `superquadric` and `extrusion`
/// sections (every key documented as it is read; range errors name file, line and key).
/// `method` is not read here: each entry point chooses it.
CompletionSpec read_completion_spec(const io::ConfigSection& config, const CompletionSpec& defaults = {});

// ---------------------------------------------------------------------------------------------
// Observation: sensor output -> Views.

/// \brief A View of a cloud from a file or another program (no image).
///
/// \param cloud the object's points (m) in the cloud's frame; normals kept when given (unit).
/// \param viewpoint sensor position in that frame (m).
/// \param table the supporting plane when known (unit normal toward the viewpoint); without it the
///        View's table is the plane normal to `up` through the lowest point, a guess that
///        `complete` never uses as a constraint.
/// \param up the table normal when no table is given (ignored with a table).
/// \param normal_neighbours k of the normal estimation for a cloud without normals; default
///        perception::kNeighboursFromCloud (chosen from the cloud's spacing and noise).
/// \throws InputError for an empty cloud, a zero or non-finite `up`, a viewpoint at the centroid,
///         or a table whose normal points away from the viewpoint.
View observe_cloud(const Cloud& cloud, const Vec3& viewpoint, const std::optional<Plane>& table,
                   const Vec3& up = Vec3::UnitZ(), int normal_neighbours = perception::kNeighboursFromCloud);

/// \brief The objects of a depth frame: the table and one View per cluster above it (perception's
/// `perceive`), in perceive's order. The table is the perceived plane for every View.
/// \throws std::runtime_error when no table is found; std::invalid_argument for bad sizes.
perception::Perception observe_frame(const Image<float>& depth, const Intrinsics& K, const Pose& world_T_camera,
                                     const perception::PerceptionOptions& options);

/// \brief Checks a table plane given by a user: finite, non-zero normal (normalized here, offset
/// with it), facing the viewpoint (n·viewpoint + d > 0). `what` names the option in errors.
/// \throws InputError naming `what` otherwise.
Plane checked_table(const Eigen::Vector4d& abcd, const Vec3& viewpoint, const std::string& what);

// ---------------------------------------------------------------------------------------------
// Completion.

/// Times of the steps (ms, steady clock); 0 for steps a method does not run.
struct CompletionTimes {
  double symmetry_ms = 0, fit_ms = 0, analysis_ms = 0, mesh_ms = 0, total_ms = 0;
};

/// \brief The outcome of `complete`.
struct Completion {
  Method method = Method::kSuperquadricSymmetry;
  Kind kind = Kind::kNone;
  Status status = Status::kFailed;
  std::string reason;        ///< why failed or suspect ("" when ok); several rules joined by "; "
  bool table_known = false;  ///< a table was given: the table constraints were applied
  Plane table;               ///< the table used (or the View's guess when not known)
  Mesh mesh;                 ///< world frame (the View's); empty for visible-only and failures
  Cloud completed;           ///< completed points with outward normals (the observed for visible-only)
  /// The grasp family of the shape (rotational: axis and extent along it; linear: extrusion
  /// direction and extent; none for superquadrics and the rest).
  grasp::GraspFamily family;
  bool hollow = false;       ///< a rotational profile with an inner wall
  std::size_t observed_points = 0;
  double observed_extent = 0;  ///< the observed cloud's largest principal extent (m)
  double completed_extent = 0; ///< the completion's largest principal extent (m)
  double below_table = 0;      ///< how far the completion reaches below a known table (m, >= 0)
  double free_space = 0;       ///< free_space_violation of the completion (share, 0..1)
  std::optional<completion::SymmetryResult> symmetry;
  std::optional<completion::SuperquadricFit> superquadric;
  std::optional<completion::ExtrusionChoice> extrusion;
  CompletionTimes times;
  /// FNV-1a 64 of the mesh's and completed cloud's bytes, hex: equal completions, equal digests.
  std::string digest;
  bool ok() const { return status == Status::kOk; }
  bool completed_shape() const { return status != Status::kFailed; }
};

/// \brief The random stream of a View's completion: keyed by `seed` and the digest of the View's
/// cloud and table (`view_digest`), never by the caller, so any entry point draws the same numbers.
RandomStream completion_stream(const View& view, std::uint64_t seed);
/// FNV-1a 64 of a View's points, normals and table, hex.
std::string view_digest(const View& view);

/// \brief Completes one View with `spec.method`.
///
/// superquadric(+symmetry): [find_symmetry,] fit_superquadric with size_max = size_max_factor ×
/// the observed box's largest extent, up = the View's up, resting on (and touching) a known table;
/// mesh_superquadric and sample_superquadric. extrusion: choose_extrusion with the table (when
/// known) for the rotational and linear fits; the lathe mesh (or Poisson, or none). visible-only:
/// the observed cloud. Whatever the cloud makes a method fail (too few points, no extrusion
/// explains the normals, a profile the lathe cannot revolve) is status failed with its reason;
/// a completion is then judged (`judge`).
/// \param view the object's View (cloud with unit normals; `view.table` for the up direction).
/// \param table the supporting plane when known (normal toward the viewpoint), else nullopt.
/// Never throws for anything the View holds: every error becomes status failed with its reason.
Completion complete(const View& view, const std::optional<Plane>& table, const CompletionSpec& spec);

/// \brief The verdict rules, from what a user has: the observed cloud, the table when known and
/// the completion. Sets status (ok or suspect; failed stays failed), reason, below_table,
/// observed_extent and completed_extent. Suspect when — and only when — a superquadric half-axis
/// reaches its bound (size_min or size_max within bound_tolerance), the completion extends more
/// than `below_table` below a known table, its largest size exceeds oversize_factor × the
/// observed extent, or more than free_space_max of its surface lies where the sensor saw through
/// (`completion.free_space`, set by `complete` before judging).
void judge(Completion& completion, const Cloud& observed, const completion::SuperquadricOptions& bounds,
           const VerdictOptions& options);

/// \brief Share of a completion's surface that the sensor saw through (free-space consistency,
/// from the View alone): completed points (at most 4000, evenly strided) are projected into the
/// View's image (a virtual one splatted from its cloud when it has none); a point is a violation
/// when it lies more than `depth_tolerance` in front of the measured depth of an object pixel
/// (within `mask_margin_px` of the mask), or, outside the mask, when the sensor measured something
/// farther behind it (a real image) or the known table lies behind it along its ray (a View without
/// an image, whose background the segmenter removed). Points within `table_band` of a known table
/// are not judged outside the mask (segmenters cut the lowest centimetre away). Points outside the
/// image are not counted. Returns 0 for no counted point.
double free_space_violation(const Completion& completion, const View& view, double depth_tolerance = 0.01,
                            int mask_margin_px = 3, double table_band = 0.015);

/// \brief The size of a shape standing on a table: the sorted extents (largest first) of the
/// minimum-area rectangle around its footprint on the table (rotating calipers over the convex
/// hull of the points projected on the plane) and its height along the table normal, m. The same
/// measure for a completion and for a true mesh. Zero for no points.
Vec3 footprint_size(const std::vector<Vec3>& points, const Plane& table);

/// Largest extent of points along their own principal axes (m); 0 for fewer than 2 points.
double principal_extent(const std::vector<Vec3>& points);

/// parameters.json of a completion: method, kind, status, reason, table, verdict values, the
/// method's parameters (symmetry plane, superquadric, axis and profile), timings, digest.
results::Json completion_json(const Completion& completion);

}  // namespace symgrasp::pipeline
