// Config readers of the completion pipelines, shared by the experiments that complete shapes.
#include "app/completion_config.hpp"

#include <fmt/format.h>

namespace symgrasp::app {

completion::SymmetryOptions read_symmetry(const io::ConfigSection& config) {
  const io::ConfigSection s = config.section("symmetry", "mirror-plane search (Bohg et al. 2011)");
  completion::SymmetryOptions o;
  o.headings = int(s.integer("headings", o.headings, "candidate headings about the table normal", 1, 1000));
  o.heading_range_deg = s.number("heading_range_deg", o.heading_range_deg, "headings within ± this of the initial guess, deg", 0.0, 90.0);
  o.offsets = int(s.integer("offsets", o.offsets, "candidate offsets away from the camera", 1, 1000));
  o.offset_step = s.number("offset_step", o.offset_step, "offset step, m", 1e-4, 1.0);
  o.reject_delta1_px = s.number("reject_delta1_px", o.reject_delta1_px, "reject candidates with delta1 at or above this, px", 0.0, 1000.0);
  o.reject_delta2 = s.number("reject_delta2", o.reject_delta2, "reject candidates with delta2 at or above this, m", 0.0, 1.0);
  o.accept_delta1_px = s.number("accept_delta1_px", o.accept_delta1_px, "among delta1 below this, the smallest delta2 wins, px", 0.0, 1000.0);
  o.refine = s.boolean("refine", o.refine, "refine heading and offset locally around the best candidate");
  return o;
}

completion::SuperquadricOptions read_superquadric(const io::ConfigSection& config, double& size_max_factor,
                                                  const completion::SuperquadricOptions& defaults) {
  const io::ConfigSection s = config.section("superquadric", "superquadric fit (Ceres, eq. 2 of the paper)");
  completion::SuperquadricOptions o = defaults;
  o.eps_min = s.number("eps_min", o.eps_min, "lower bound of e1 and e2", 0.01, 2.0);
  o.eps_max = s.number("eps_max", o.eps_max, "upper bound of e1 and e2 (below 2: convex)", 0.01, 1.99);
  if (o.eps_min > o.eps_max)
    s.fail("eps_min", fmt::format("is {} but eps_max is {}: expected eps_min <= eps_max", o.eps_min, o.eps_max));
  o.size_min = s.number("size_min", o.size_min, "lower bound of every half-axis, m", 1e-4, 1.0);
  size_max_factor = s.number("size_max_factor", 1.5, "upper bound of every half-axis: this times the largest "
                             "extent of the observed (unmirrored) cloud", 0.1, 100.0);
  o.voxel_scales = s.numbers("voxel_scales", o.voxel_scales, "coarse-to-fine voxel sizes, m (0: the full cloud)");
  o.max_iterations = int(s.integer("max_iterations", o.max_iterations, "Levenberg-Marquardt iterations per scale", 1, 100000));
  o.try_permutations = s.boolean("try_permutations", o.try_permutations, "try the principal-axis assignments a partial view leaves open");
  o.rest_on_table = s.boolean("rest_on_table", o.rest_on_table, "prior: the superquadric does not reach below the table");
  o.table_contact = s.boolean("table_contact", o.table_contact, "with rest_on_table: the superquadric also "
                              "touches the table (a two-sided prior: the object stands on it)");
  return o;
}

void read_extrusion(const io::ConfigSection& config, completion::RotationalOptions& ro,
                    completion::ExtrusionChoiceOptions& choice) {
  const io::ConfigSection e = config.section("extrusion", "rotational extrusion analysis (paper §III-B)");
  ro.pairs = int(e.integer("pairs", ro.pairs, "normal-line pair hypotheses", 10, 10000000));
  ro.grid_cells = int(e.integer("grid_cells", ro.grid_cells, "cells a side of the (r, h) density grid (5-30 in the paper)", 2, 1000));
  ro.energy = e.string("energy", ro.energy, "grid (eq. 3, soft binning) or kde (exact Parzen density, slow reference)", {"grid", "kde"});
  ro.hill_climbing.max_evaluations = int(e.integer("max_evaluations", ro.hill_climbing.max_evaluations,
      "energy evaluations of the hill climbing (0: the RANSAC axis alone)", 0, 10000000));
  ro.table_start = e.boolean("table_start", ro.table_start, "with a known table, also refine from the table normal "
                             "and keep the axis that explains more normals (the upright one within table_start_margin)");
  ro.table_start_margin = e.number("table_start_margin", ro.table_start_margin,
      "share of normals by which the other axis must beat the upright one", 0.0, 1.0);
  choice.min_explained = e.number("min_explained", choice.min_explained,
      "a kind of extrusion must explain this share of the normals", 0.0, 1.0);
  choice.rotational_margin = e.number("rotational_margin", choice.rotational_margin,
      "rotational wins ties within this share (a cylinder is also a prism)", 0.0, 1.0);
}

}  // namespace symgrasp::app
