// symgrasp completion/symmetry: the mirror-symmetry plane search of pipeline A (the paper
// §III-A), after
//   J. Bohg, M. Johnson-Roberson, B. León, J. Felip, X. Gratal, N. Bergström, D. Kragic and
//   A. Morales, "Mind the gap — robotic grasping under incomplete observation", ICRA 2011,
// as the paper's authors implemented it for
//   A. Huamán Quispe, B. Milville, M. A. Gutiérrez, C. Erdogan, M. Stilman, H. Christensen and
//   H. Ben Amor, "Exploiting Symmetries and Extrusions for Grasping Household Objects", ICRA 2015
//   (their code: GitHub ana-GT/golems, perception/pointcloud_tools, class mindGapper).
// This is a new implementation of that method; where ours differs (sub-grid refinement, points
// outside the image, the final in-front filter) the comments below say so.
//
// Units: metres, radians inside (options in degrees where named _deg, pixels where named _px).
// Frames: world frame for clouds and planes; OpenCV camera frame and pixel centres at integer
// image coordinates for the depth image and mask (docs/CONVENTIONS.md §2). Deterministic: no
// randomness, no threads; the same View and options give bit-identical results.
#pragma once

#include "core/core.hpp"

namespace symgrasp::completion {

/// Parameters of the symmetry-plane search. Every field has a default; each becomes a config key.
struct SymmetryOptions {
  /// Number of plane headings tried, evenly spaced over [−heading_range, +heading_range] about
  /// the table normal around the initial PCA guess. Default 17 (one step = 90°/16 = 5.625°).
  int headings = 17;
  /// Half-range of the headings, degrees. Default 45.
  double heading_range_deg = 45.0;
  /// Number of plane offsets tried per heading: the plane is shifted from the centroid of the
  /// cloud's table projection away from the camera by 0, 1, ..., offsets − 1 steps. Default 11.
  int offsets = 11;
  /// Offset step, metres. Default 0.01 (1 cm).
  double offset_step = 0.01;
  /// A candidate is rejected when δ1 (mean distance transform, pixels, of mirrored points off the
  /// mask) is at least this. Default 4 px.
  double reject_delta1_px = 4.0;
  /// ... or when δ2 (mean depth by which in-mask mirrored points lie in front of the measured
  /// surface) is at least this, metres. Default 0.005 (5 mm).
  double reject_delta2 = 0.005;
  /// Among non-rejected candidates, those with δ1 below this are accepted and the one with the
  /// smallest δ2 wins. Default 2 px.
  double accept_delta1_px = 2.0;

  /// Pixels with no valid depth (no return: faces seen beyond the sensor's grazing limit, depth
  /// edges, the projector's shadow, holes) within this many pixels of the mask are "unknown",
  /// not free space: a mirrored point landing there counts in neither δ1 nor δ2, and δ1 measures
  /// off-mask distances to the nearest mask-or-unknown pixel. Views with a real image only (a
  /// virtual image has no background to tell free space from). 0 gives Bohg et al.'s plain mask
  /// test, which penalizes the true plane whenever the mirror lands on a face the sensor dropped
  /// (a box's side face beyond 80° incidence): over 120 simulated box views (raisins box, milk
  /// carton, cereal box; test DISABLED_SweepOverBoxViews) 0 found no plane in 6 views and missed
  /// by more than 5° or 5 mm in 22 (worst 36°, 26 mm); 15 with unknown_weight 0.25 found a plane
  /// in all and missed in 8 (all headings 5–8° on near face-on views; worst offset 3.3 mm).
  /// Default 15 px (≈ 2.6 cm at 0.9 m).
  int unknown_margin_px = 15;
  /// Weight, in the refinement energy E, of a mirrored point on an unknown pixel: it adds this
  /// times its distance (px) to the mask. A weak preference for planes whose mirror lands on
  /// observed object pixels, which breaks the ties that unknown regions leave (0: none; 1: as
  /// an off-mask point). Default 0.25.
  double unknown_weight = 0.25;

  /// Refine heading and offset around the best grid candidate (1 cm steps cannot place a plane
  /// within 5 mm). Default true.
  bool refine = true;
  /// Initial heading step of the refinement, degrees. Default 2.8125 (half a grid step).
  double refine_heading_step_deg = 2.8125;
  /// Initial offset step of the refinement, metres. Default 0.005 (half a grid step).
  double refine_offset_step = 0.005;
  /// The refinement halves both steps this many times when no neighbour improves. Default 5
  /// (final steps ≈ 0.09° and 0.16 mm).
  int refine_halvings = 5;
  /// At most this many candidates are scored by the refinement. Default 128 (it converges within
  /// 60–120 on the test views).
  int refine_max_evaluations = 128;

