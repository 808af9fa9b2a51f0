// symgrasp completion/extrusion: object completion from extrusions (paper §III-B), completion
// pipeline B:
//  - rotational extrusion (rotational.cpp): axis hypotheses from intersected normal lines, a
//    RANSAC line through them, refinement of the axis by dynamic hill climbing on the paper's
//    eq. 3 (hill_climbing.hpp), the profile curve and the revolved (completed) cloud;
//  - linear extrusion (linear.cpp): the extrusion direction from clustered normals, the
//    cross-section polygon and the extruded (completed) cloud;
//  - the choice between them (choice.cpp).
//
// Units: metres and radians inside; options given in degrees say so (`_deg`); timings in
// milliseconds (`_ms`). Every random draw comes from the caller's RandomStream
// (docs/CONVENTIONS.md §5): the same stream key gives the same result.
//
// References
//  - M. A. Fischler and R. C. Bolles, "Random sample consensus: a paradigm for model fitting with
//    applications to image analysis and automated cartography", CACM 24(6), 1981.
//  - E. Parzen, "On estimation of a probability density function and mode", Annals of
//    Mathematical Statistics 33(3), 1962 (the kernel density the paper cites as [20]).
//  - The paper: "Exploiting Symmetries and Extrusions for Grasping Household Objects", ICRA 2015,
//    §III-B "Object Completion from Extrusions", eq. 3, Fig. 3 and Fig. 6.
#pragma once

#include "completion/extrusion/hill_climbing.hpp"
#include "core/core.hpp"

