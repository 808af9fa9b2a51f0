// symgrasp completion/extrusion, module-internal: the steps of `fit_rotational` (paper §III-B,
// Fig. 3), declared for the module's tests. Callers use extrusion.hpp.
//
//  1. hypotheses: intersected normal lines of random point pairs (`axis_hypotheses`);
//  2. initial axis: a RANSAC line through them and its least-squares refit (`initial_axis`);
//  3. refinement: dynamic hill climbing on eq. 3 (`refine_by_hill_climbing`), with a known table
//     also from the table normal, the arbiter counting explained normals (`refine_from_starts`);
//  4. profile curve: per height bin the outer and inner wall radii, continued down to a known
//     table, closed into a polygon (`profile_curve`);
//  5. revolve: the observed (r, h) samples turned about the axis (`merged_cells`, `revolve`).
//
// Units: metres and radians; (r, h) as in RotationalFit.
#pragma once

#include "completion/extrusion/extrusion.hpp"

#include <optional>
#include <utility>
#include <vector>

namespace symgrasp::completion::detail {

// ---- 1. Hypotheses -----------------------------------------------------------------------------

/// \brief Where the normal lines p1 + t·n1 and p2 + s·n2 (unit normals) meet: the midpoint of
/// their shortest connecting segment. nullopt for near-parallel lines (n1·n2 above `cos_min` or
/// below `cos_max`), for closest points farther than `reach` (m) along either line, or for a
/// segment longer than `max_segment` (m).
std::optional<Vec3> normal_line_intersection(const Vec3& p1, const Vec3& n1, const Vec3& p2, const Vec3& n2,
                                             double cos_min, double cos_max, double reach, double max_segment);

/// \brief Step 1 (§III-B): up to `pairs` axis hypotheses, the normal-line intersections of random
/// point pairs (at most 4·pairs draws of two indices; a point paired with itself is skipped). The
/// reach is the cloud's bounding-box diagonal (at least 1 mm). Expects normals.
std::vector<Vec3> axis_hypotheses(const Cloud& cloud_with_normals, const RotationalOptions& options,
                                  RandomStream& rng);

// ---- 2. Initial axis ---------------------------------------------------------------------------

/// `d` normalized and oriented to +z; a horizontal one to +x, then +y (within 1e-12).
Vec3 oriented(Vec3 d);

/// Least-squares (principal component) line of `pts`: through their mean, along the covariance's
/// largest eigenvector, oriented (`oriented`).
Line pca_line(const std::vector<Vec3>& pts);

/// The points of `points` within `threshold` (m) of `line` (unit direction), in input order.
std::vector<Vec3> line_inliers(const std::vector<Vec3>& points, const Line& line, double threshold);

/// \brief RANSAC line (Fischler & Bolles 1981) through `points`: of `iterations` lines through two
/// random points at least 2·threshold apart, the one with the most points within `threshold` (the
/// first on ties), through its first point. When every draw is too short (the points form one
/// blob: a sphere's hypotheses) the principal direction through points[0].
Line ransac_line(const std::vector<Vec3>& points, int iterations, double threshold, RandomStream& rng);

/// Step 2's outcome: the initial axis, or too few inliers.
struct InitialAxis {
  bool found = false;
  Line axis;                  ///< least-squares line, point at the foot of the centroid
  std::size_t inliers = 0;    ///< RANSAC inliers `axis` was fitted to (of the RANSAC line when not found)
};

/// \brief Step 2 (§III-B): the RANSAC line through the hypotheses (`ransac_iterations`,
/// `ransac_threshold`), then the least-squares line of its inliers, refitted once more to that
/// line's own inliers when they are at least `min_support`; not found when the RANSAC line has
/// fewer than `min_support` inliers. The axis point is moved to the foot of `centroid`.
InitialAxis initial_axis(const std::vector<Vec3>& hypotheses, const RotationalOptions& options,
                         std::size_t min_support, const Vec3& centroid, RandomStream& rng);

// ---- 3. Refinement -----------------------------------------------------------------------------

/// One refinement's outcome.
struct RefinedAxis {
  Line start, axis;
  double start_energy = 0, energy = 0;  ///< the objective at `start` and at `axis`
  int evaluations = 0;
  std::vector<Line> trace;  ///< best axis after every evaluation (with record_trace)
};

/// \brief Step 3 (§III-B) from one start: dynamic hill climbing over the axis' 4 DoF (tilts of
/// the direction about two perpendicular axes within ±max_tilt_deg, offset within ±max_offset)
/// minimizing eq. 3's −E on a grid fixed from `start` (make_energy_grid) or the "kde" energy.
/// Never worse than `start`; hill_climbing.max_evaluations = 0 keeps it.
RefinedAxis refine_by_hill_climbing(const std::vector<Vec3>& energy_points, const Line& start,
                                    const RotationalOptions& options, RandomStream& rng);

/// The second start with a known table: its normal `up` (unit) through the point the normal lines
/// pass closest to (axis_point_for_direction), at the foot of `centroid`; nullopt when the normals
/// do not determine that point.
std::optional<Line> table_normal_start(const Cloud& cloud_with_normals, const Vec3& up, const Vec3& centroid);

/// The arbiter's shares and verdict.
struct StartVerdict {
  double ransac_explained = 0, table_explained = 0;  ///< rotational_explained of each refined axis
  bool table_wins = false;
};

/// \brief The arbiter between the refined RANSAC and table starts: the shares of normals each
/// explains (rotational_explained within table_start_tolerance_deg, cap points within 30° left
/// out); the table start wins unless the RANSAC start explains more by table_start_margin.
StartVerdict arbitrate_starts(const Cloud& cloud_with_normals, const Line& ransac_axis, const Line& table_axis,
                              const RotationalOptions& options);

/// \brief Step 3 (§III-B) with every start: the refinement of `initial`, and with a known table
/// (`table_start`) of the table-normal start unless the refined axis is upright within 1°, the
/// arbiter choosing. Fills `fit`'s start, ransac_axis, the explained shares and the chosen
/// refinement's initial_axis, initial_energy, energy, evaluations and trace.
RefinedAxis refine_from_starts(const Cloud& cloud_with_normals, const Line& initial, const Vec3& centroid,
                               const RotationalOptions& options, RandomStream& rng, RotationalFit& fit);

/// The refined axis as reported: direction oriented to +z (`oriented`) and, with a known table,
/// away from it (the profile bins start at the table); point at the foot of `centroid`.
Line reported_axis(const Line& refined, const std::optional<Plane>& table, const Vec3& centroid);

// ---- 4. Profile curve --------------------------------------------------------------------------

/// A point in the (r, h) half-plane with its unit normal's radial and axial components.
struct RhSample {
  double r, h, nr, nh;
};

/// Every point of the cloud in (r, h) about `axis` (unit direction), input order; nr = 0 on the
/// axis (r <= 1e-12).
std::vector<RhSample> rh_samples(const Cloud& cloud_with_normals, const Line& axis);

/// Centre height of profile bin `b` of height `bin` above `h0`.
double bin_centre(double h0, double bin, int b);

/// Bins within which an inner wall "reaches" an end of the outer wall: 4 mm, at least one bin (a
/// mug's 8 mm base, a bowl's 6 mm, must not read as a through hole).
int hole_tolerance_bins(double bin);

/// \brief h of a known table under the object along `axis` (unit direction): where the axis meets
/// it, if the axis is within table_axis_max_deg of its normal, pointing away from it, and the table
/// lies more than a bin below `h_lo`, the lowest observed h. NaN otherwise (no table included).
double table_height(const RotationalOptions& options, const Line& axis, double h_lo);

/// The wall radii per height bin of the profile curve and the bins where each wall was seen.
struct ProfileWalls {
  double h0 = 0, bin = 0;           ///< lower edge of bin 0, bin height (m)
  std::vector<double> r_out, r_in;  ///< outer and inner radius per bin (NaN where none)
  int outer_bins = 0, inner_bins = 0, inner_points = 0;
  int o_first = -1, o_last = -1;    ///< outer wall's first and last bin (−1: none)
  int i_first = -1, i_last = -1;    ///< inner wall's, when hollow
  bool hollow = false;              ///< enough inner wall was seen to keep it
};

/// \brief Wall radii per bin of height `bin` from `h0` up to `h_hi`: the outer radius is the median
/// of the outward-facing wall points (nr > 0.3), else the 95th percentile of the cap points; the
/// inner radius the median of at least 2 inward-facing ones (nr < −0.3), kept when half a bin
/// inside the outer. Seen only from inside (a bowl from above), the inner wall becomes the outer:
/// a solid of the thinnest wall the view allows.
ProfileWalls wall_radii(const std::vector<RhSample>& samples, double h0, double h_hi, double bin);

/// Linear interpolation over the NaN gaps of `v` between its first and last value; returns
/// (first, last), or (−1, −1) when every value is NaN.
std::pair<int, int> fill_gaps(std::vector<double>& v);

/// \brief The walls' ranges with their gaps interpolated; hollow when at least max(3, a tenth of
/// the outer) bins and 10 points of inner wall were seen (only then is the inner wall filled).
void close_gaps(ProfileWalls& walls);

/// \brief Continuation to a known table at h0 (call only then): the outer wall goes straight down
/// from its lowest bin at its lowest radius and, for a through hole (the inner wall reaching the
/// outer's lowest bin within hole_tolerance_bins), the inner wall from its own lowest bin; the
/// base closes them along h0. Returns the synthetic (r, h) samples of the continued walls and the
/// base (spaced `cell`, m); nothing when the outer wall already starts at bin 0.
std::vector<RhSample> continue_to_table(ProfileWalls& walls, double cell);

/// The closed (r, h) profile polygon and whether it keeps an inner wall.
struct ProfileCurve {
  std::vector<Vec2> polygon;
  bool hollow = false;
};

/// \brief The closed profile curve through the bin centres: the outer wall closed along the axis;
/// a hollow profile also runs down its inner wall, open at the top (mug, bowl), at the bottom, or
/// at both ends (a through hole, a roll) by hole_tolerance_bins. Empty without an outer wall.
ProfileCurve closed_profile(const ProfileWalls& walls);

/// Step 4's outcome: the closed curve and the synthetic samples of the walls continued to a table.
struct Profile {
  ProfileCurve curve;
  std::vector<RhSample> continued;
};

/// \brief Step 4 (§III-B): the profile curve of the observed (r, h) samples about `axis` (unit
/// direction): bins of profile_bin from the lowest observed h (or a known table's, see
/// table_height) to the highest, wall radii, gaps closed, walls continued down to the table, the
/// closed curve.
Profile profile_curve(const std::vector<RhSample>& samples, const Line& axis, const RotationalOptions& options);

// ---- 5. Revolve --------------------------------------------------------------------------------

/// The samples merged per square (r, h) cell of size `cell` (mean position and normal), in cell
/// order; every sample unmerged for cell <= 0.
std::vector<RhSample> merged_cells(const std::vector<RhSample>& samples, double cell);

/// \brief The samples revolved about `axis` (unit direction) into `segments` copies 2π/segments
/// apart, normals revolved with them (the radial direction where a normal vanishes).
Cloud revolve(const std::vector<RhSample>& samples, const Line& axis, int segments);

}  // namespace symgrasp::completion::detail
