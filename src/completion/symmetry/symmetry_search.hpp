// The steps of find_symmetry (symmetry.cpp) over any plane score, declared for the module's tests:
// the candidate planes' frame (step 1), their scores' order (step 4), the grid search (steps 2-4),
// the sub-grid refinement (step 5) and the mirroring (step 6) of symmetry.hpp's method. Not part
// of the public API.
#pragma once

#include "completion/symmetry/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace symgrasp::completion::symmetry_search {

/// Scores of one candidate plane (symmetry.hpp, step 3).
struct Score {
  double delta1 = 0.0;   ///< px
  double delta2 = 0.0;   ///< m
  double energy = 0.0;   ///< px per mirrored point (refinement objective)
  int off_mask = 0, in_mask = 0, in_front = 0;
  bool rejected(const SymmetryOptions& o) const {
    return !(delta1 < o.reject_delta1_px) || !(delta2 < o.reject_delta2);
  }
  bool accepted(const SymmetryOptions& o) const {
    return !rejected(o) && delta1 < o.accept_delta1_px;
  }
  /// How far past the rejection thresholds (< 1: not rejected).
  double badness(const SymmetryOptions& o) const {
    return std::max(delta1 / o.reject_delta1_px, delta2 / o.reject_delta2);
  }
};

/// Bohg et al.'s choice between two candidates (step 4): a is better than b.
bool better(const Score& a, const Score& b, const SymmetryOptions& o);

/// Candidate planes are parameterized by heading θ (rotation of the initial normal n0 about up)
/// and offset o (metres from the centroid c along the normal, away from the camera).
struct Frame {
  Vec3 up, c, n0, side;  // side = up × n0
  Plane plane(double theta, double offset) const {
    Plane p;
    p.normal = (std::cos(theta) * n0 + std::sin(theta) * side).normalized();
    p.offset = -p.normal.dot(c) - offset;
    return p;
  }
};

/// Step 1: the PCA frame of the cloud's footprint on the table, n0 the axis most parallel to the
/// horizontal viewing ray, oriented away from the camera.
Frame initial_frame(const View& view);

/// One candidate of the search: its (θ rad, offset m) and its scores.
struct Candidate {
  double theta = 0.0, offset = 0.0;
  Score score;
};

/// The scores of a world-frame plane (the Scorer's, in find_symmetry).
using PlaneScorer = std::function<Score(const Plane&)>;

/// Steps 2-4: every grid candidate (headings over ±heading_range from −range up, offsets
/// k·offset_step from 0 up) scored in that order; the best by `better`, the earlier on ties.
Candidate grid_search(const Frame& frame, const SymmetryOptions& options, const PlaneScorer& score);

/// Step 5: pattern search on the consistency energy from `start` (8 neighbours at the current
/// steps, steps halved when none improves), staying un-rejected, and accepted when `start` was.
Candidate refine_candidate(const Frame& frame, const SymmetryOptions& options, const PlaneScorer& score,
                           Candidate start);

/// Whether a mirrored world point lies in front of the measured surface (and is dropped).
using InFront = std::function<bool(const Vec3&)>;

/// Step 6: `cloud` mirrored in `plane` (unit normal), normals too where it has them, without the
/// points `in_front` drops.
Cloud mirror_cloud(const Cloud& cloud, const Plane& plane, const InFront& in_front);

}  // namespace symgrasp::completion::symmetry_search