#include <Eigen/Core>

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace symgrasp::completion {

// =============================================================================================
// Rotational extrusion (rotational.cpp)
// =============================================================================================

/// The refinement objective of `fit_rotational` (RotationalOptions::energy).
enum class RotationalEnergy {
  kGrid,  ///< eq. 3 on the bilinearly (softly) binned (r, h) grid: fast, the default
  kKde,   ///< the exact Parzen kernel density the paper approximates: the slow reference
};
/// "grid", "kde" (the config's `extrusion.energy` values).
std::string RotationalEnergyToString(RotationalEnergy energy);
/// False (and `energy` untouched) for a name that is no objective.
bool StringToRotationalEnergy(const std::string& name, RotationalEnergy* energy);

/// Settings of `fit_rotational`. Lengths in metres, angles in degrees where the name says so.
struct RotationalOptions {
  /// Point pairs drawn to make axis hypotheses (intersections of their normal lines). Default 2000.
  int pairs = 2000;
  /// Pairs whose normals make an angle below this are skipped: their lines are nearly parallel
  /// and their closest points ill-defined (degrees). Default 10.
  double min_pair_angle_deg = 10.0;
  /// ... or above this (nearly anti-parallel normals, e.g. opposite sides of a cylinder, give
  /// nearly parallel lines too) (degrees). Default 170.
  double max_pair_angle_deg = 170.0;
  /// Pairs whose normal lines pass farther apart than this (length of the shortest segment between
  /// them) are skipped (m). Default 0.05.
  double max_segment = 0.05;
  /// RANSAC (Fischler & Bolles 1981) iterations of the line through the hypothesis points.
  /// Default 500.
  int ransac_iterations = 500;
  /// RANSAC inlier distance of a hypothesis point to the line (m). Default 0.005.
  double ransac_threshold = 0.005;
  /// Fewest usable points, hypotheses and RANSAC inliers; below it the fit reports found = false.
  /// Default 20.
  int min_support = 20;
  /// Cells across the r range of the (r, h) density grid of eq. 3 (the paper: 5–30). The cells'
  /// metric size is fixed once, from the INITIAL axis: the observed r range (0 .. 1.1·max r)
  /// divided by this; cells are square, so the h range (widened by 10 %) gets as many as it needs,
  /// between grid_cells and 4·grid_cells. Default 30: two walls closer than two cells share
  /// cells under bilinear binning and eq. 3 rewards pushing them apart (the axis moves off to make
  /// a 3.5 mm mug wall look 5 mm thick at 20 cells, 0.5 mm off at 30), and a 0.5° tilt of a
  /// noiseless half cylinder is only visible at 30 cells and more.
  int grid_cells = 30;
  /// Refinement objective: kGrid = eq. 3 on the bilinearly (softly) binned grid (fast, default);
  /// kKde = the exact Parzen kernel density the paper approximates (slow reference, O(n²) per
  /// evaluation over at most `kde_max_points` points).
  RotationalEnergy energy = RotationalEnergy::kGrid;
  /// Gaussian kernel bandwidth of the "kde" energy in the (r, h) half-plane (m). Default 0.002.
  double kde_bandwidth = 0.002;
  /// The "kde" energy uses every k-th point so that at most this many remain. Default 600.
  int kde_max_points = 600;
  /// The grid energy uses every k-th point so that at most this many remain (time bound; 0 = all).
  /// Default 4000.
  int energy_max_points = 4000;
  /// Refinement box around the initial axis: tilt of the direction about two perpendicular axes
  /// (degrees) and offset of the axis in the plane perpendicular to the initial direction (m).
  /// Defaults 15° and 0.02 m.
  double max_tilt_deg = 15.0;
  double max_offset = 0.02;
  /// Dynamic hill climbing of the axis' 4 degrees of freedom (normalized over the box above).
  /// Defaults: budget 400 evaluations, first steps 0.1 of the box (3° of tilt, 4 mm of offset),
  /// tolerance 1e-3 (0.03°, 40 µm).
  HillClimbingOptions hill_climbing = [] {
    HillClimbingOptions o;
    o.max_evaluations = 400;
    o.initial_step = 0.1;
    o.tolerance = 1e-3;
    return o;
  }();
  /// Height bin of the profile curve (m). Default 0.002.
  double profile_bin = 0.002;
  /// Observed (r, h) points are merged (mean position and normal) per square cell of this size
  /// before revolving (m); 0 revolves every observed point. Default 0.001.
  double revolve_cell = 0.001;
  /// Copies of the profile around the axis in the completed cloud. Default 72 (every 5°).
  int revolve_segments = 72;
  /// Record the best axis after every energy evaluation in RotationalFit::trace (the paper's
  /// Fig. 4 shows the density grid at iterations 1, 10 and 50).
  bool record_trace = false;
  /// The supporting plane (unit normal up), when known: an object standing on it with its axis
  /// within `table_axis_max_deg` of the normal has its outer wall continued straight down from
  /// the lowest observed height to the table at the lowest observed radius (and a through hole's
  /// inner wall with it), and the profile closed along the table; the completed cloud gets the
  /// continued wall and the base. A view from above rarely sees an object's lower part or base,
  /// but the table says where it ends (as the linear extrusion's `table` does). Default: unknown.
  std::optional<Plane> table;
  double table_axis_max_deg = 20.0;
  /// With a known table: refine a second start, the table normal through the point its normal
  /// lines pass closest to (axis_point_for_direction), and keep whichever refined axis explains
  /// the larger share of the normals (rotational_explained within `table_start_tolerance_deg`;
  /// the energies of two refinements do not compare, each grid being fixed from its own start).
  /// The upright axis wins unless the other explains more by `table_start_margin`: a near-sphere
  /// is explained by every axis through its centre, and only the upright one revolves a cap
  /// seen from the side into the whole object. Not run when the refined RANSAC axis is within 1°
  /// of the table normal. Defaults true, 0.05 and 15°.
  bool table_start = true;
  double table_start_margin = 0.05;
  double table_start_tolerance_deg = 15.0;
};

/// Result of `fit_rotational`. (r, h) coordinates: r = distance to `axis`, h = position along
/// `axis.direction` measured from `axis.point` (metres).
struct RotationalFit {
  bool found = false;
  std::string reason;           ///< why not found ("" when found)
  Line axis;                    ///< refined axis; direction oriented to +z (world up) when not horizontal
  Line initial_axis;            ///< start of the chosen refinement: the RANSAC + least-squares axis,
                                ///< or the table-normal start (`start`)
  std::string start = "ransac"; ///< which start the axis was refined from: "ransac" | "table"
  /// The refined RANSAC-start axis when the table start ran (the alternative choose_extrusion
  /// weighs against the linear extrusion).
  std::optional<Line> ransac_axis;
  /// Shares of the normals the two refined axes explain (rotational_explained) when the table
  /// start ran (else NaN).
  double ransac_start_explained = std::numeric_limits<double>::quiet_NaN();
  double table_start_explained = std::numeric_limits<double>::quiet_NaN();
  double energy = 0.0;          ///< minimized objective at `axis` (−E of eq. 3 for "grid")
  double initial_energy = 0.0;  ///< same objective at `initial_axis`
  int evaluations = 0;          ///< objective evaluations of the chosen refinement
  int hypotheses = 0;           ///< normal-line intersection points kept
  int inliers = 0;              ///< of them, RANSAC inliers of the initial axis
  std::vector<Vec2> profile_rh; ///< every observed point as (r, h), input order
  /// Closed (r, h) polygon (last vertex joins the first): outer wall, closed along the axis or
  /// along an inner wall where one was seen (mug, bowl seen from above; hollow roll).
  std::vector<Vec2> profile;
  bool hollow = false;          ///< an inner wall was seen and kept in `profile`
  Cloud completed;              ///< revolved oriented cloud, input (world) frame
  double hypotheses_ms = 0, axis_ms = 0, refine_ms = 0, revolve_ms = 0;
  double total_ms() const { return hypotheses_ms + axis_ms + refine_ms + revolve_ms; }
  /// With RotationalOptions::record_trace: trace[k] is the best axis after k + 1 evaluations.
  std::vector<Line> trace;
};

/// \brief Rotational extrusion of a partial cloud (paper §III-B, Fig. 3; steps 1–5 below, each a
/// function of rotational_steps.hpp).
///
/// 1. Hypotheses: `pairs` random point pairs; each pair's normal lines are intersected (midpoint of
///    their shortest connecting segment); near-parallel pairs and long segments are skipped.
/// 2. Initial axis: RANSAC line through the hypothesis points, then the least-squares (principal
///    component) line of its inliers.
/// 3. Refinement: dynamic hill climbing over the axis' 4 DoF (two tilts of the direction, 2-D
///    offset) within ±max_tilt_deg, ±max_offset, minimizing `rotational_energy` (eq. 3); with a
///    known table also from the table normal (`table_start`), keeping the refined axis that
///    explains more normals (a second start beside the paper's single RANSAC axis).
/// 4. Profile: the observed points in (r, h) are the profile; a closed curve is built from them
///    (`profile`), with a known table continued down to it.
/// 5. Revolve: the points are revolved about the axis into `completed`, normals revolved too
///    (outward, as the input's).
/// \param cloud_with_normals observed points (m) with unit normals facing the sensor (outward).
/// \param options see RotationalOptions.
/// \param rng stream for the pair sampling, RANSAC and the refinement's restarts.
/// \return found = false with a reason for too few points, missing normals, too few hypotheses or
///         inliers.
RotationalFit fit_rotational(const Cloud& cloud_with_normals, const RotationalOptions& options,
                             RandomStream& rng);

/// \brief A fixed (r, h) grid for eq. 3: cells of a fixed metric size, chosen once, so that the
/// grid does not stretch with each candidate axis (a grid re-fitted to each candidate's (r, h) box
/// stretches the sharp profile away). r from 0; h from `h_min`, h measured along the candidate
/// axis from its `point`.
struct EnergyGrid {
  double r_cell = 0.002, h_cell = 0.005;  ///< m
  double h_min = -0.05;                   ///< h of the grid's lower edge (m)
  int r_cells = 20, h_cells = 20;
};

/// The grid `fit_rotational` uses for `points` and its initial `axis`: r in [0, 1.1·max r] in
/// `cells` cells; h over the observed range widened by 10 % in square cells of the same size
/// (between `cells` and 4·`cells` of them).
EnergyGrid make_energy_grid(const std::vector<Vec3>& points, const Line& axis, int cells);

/// \brief The paper's eq. 3 with the sign that makes the TRUE axis the minimum.
///
/// Every point is rotated about `axis` onto a half-plane: r = distance to the axis, h =
/// (p − axis.point)·axis.direction. Each point adds 1/n to the grid's cells by bilinear (soft)
/// binning; with c_i the cell values, E = (1/M)(1/N) Σ_i Σ_{j ∈ 4-neighbours(i)} |c_i − c_j|
/// (M cells, N = 4). Returned: −E.
///
/// Sign: at the true axis every point of a meridian lands on one sharp curve, so neighbouring
/// cells differ most (high contrast, large E); a wrong axis smears the profile (low E). The paper
/// calls E "minimized" but also says the density is maximized; the consistent reading is to
/// maximize E, i.e. minimize −E, which tests/completion/extrusion proves on exact solids of
/// revolution (the true axis beats 0.5° and 1 mm perturbations).
double rotational_energy(const std::vector<Vec3>& points, const Line& axis, const EnergyGrid& grid);

/// \brief The exact kernel-density objective the grid approximates (slow reference): minus the
/// mean Parzen density of the (r, h) points at themselves, with a Gaussian kernel of `bandwidth`
/// (m): −(1/n²) Σ_i Σ_j exp(−|q_i − q_j|² / (2 bandwidth²)). O(n²).
double rotational_kde_energy(const std::vector<Vec3>& points, const Line& axis, double bandwidth);

/// \brief Point of the axis of revolution with a known `direction`: the point, in the plane
/// perpendicular to it, that the cloud's normal lines pass closest to (weighted least squares,
/// reweighted 4 times without lines farther than 3 median distances). nullopt when the normals
/// do not determine it (fewer than 3 normals off the direction, or all in one plane: a flat face).
/// The returned point lies in the plane through the origin perpendicular to `direction` (m).
std::optional<Vec3> axis_point_for_direction(const Cloud& cloud_with_normals, const Vec3& direction);

/// \brief Point counts of the (r, h) grid of eq. 3 for `axis` (bilinear binning, one phase):
/// width = r cells (r grows to the right), height = h cells (h grows upward, row 0 at the top).
Image<float> rotational_density(const std::vector<Vec3>& points, const Line& axis, const EnergyGrid& grid);

// =============================================================================================
// Linear extrusion (linear.cpp)
// =============================================================================================

/// Settings of `fit_linear`. Lengths in metres, angles in degrees where the name says so.
struct LinearOptions {
  /// Random point pairs drawn; a pair whose normals agree votes for their mean direction.
  /// Default 3000.
  int pairs = 3000;
  /// A pair votes when its normals make an angle below this (degrees). Default 5.
  double normal_agreement_deg = 5.0;
  /// Votes are clustered on the sphere with antipodal directions identified: a cluster holds the
  /// votes within this angle of its centre (degrees). Default 10.
  double cluster_angle_deg = 10.0;
  /// A cluster is kept when it holds at least this share of the POINTS (its round's points within
  /// cluster_angle_deg). Default 0.05.
  double min_cluster_share = 0.05;
  /// At most this many clusters (a box gives up to 3 up to sign). Default 6.
  int max_clusters = 6;
  /// A point's normal is "perpendicular to the axis" (a wall point) when it is within this angle
  /// of perpendicular, and "parallel" (a cap point) when within this angle of parallel (degrees).
  /// Default 10.
  double perpendicular_tolerance_deg = 10.0;
  /// Supporting plane (normal up). When given (or `up` is): among the axes that explain the
  /// points equally well (a box: any face normal), the one closest to up is chosen; a near-
  /// horizontal axis gets the profile's v = up (as io::GroundTruth::profile, u = v × axis) and,
  /// with `table`, the profile is extended down to the table (objects rest on it) and a
  /// near-vertical axis' extent down to it.
  std::optional<Plane> table;
  /// Up hint without a table offset (used when `table` is not set).
  std::optional<Vec3> up;
  /// Profile completion: "hull" = convex hull of the projected points (default: the household
  /// objects' cross-sections are convex and a cap or two walls already bound them); "mirror" =
  /// the projected points plus their reflection about the best symmetry line of the 2-D profile
  /// (the line whose reflection lands most points within `mirror_tolerance` of observed ones),
  /// then the hull.
  std::string profile = "hull";
  /// Matching distance of the mirror-line search (m). Default 0.003.
  double mirror_tolerance = 0.003;
  /// Noise trimming: before the hull, points among the extreme `trim_share` of the projections
  /// along any of 36 directions are left out; the extent along the axis uses the same quantiles.
  /// Default 0.0005 (0 keeps all).
  double trim_share = 0.0005;
  /// Douglas–Peucker simplification tolerance of the completed polygon (m). Default 0.001.
  double simplify = 0.001;
  /// Grid spacing of the completed cloud's samples on walls and caps (m). Default 0.003.
  double sample_spacing = 0.003;
  /// Fewest points and votes; below it the fit reports found = false. Default 30.
  int min_support = 30;
};

/// Result of `fit_linear`.
struct LinearFit {
  bool found = false;
  std::string reason;            ///< why not found ("" when found)
  /// Cluster directions (unit, sign: toward the points' normals), by decreasing support; a box
  /// gives up to 3 (opposite faces are one direction up to sign).
  std::vector<Vec3> face_normals;
  std::vector<int> cluster_votes;   ///< votes of each face_normals entry's mode, in its round
  std::vector<int> cluster_points;  ///< points within cluster_angle_deg of each, removed in its round
  int votes = 0;                    ///< pairs that voted in the first round
  Vec3 axis = Vec3::UnitZ();     ///< extrusion direction (unit), perpendicular to the walls' normals
  /// z = axis; the profile polygon lives in its x-y plane (w = z coordinate along the axis).
  Pose world_T_profile = Pose::Identity();
  std::vector<Vec2> polygon;     ///< completed profile, counter-clockwise, profile frame (m)
  double w_min = 0, w_max = 0;   ///< extent along the axis (m), profile frame
  /// Share of the points whose normal is perpendicular to the axis within the tolerance.
  double quality = 0;
  /// Share of the points whose normal is perpendicular OR parallel (caps) to the axis.
  double explained = 0;
  Cloud completed;               ///< the prism's walls and caps sampled, outward normals, world frame
  double analysis_ms = 0;
};

/// \brief Linear extrusion of a partial cloud (paper §III-B last paragraphs, Fig. 6; steps 1–4
/// below, each a function of linear_steps.hpp).
///
/// 1. Votes, in rounds: `pairs` random pairs of the points not yet explained; a pair whose
///    normals agree within normal_agreement_deg votes for their mean direction.
/// 2. Clusters: the round's densest vote (most votes within cluster_angle_deg, antipodes
///    identified; the first 500 votes are the seeds) gives a direction, re-estimated as the mean
///    normal of the remaining points within normal_agreement_deg of it; the points within
///    cluster_angle_deg of it leave, and the next round votes among the rest, until a cluster
///    holds under min_cluster_share of the points (votes grow with the square of a face's share:
///    one vote threshold over all faces would drop small ones).
/// 3. Axis: candidates are the cluster directions and the cross products of non-parallel pairs
///    (a prism whose caps are unseen). A candidate explains a point whose normal is perpendicular
///    (wall) or parallel (cap) to it; among candidates explaining within 0.05 of the best, the one
///    closest to up (if given) or with the most wall points wins. Refined as the smallest
///    eigenvector of Σ_wall n nᵀ + Σ_cap (I − n nᵀ).
/// 4. Profile: points projected along the axis, completed (`profile`), extruded over the
///    observed extent [w_min, w_max], and sampled into `completed` (walls and caps).
/// Deterministic for a given stream (the pair draws are its only random use).
/// \param cloud_with_normals observed points (m) with unit normals facing the sensor.
/// \return found = false with a reason for missing normals, too few points or votes, no cluster,
///         no axis, or a degenerate profile.
/// \throws std::invalid_argument for an unknown `profile` mode.
LinearFit fit_linear(const Cloud& cloud_with_normals, const LinearOptions& options, RandomStream& rng);

// =============================================================================================
// Choice between rotational, linear and no extrusion (choice.cpp)
// =============================================================================================

/// \brief Share of points whose normal lies within `tolerance_deg` of the meridian plane through
/// the axis and the point: 1 for a noiseless surface of revolution about `axis`. Points within
/// 1 mm of the axis count as explained (their meridian plane is undefined). With cap_deg > 0,
/// cap points, whose normal is within `cap_deg` of the axis, are left out of the share (any axis
/// parallel to a flat face explains that face), unless fewer than 20 points (or 5 %) would remain.
double rotational_explained(const Cloud& cloud_with_normals, const Line& axis, double tolerance_deg = 10.0,
                            double cap_deg = 0.0);

/// Settings of `choose_extrusion`.
struct ExtrusionChoiceOptions {
  double min_explained = 0.5;       ///< a kind must explain at least this share of the normals
  double rotational_margin = 0.05;  ///< rotational wins ties within this (a cylinder is also a prism)
  double tolerance_deg = 15.0;      ///< normal tolerance of rotational_explained (normals re-estimated
                                    ///< from 1 mm-noise clouds scatter by about 10°)
};

/// Both analyses of one cloud and the kind whose fit explains the normals best.
struct ExtrusionChoice {
  std::string kind = "none";  ///< "rotational" | "linear" | "none"
  double rotational_score = 0, linear_score = 0;  ///< shares of normals explained (0 when not found)
  RotationalFit rotational;
  LinearFit linear;
  /// The chosen completion (the input points for "none").
  Cloud completed;
};

/// \brief Runs fit_rotational and fit_linear and chooses by the share of normals each explains
/// (the paper leaves the choice open; this rule is ours): rotational when it explains at least `min_explained` and no less
/// than the linear score minus `rotational_margin`; else linear when it explains at least
/// `min_explained`; else none.
ExtrusionChoice choose_extrusion(const Cloud& cloud_with_normals, const RotationalOptions& rotational,
                                 const LinearOptions& linear, const ExtrusionChoiceOptions& options,
                                 RandomStream& rng);

}  // namespace symgrasp::completion
