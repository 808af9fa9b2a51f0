// Config sections of the completion pipeline (`symmetry`, `superquadric`, `extrusion`): the one
// reader every entry point uses, with CompletionSpec's defaults.
#include <fmt/format.h>

#include "pipeline/pipeline.hpp"

namespace symgrasp::pipeline {
namespace {

completion::SymmetryOptions read_symmetry(const io::ConfigSection& config, const completion::SymmetryOptions& defaults) {
  const io::ConfigSection s = config.section("symmetry", "mirror-plane search (Bohg et al. 2011)");
  completion::SymmetryOptions o = defaults;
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

void read_superquadric(const io::ConfigSection& config, CompletionSpec& spec) {
  const io::ConfigSection s = config.section("superquadric", "superquadric fit (Ceres, eq. 2 of the paper)");
  completion::SuperquadricOptions& o = spec.superquadric;
  o.eps_min = s.number("eps_min", o.eps_min, "lower bound of e1 and e2", 0.01, 2.0);
  o.eps_max = s.number("eps_max", o.eps_max, "upper bound of e1 and e2 (below 2: convex)", 0.01, 1.99);
  if (o.eps_min > o.eps_max)
    s.fail("eps_min", fmt::format("is {} but eps_max is {}: expected eps_min <= eps_max", o.eps_min, o.eps_max));
  o.size_min = s.number("size_min", o.size_min, "lower bound of every half-axis, m", 1e-4, 1.0);
  spec.size_max_factor = s.number("size_max_factor", spec.size_max_factor, "upper bound of every half-axis: this "
                                  "times the largest extent of the observed (unmirrored) cloud", 0.1, 100.0);
  o.voxel_scales = s.numbers("voxel_scales", o.voxel_scales, "coarse-to-fine voxel sizes, m (0: the full cloud)");
  for (double v : o.voxel_scales)
    if (!(v >= 0.0 && v <= 1.0)) s.fail("voxel_scales", fmt::format("holds {}: expected voxel sizes in [0, 1] m", v));
  o.max_iterations = int(s.integer("max_iterations", o.max_iterations, "Levenberg-Marquardt iterations per scale", 1, 100000));
  o.selection_points = std::size_t(s.integer("selection_points", long(o.selection_points), "the initial frames "
                                            "compete on scales of at most this many points (0: on every scale)", 0, 100000000));
  o.max_points = std::size_t(s.integer("max_points", long(o.max_points), "point budget of every scale: more points are "
                                      "thinned evenly to this many (0: no budget)", 0, 100000000));
  o.try_permutations = s.boolean("try_permutations", o.try_permutations, "try the principal-axis assignments a partial view leaves open");
  o.rest_on_table = s.boolean("rest_on_table", o.rest_on_table, "with a known table: the superquadric does not reach below it");
  o.table_contact = s.boolean("table_contact", o.table_contact, "with rest_on_table: the superquadric also "
                              "touches the table (a two-sided prior: the object stands on it)");
  spec.superquadric_mesh_resolution = int(s.integer("mesh_resolution", spec.superquadric_mesh_resolution,
                                                    "subdivisions per box edge of the superquadric's mesh", 1, 1024));
}

void read_extrusion(const io::ConfigSection& config, CompletionSpec& spec) {
  const io::ConfigSection e = config.section("extrusion", "rotational and linear extrusions (paper §III-B)");
  completion::RotationalOptions& ro = spec.rotational;
  ro.pairs = int(e.integer("pairs", ro.pairs, "normal-line pair hypotheses", 10, 10000000));
  ro.grid_cells = int(e.integer("grid_cells", ro.grid_cells, "cells a side of the (r, h) density grid (5-30 in the paper)", 2, 1000));
  completion::StringToRotationalEnergy(e.string("energy", completion::RotationalEnergyToString(ro.energy), "grid (eq. 3, soft binning) or kde (exact Parzen density, slow reference)", {"grid", "kde"}), &ro.energy);
  ro.energy_max_points = int(e.integer("energy_max_points", ro.energy_max_points, "the grid energy uses evenly spaced "
                                       "points, at most this many (0: all)", 0, 100000000));
  ro.hill_climbing.max_evaluations = int(e.integer("max_evaluations", ro.hill_climbing.max_evaluations,
      "energy evaluations of the hill climbing (0: the RANSAC axis alone)", 0, 10000000));
  ro.table_start = e.boolean("table_start", ro.table_start, "with a known table, also refine from the table normal "
                             "and keep the axis that explains more normals (the upright one within table_start_margin)");
  ro.table_start_margin = e.number("table_start_margin", ro.table_start_margin,
      "share of normals by which the other axis must beat the upright one", 0.0, 1.0);
  spec.choice.min_explained = e.number("min_explained", spec.choice.min_explained,
      "a kind of extrusion must explain this share of the normals", 0.0, 1.0);
  spec.choice.rotational_margin = e.number("rotational_margin", spec.choice.rotational_margin,
      "rotational wins ties within this share (a cylinder is also a prism)", 0.0, 1.0);
  const std::string mesh = e.string("mesh", ExtrusionMeshToString(spec.extrusion_mesh),
      "mesh of the completion: lathe (the profile revolved, or the linear profile's prism), poisson (CGAL) or none",
      {"lathe", "poisson", "none"});
  StringToExtrusionMesh(mesh, &spec.extrusion_mesh);
  spec.lathe_segments = int(e.integer("lathe_segments", spec.lathe_segments, "facets around the axis of the lathe mesh", 8, 4096));
  spec.poisson_max_points = std::size_t(e.integer("poisson_max_points", long(spec.poisson_max_points),
      "Poisson meshes the completed cloud thinned to at most this many points (0: all)", 0, 100000000));
}

}  // namespace

CompletionSpec read_completion_spec(const io::ConfigSection& config, const CompletionSpec& defaults) {
  CompletionSpec spec = defaults;
  spec.symmetry = read_symmetry(config, defaults.symmetry);
  read_superquadric(config, spec);
  read_extrusion(config, spec);
  return spec;
}

}  // namespace symgrasp::pipeline