  /// After the search, mirrored points lying more than this in front of the measured surface
  /// (metres along the optical axis, at a pixel with valid depth) are dropped: the sensor would
  /// have seen them. Default 0.005 (5 mm, about three times the Kinect's axial noise at 1 m).
  double front_tolerance = 0.005;

  /// Intrinsics of the virtual image built for a View without an image. Default Intrinsics{}
  /// (640 × 480, f = 525 px, the Kinect v1 of the paper's authors).
  Intrinsics virtual_image{};
  /// Radius, pixels, of the disc each point is splatted as in the virtual depth and mask
  /// (closes the gaps between projected points). Default 2.
  int splat_radius_px = 2;
};

/// The outcome of `find_symmetry`.
struct SymmetryResult {
  /// True when the chosen candidate passed the rejection tests (δ1 < reject_delta1_px and
  /// δ2 < reject_delta2). False: no candidate passed; `plane` is the best-scoring one anyway
  /// (and `mirrored`/`completed` are built from it), or the input was empty.
  bool found = false;
  /// The symmetry plane, world frame, perpendicular to the table: unit normal in the table plane
  /// pointing away from the camera (n · horizontal viewing direction >= 0).
  Plane plane;
  double delta1_px = 0.0;  ///< δ1 of `plane`, pixels (0 when no mirrored point is off the mask)
  double delta2 = 0.0;     ///< δ2 of `plane`, metres (0 when no mirrored point is in the mask)
  int candidates = 0;      ///< planes scored: the grid (headings × offsets) plus the refinement
  /// Kept mirrored points (those not in front of the observed surface by more than
  /// front_tolerance), world frame, with mirrored normals where the input has normals.
  Cloud mirrored;
  /// The observed cloud followed by `mirrored`.
  Cloud completed;

