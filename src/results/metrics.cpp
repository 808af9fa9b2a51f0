// The metric registry: names, units, which direction is better, default baseline tolerances.
// Tolerances are absolute, in the metric's unit; they are chosen to exceed run-to-run noise on
// a fixed seed (zero: results are deterministic) and cross-machine floating-point drift, while
// catching real algorithmic changes.
#include <algorithm>

#include "results/results.hpp"

namespace symgrasp::results {

const std::vector<MetricInfo>& metric_registry() {
  static const std::vector<MetricInfo> registry = {
      // Surface metrics (docs/CONVENTIONS.md §11), completed shape vs ground truth.
      {"accuracy_mm", "mm", Better::kLower, false, 0.05,
       "mean distance of completed points to the ground-truth mesh (the paper's metric)"},
      {"accuracy_median_mm", "mm", Better::kLower, false, 0.05, "median of the accuracy distances"},
      {"accuracy_p95_mm", "mm", Better::kLower, false, 0.1, "95th percentile of the accuracy distances"},
      {"completeness_mm", "mm", Better::kLower, false, 0.05,
       "mean distance of ground-truth surface samples to the completion"},
      {"chamfer_l1_mm", "mm", Better::kLower, false, 0.05,
       "Chamfer-L1: mean of accuracy and completeness (unsquared distances)"},
      {"fscore_2mm", "", Better::kHigher, false, 0.01, "F-score of precision and recall within 2 mm"},
      {"fscore_5mm", "", Better::kHigher, false, 0.01, "F-score of precision and recall within 5 mm"},
      {"hausdorff_mm", "mm", Better::kLower, false, 0.5, "symmetric Hausdorff distance"},
      {"hausdorff_p95_mm", "mm", Better::kLower, false, 0.2, "95th percentile Hausdorff distance"},
      {"axis_angle_deg", "deg", Better::kLower, false, 0.1, "angle between fitted and true axis"},
      {"axis_offset_mm", "mm", Better::kLower, false, 0.1, "distance between fitted and true axis"},
      // Captures (sizes a user can measure without the truth).
      {"size_error_mean", "", Better::kLower, false, 0.005,
       "|completed size / true size - 1| averaged over the three sorted dimensions (footprint rectangle, height)"},
      {"size_error_max", "", Better::kLower, false, 0.005, "the largest of the three |completed size / true size - 1|"},
      {"height_ratio", "", Better::kNeither, false, 0.01, "completed height / observed height above the table"},
      {"fit_to_observed_mm", "mm", Better::kLower, false, 0.05, "mean distance of the observed points to the completion"},
      // Dataset checks.
      {"volume_error_pct", "%", Better::kLower, false, 0.01,
       "|mesh volume - analytic volume| / analytic volume, after the file round trip"},
      {"area_error_pct", "%", Better::kLower, false, 0.01, "|mesh area - analytic area| / analytic area"},
      {"watertight", "", Better::kHigher, false, 0.0, "fraction of meshes closed and edge-manifold after welding"},
      {"extent_error_mm", "mm", Better::kLower, false, 0.01,
       "largest |bounding-box extent - manifest extent| after normalization"},
      {"volume_ml", "ml", Better::kNeither, false, 0.01, "enclosed volume"},
      {"area_cm2", "cm2", Better::kNeither, false, 0.01, "surface area"},
      // Simulated sensor and perception: properties of the simulator, any change is a change.
      {"valid_pixels", "px", Better::kNeither, false, 0.0, "pixels with a depth return in the frame"},
      {"object_points", "", Better::kNeither, false, 0.0, "points of the object's cloud after perception"},
      {"noise_std_mm", "mm", Better::kNeither, false, 0.005,
       "std of returned minus noiseless depth on the object (kinect), RMS distance to the mesh (cut)"},
      {"noise_model_mm", "mm", Better::kNeither, false, 0.005, "RMS of the noise model's sigma on the same pixels"},
      {"table_angle_deg", "deg", Better::kLower, false, 0.01, "angle between the perceived table normal and +z"},
      {"area_fraction", "", Better::kNeither, false, 0.001, "surface share of a cut view before holes"},
      // Grasping (Table II).
      {"success", "", Better::kHigher, false, 0.0, "share of simulated grasp executions that lift the object"},
      {"grasps", "", Better::kNeither, false, 0.0, "grasps after collision, aperture and IK filtering"},
      {"manipulability_final", "", Better::kHigher, false, 1e-6,
       "Yoshikawa manipulability sqrt(det(J J^T)) after the eq. 4 search (m, rad)"},
      {"manipulability_initial", "", Better::kNeither, false, 1e-6, "manipulability at the search's random start"},
      // Run health.
      {"failed_trials", "", Better::kLower, false, 0.0, "trials that ended with status failed"},
      {"suspect_trials", "", Better::kLower, false, 0.0,
       "trials whose completion a verdict rule flagged (status suspect: at a bound, below the table, oversized)"},
      {"ok_fraction", "", Better::kHigher, false, 0.0, "fraction of trials with status ok"},
      {"garbage_ok_trials", "", Better::kLower, false, 0.0,
       "trials with status ok whose accuracy exceeds 15 mm: garbage the verdict rules let through"},
      {"symmetry_found", "", Better::kHigher, false, 0.0, "share of mirrored fits whose plane search found a plane"},
      // Timings: reported, never failed.
      {"load_ms", "ms", Better::kLower, true, 0.0, "mesh import and normalization time"},
      {"wall_ms", "ms", Better::kLower, true, 0.0, "wall time of the whole run"},
      {"sim_ms", "ms", Better::kLower, true, 0.0, "ray casting and sensor effects of one frame (or one cut)"},
      {"fit_ms", "ms", Better::kLower, true, 0.0, "superquadric fit, including the plane search for the symmetry input"},
      {"symmetry_ms", "ms", Better::kLower, true, 0.0, "mirror-plane search"},
      {"analysis_ms", "ms", Better::kLower, true, 0.0, "extrusion analysis: hypotheses, axis, refinement, revolve"},
      {"mesh_ms", "ms", Better::kLower, true, 0.0, "meshing of a completion (lathe or Poisson)"},
      {"perception_ms", "ms", Better::kLower, true, 0.0, "table, clusters, normals of one frame"},
      {"completion_ms", "ms", Better::kLower, true, 0.0, "completion of one perceived object (Table II)"},
      {"plan_ms", "ms", Better::kLower, true, 0.0, "grasp planning on a completion: candidates, families, collisions, IK"},
      {"search_ms", "ms", Better::kLower, true, 0.0, "the eq. 4 manipulability search of one execution"},
      {"physics_ms", "ms", Better::kLower, true, 0.0, "one physics trial (MuJoCo): compile, settle, approach, close, lift, hold"},
  };
  return registry;
}

const MetricInfo* find_metric(const std::string& name) {
  const auto& r = metric_registry();
  const auto it = std::find_if(r.begin(), r.end(), [&](const MetricInfo& m) { return m.name == name; });
  return it == r.end() ? nullptr : &*it;
}

}  // namespace symgrasp::results
