// symgrasp completion/extrusion, module-internal: the steps of `fit_linear` (paper §III-B, last
// paragraphs, Fig. 6), declared for the module's tests. Callers use extrusion.hpp.
//
//  1. votes: random pairs of points whose normals agree vote for their mean direction
//     (`similar_normal_votes`);
//  2. normal clusters: the densest vote of each round is a face direction (`face_directions`);
//  3. extrusion direction: the candidate perpendicular to the walls' normals (`extrusion_direction`);
//  4. profile frame and trimmed extent along the axis (`profile_frame`, `trimmed_extent`);
//  5. cross-section polygon of the projected points (`trimmed_profile_points`, `cross_section`);
//  6. extruded completion: the prism's walls and caps sampled (`sample_prism`).
//
// Units: metres and radians.
#pragma once

#include "completion/extrusion/extrusion.hpp"

#include <Eigen/Core>

#include <optional>
#include <utility>
#include <vector>

namespace symgrasp::completion::detail {

/// The cloud's normals made unit (zero where a normal has zero length).
std::vector<Vec3> unit_normals(const Cloud& cloud_with_normals);

// ---- 1. Votes ----------------------------------------------------------------------------------

/// \brief `pairs` random pairs of distinct points among `remaining` (indices into `normals`, at
/// least 2); a pair whose unit normals agree (cosine >= `agree`) votes for their mean direction.
std::vector<Vec3> similar_normal_votes(const std::vector<Vec3>& normals, const std::vector<std::size_t>& remaining,
                                       int pairs, double agree, RandomStream& rng);

// ---- 2. Normal clusters ------------------------------------------------------------------------

/// \brief Greedy mode seeking of unit votes on the sphere, antipodes identified: the vote with the
/// most votes within `angle` (rad; the first 500 votes are the seeds), re-centred 3 times on the
/// mean of its members, until `max_clusters` clusters or one with fewer than `min_votes`. Appends
/// the cluster centres and their vote counts, by decreasing count.
void cluster_votes(const std::vector<Vec3>& votes, double angle, int min_votes, int max_clusters,
                   std::vector<Vec3>& centres, std::vector<int>& counts);

/// The mean normal of the points of `remaining` within `agree` (cosine) of `c`, antipodes
/// identified, re-estimated twice and signed toward the majority of those normals.
Vec3 mean_normal_direction(const std::vector<Vec3>& normals, const std::vector<std::size_t>& remaining, Vec3 c,
                           double agree);

/// \brief Steps 1–2 (§III-B): the face directions, in rounds. Each round votes among the points
/// not yet explained (`similar_normal_votes`), takes the densest vote (`cluster_votes`), re-estimates
/// it (`mean_normal_direction`) and removes the points within cluster_angle_deg of it; rounds end
/// at max_clusters, when fewer than min_cluster_share of the points (or min_support) remain or are
/// members, or when a round has fewer than min_support votes. Fills `fit`'s face_normals,
/// cluster_votes, cluster_points and votes (the first round's). False when the first round has too
/// few votes.
bool face_directions(const std::vector<Vec3>& normals, const LinearOptions& options, RandomStream& rng,
                     LinearFit& fit);

// ---- 3. Extrusion direction --------------------------------------------------------------------

/// Shares of the points a candidate axis explains.
struct AxisScore {
  double perpendicular = 0, parallel = 0;  ///< wall points, cap points
  double explained() const { return perpendicular + parallel; }
};

/// Shares of `normals` within `tol` (rad) of perpendicular (walls) and of parallel (caps) to `a`.
AxisScore score_axis(const std::vector<Vec3>& normals, const Vec3& a, double tol);

/// Smallest eigenvector of Σ_wall n nᵀ + Σ_cap (I − n nᵀ) around `a` (3 iterations); `a` itself
/// when the walls and caps leave it undetermined.
Vec3 refine_axis(const std::vector<Vec3>& normals, Vec3 a, double tol);

/// The axis candidates: the face directions, then the cross products of the pairs more than 20°
/// from parallel (a prism whose caps are unseen).
std::vector<Vec3> axis_candidates(const std::vector<Vec3>& face_normals);

/// \brief Index of the chosen candidate: among those explaining within 0.05 of the best and
/// perpendicular to some normal, the one closest to `up` (if given) or with the most wall points;
/// −1 when none is perpendicular to any normal.
int choose_axis_candidate(const std::vector<Vec3>& candidates, const std::vector<Vec3>& normals,
                          const std::optional<Vec3>& up, double tol);

/// The axis' sign: toward `up` unless nearly perpendicular to it; else its largest component positive.
Vec3 signed_axis(Vec3 axis, const std::optional<Vec3>& up);

/// The up direction: the table's normal, else `up` when nonzero (unit); none without either.
std::optional<Vec3> up_direction(const LinearOptions& options);

/// \brief Step 3 (§III-B): the extrusion direction (unit), the chosen candidate refined
/// (`refine_axis`) and signed; nullopt when no candidate is perpendicular to any normal.
std::optional<Vec3> extrusion_direction(const std::vector<Vec3>& normals, const std::vector<Vec3>& face_normals,
                                        const std::optional<Vec3>& up, double tol);

// ---- 4. Profile frame and extent ---------------------------------------------------------------

/// The profile frame: rotation profile -> world (columns x, y, z = axis) and origin (world).
struct ProfileFrame {
  Eigen::Matrix3d R;
  Vec3 origin;
  bool horizontal = false, vertical = false;  ///< the axis within tol of perpendicular / parallel to up
};

/// \brief The profile frame of `axis`: y = up projected when more than 30° from the axis, else the
/// first face direction more than 30° from it, else x (or y) made perpendicular; x = y × axis;
/// origin at the points' centroid, moved onto the table for a near-horizontal axis.
ProfileFrame profile_frame(const std::vector<Vec3>& points, const Vec3& axis, const std::vector<Vec3>& face_normals,
                           const std::optional<Vec3>& up, const std::optional<Plane>& table, double tol);

/// The points in the profile frame: (u, v) across the axis, w along it.
void project_to_profile(const std::vector<Vec3>& points, const ProfileFrame& frame, std::vector<Vec2>& uv,
                        std::vector<double>& w);

/// \brief The trimmed extent along the axis: the trim_share and 1 − trim_share quantiles of `w`;
/// a near-vertical axis reaches down to a known table.
std::pair<double, double> trimmed_extent(const std::vector<double>& w, const LinearOptions& options,
                                         const ProfileFrame& frame);

// ---- 5. Cross-section polygon ------------------------------------------------------------------

/// The projected points less those among the extreme `trim_share` of the projections along any of
/// 36 directions (all of them for trim_share <= 0).
std::vector<Vec2> trimmed_profile_points(const std::vector<Vec2>& uv, double trim_share);

/// \brief Step 5 (§III-B): the cross-section polygon (counter-clockwise) of the trimmed points
/// `kept`: with profile "mirror" their reflection about the best symmetry line added (candidate
/// normals from the face directions in the profile plane and the x = 0 family), the convex hull,
/// extended down to v = 0 when the object lies on a table with its axis horizontal, simplified by
/// Douglas–Peucker (`simplify`).
std::vector<Vec2> cross_section(std::vector<Vec2> kept, const LinearOptions& options,
                                const std::vector<Vec3>& face_normals, const ProfileFrame& frame);

// ---- 6. Extruded completion --------------------------------------------------------------------

/// \brief Step 6: the prism of `polygon` (ccw, profile frame) over [w_min, w_max] sampled at
/// `spacing` (0.003 m when not positive): walls with outward edge normals, caps with ±axis, in the
/// world frame of `world_T_profile`.
Cloud sample_prism(const std::vector<Vec2>& polygon, double w_min, double w_max, const Pose& world_T_profile,
                   double spacing);

}  // namespace symgrasp::completion::detail