  // Diagnostics.
  Plane initial_plane;  ///< the PCA guess: grid heading 0, offset 0
  Plane grid_plane;     ///< the grid candidate chosen before refinement
  double grid_delta1_px = 0.0, grid_delta2 = 0.0;  ///< its scores
  double elapsed_ms = 0.0;  ///< wall time of the call (steady clock), virtual image included
};

/// The consistency scores of one candidate plane (step 3 of `find_symmetry`).
struct PlaneScore {
  double delta1_px = 0.0;  ///< δ1: mean distance transform (px) of the mirrored points off the mask
  double delta2 = 0.0;     ///< δ2: mean depth (m) by which in-mask mirrored points lie in front
  double energy_px = 0.0;  ///< refinement objective E (px per mirrored point, see find_symmetry)
  int off_mask = 0;        ///< mirrored points off the mask (or off the image, or behind the camera)
  int in_mask = 0;         ///< mirrored points in the mask where the measured depth is valid
  int in_front = 0;        ///< of those, points in front of the measured depth (by any amount)
};

/// \brief Scores a given plane against a View exactly as `find_symmetry` scores its candidates
/// (virtual image first for a View without one). For diagnostics and tests.
/// \throws std::invalid_argument as find_symmetry does.
PlaneScore score_plane(const View& view, const Plane& plane, const SymmetryOptions& options = {});

/// \brief Finds the mirror-symmetry plane of one object seen in a View and mirrors the cloud.
///
/// 1. Projects the cloud onto `view.table` (normal up); a PCA of the projected points gives their
///    centroid c and two in-plane axes. The initial symmetry line is the axis most perpendicular
///    to the horizontal viewing ray (viewpoint → c, projected on the table): the initial plane
///    contains `up` and that axis, its normal is the other axis (the one most parallel to the
///    view), oriented away from the camera. (Camera straight above c: the normal is the minor axis.)
/// 2. Candidates: the normal rotated about `up` by `headings` angles over ±heading_range, and the
///    plane through c + k·offset_step·n, k = 0 .. offsets − 1 (shifted away from the camera).
/// 3. Each candidate mirrors every point, p' = p − 2(n·p + d)n, and projects p' with
///    `world_T_camera` and `intrinsics` to its nearest pixel. δ1 = mean, over mirrored points off
///    the object mask, of the mask's distance transform (L2, cv::distanceTransform with
///    DIST_MASK_PRECISE: pixels to the nearest mask pixel, or mask-or-unknown pixel, see
///    `unknown_margin_px`). A point outside the image (or outside the region the transform is
///    computed on: the mask's bounding box grown by at least 64 px) counts as the transform at the nearest
///    pixel inside plus its pixel distance to that pixel (an upper bound on its true distance,
///    continuous across the border); a point behind the camera, or any point when the mask is
///    empty, counts as 1e4 px. δ2 = mean, over mirrored points in the mask where the measured
///    depth is valid, of max(0, measured depth − point depth) (how far in front of the measured
///    surface they lie: the sensor would have seen them).
/// 4. Selection (Bohg et al.): reject δ1 >= reject_delta1_px or δ2 >= reject_delta2; among the
///    rest, those with δ1 < accept_delta1_px → the smallest δ2; if none, the smallest δ1. All
///    rejected: found = false, no refinement, and the candidate with the smallest
///    max(δ1/reject_delta1_px, δ2/reject_delta2) is returned. Ties go to the smaller δ1, then to
///    the earlier candidate (headings from −range up, offsets from 0 up).
/// 5. Refinement (ours; `refine`): a pattern search over (heading, offset) from the chosen grid
///    candidate, within ±heading_range and [−offset_step, offsets·offset_step]: the 8 neighbours
///    at the current steps, moving to the best improving one, halving both steps when none
///    improves. It minimises the consistency energy
///        E = (Σ_off-mask DT_px + Σ_in-mask max(0, measured − depth)·fx/depth
///             + unknown_weight · Σ_unknown DT-to-mask_px) / N
///    (violations in pixels, over all N mirrored points). The lexicographic rule of step 4 cannot
///    be refined: it slides the plane away from the camera until δ1 reaches accept_delta1_px; E is
///    zero for an exactly symmetric observation and grows on both sides. A move must keep the
///    candidate un-rejected, and accepted if the grid winner was.
/// 6. Mirrored points more than `front_tolerance` in front of the measured depth of the pixel they
///    land on (anywhere a depth is valid, in the mask or not) are dropped; the rest, with their
///    mirrored normals n' = n − 2(n_plane·n)n_plane, form `mirrored`.
///
/// Views without an image (`!view.has_image()`) are first given a virtual one
/// (`with_virtual_image(view, options.virtual_image, options.splat_radius_px)`).
///
/// Accuracy and cost (simulated Kinect at 0.8–1.1 m, 120 box views, test
/// DISABLED_SweepOverBoxViews; Release build, one core of the 2-core build machine): median
/// error 0.31° and 0.91 mm, 90th percentile 4.4° and 2.6 mm, worst offset 3.3 mm. Boxes seen
/// nearly face-on (long axis within ≈ 15° of the view, side face beyond the sensor's grazing
/// limit) are ill-conditioned in heading (errors up to 8°): planes turned by a few degrees
/// explain the image as well as the true one. Time ≈ 4–6 ms for 1.1–1.8k points, 8–13 ms for
/// 3.5–5k, 35–60 ms for 11–21k (250–310 candidates, ≈ 10 ns per point and candidate).
/// \param view the object's View: cloud in the world frame (normals optional), table plane,
///        camera pose and, when present, depth and mask of intrinsics' size.
/// \return the plane, its scores and the clouds; an empty cloud gives found = false and
///         candidates = 0.
/// \throws std::invalid_argument for invalid options (headings or offsets < 1, non-positive
///         steps or thresholds, a splat radius < 0, ...), a zero table normal, or a depth or mask
///         whose size differs from the intrinsics'.
SymmetryResult find_symmetry(const View& view, const SymmetryOptions& options = {});

/// \brief A copy of `view` with a virtual depth image and mask rendered from its cloud: each point
/// projected with `view.world_T_camera` and `K` is splatted as a disc of radius `splat_radius_px`
/// pixels into a z-buffer (the nearest depth wins; depth = the point's camera z), and the mask is
/// 255 wherever a depth was written. `intrinsics` becomes `K`; cloud, table and pose are kept.
/// Points behind the camera are skipped; discs are clipped to the image. Deterministic (a point's
/// depth only replaces a larger one, so the order of the points does not matter).
/// \throws std::invalid_argument if splat_radius_px < 0 or K has a non-positive size or focal
///         length.
View with_virtual_image(const View& view, const Intrinsics& K, int splat_radius_px);

}  // namespace symgrasp::completion
