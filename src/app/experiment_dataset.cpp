// Experiment `dataset`: load and normalize every object, and report what the mesh is: size,
// area, volume, watertightness after welding, graspable width; against the analytic values
// for procedural objects and the manifest's sizes for YCB.
#include <fmt/format.h>

#include <cmath>

#include "app/app.hpp"
#include "app/experiments.hpp"
#include "physics/physics.hpp"

namespace symgrasp::app {
namespace {

using results::Json;
using results::TrialRecord;

const std::vector<std::string> kColumns{
    "object", "location", "trial", "dataset", "category", "shape", "vertices", "faces", "welded_vertices",
    "extent_x_mm", "extent_y_mm", "extent_z_mm", "extent_error_mm", "area_cm2", "area_analytic_cm2",
    "area_error_pct", "volume_ml", "volume_analytic_ml", "volume_error_pct", "watertight", "oriented",
    "euler_characteristic", "hollow", "graspable_width_mm", "min_width_mm", "physics_pieces", "physics_volume_ml",
    "physics_volume_error_pct", "physics_union_error_pct", "physics_boundary_p95_mm", "physics_probes", "physics_model", "load_ms", "warnings"};

double nan() { return std::numeric_limits<double>::quiet_NaN(); }

TrialRecord measure(const LoadedObject& o, int width_directions) {
  const Mesh& m = o.mesh.mesh;
  const io::GroundTruth& t = o.spec.truth;
  TrialRecord r;
  r.set("dataset", o.spec.dataset);
  r.set("category", t.category);
  r.set("shape", o.spec.shape_kind);
  r.set("vertices", m.vertices.size());
  r.set("faces", m.faces.size());
  r.set("welded_vertices", o.mesh.welded_vertices);
  const Vec3 ext = bounding_box(m.vertices).extents();
  r.set("extent_x_mm", ext.x() * 1e3);
  r.set("extent_y_mm", ext.y() * 1e3);
  r.set("extent_z_mm", ext.z() * 1e3);
  r.set("extent_error_mm", o.spec.expected_extents ? (ext - *o.spec.expected_extents).cwiseAbs().maxCoeff() * 1e3 : nan());
  const double area = surface_area(m), volume = signed_volume(m);
  r.set("area_cm2", area * 1e4);
  r.set("area_analytic_cm2", t.area * 1e4);
  r.set("area_error_pct", std::isnan(t.area) ? nan() : std::abs(area - t.area) / t.area * 100);
  r.set("volume_ml", volume * 1e6);
  r.set("volume_analytic_ml", t.volume * 1e6);
  r.set("volume_error_pct", std::isnan(t.volume) ? nan() : std::abs(volume - t.volume) / t.volume * 100);
  const MeshTopology topo = mesh_topology(m);
  r.set("watertight", topo.watertight());
  r.set("oriented", topo.oriented());
  r.set("euler_characteristic", double(topo.euler_characteristic()));
  r.set("hollow", t.hollow);
  const double min_width = min_horizontal_width(m, width_directions);
  r.set("graspable_width_mm", t.graspable_width * 1e3);
  r.set("min_width_mm", min_width * 1e3);
  // What the physics judge of Table II simulates: the object's convex pieces, against its mesh.
  try {
    const physics::PhysicsModel pm = physics::physics_model(o.spec, m);
    r.set("physics_pieces", pm.reason.empty() ? double(pm.pieces.size()) : 0.0);
    r.set("physics_volume_ml", pm.volume * 1e6);
    const double mesh_volume = pm.quality.mesh_volume;
    r.set("physics_volume_error_pct", mesh_volume > 0 ? (pm.volume - mesh_volume) / mesh_volume * 100 : nan());
    r.set("physics_union_error_pct", pm.quality.volume_error * 100);  // Monte Carlo over the pieces
    r.set("physics_boundary_p95_mm", pm.quality.boundary_p95 * 1e3);
    r.set("physics_probes", fmt::format("{} ({})", pm.quality.probes.size(), pm.quality.probes_outside ? "outside" : "inside a piece"));
    r.set("physics_model", pm.reason.empty() ? "ok" : pm.reason);
  } catch (const std::exception& e) {
    r.set("physics_model", std::string("no physics model: ") + e.what());
  }
  r.set("load_ms", o.load_ms);
  if (!o.mesh.warnings.empty()) {
    std::string w;
    for (const auto& s : o.mesh.warnings) w += (w.empty() ? "" : "; ") + s;
    r.set("warnings", w);
  }
  return r;
}

std::string markdown(ExperimentContext& ctx) {
  std::vector<std::vector<std::string>> rows;
  using results::format_number;
  for (const auto& r : ctx.records) {
    auto num = [&](const char* c, int d) { return format_number(r.number(c), d); };
    const Json* wt = r.get("watertight");
    rows.push_back({r.text("object"), r.get("category") ? r.text("category") : "",
                    fmt::format("{} × {} × {}", num("extent_x_mm", 1), num("extent_y_mm", 1), num("extent_z_mm", 1)),
                    num("area_cm2", 2), num("volume_ml", 2), num("volume_analytic_ml", 2), num("volume_error_pct", 3),
                    wt && wt->is_bool() ? (wt->as_bool() ? "yes" : "no") : "–", num("euler_characteristic", 0),
                    num("graspable_width_mm", 1), num("min_width_mm", 1), num("load_ms", 1), r.status});
  }
  std::string md = fmt::format("# Dataset: {}\n\nObjects loaded through assimp and normalized (z up, resting on z = 0, "
                               "centred in x-y), seed {}. Volume error: mesh after the file round trip against the "
                               "analytic solid (procedural objects only).\n\n", ctx.name(), ctx.seed());
  {
    const std::vector<std::string> header{"object", "category", "size x × y × z (mm)", "area (cm²)", "volume (ml)",
                                 "analytic (ml)", "vol. err (%)", "watertight", "χ", "graspable (mm)",
                                 "min width (mm)", "load (ms)", "status"};
    md += results::markdown_table(header, rows);
    ctx.add_table("Objects", "The dataset table (dataset.md).", header, rows);
  }
  bool ycb = false;
  for (const auto& o : ctx.objects) ycb |= o.spec.dataset == "ycb";
  if (ycb)
    md += "\nYCB meshes: B. Calli et al., \"The YCB Object and Model Set\", ICAR 2015; licensed CC BY 4.0 "
          "(https://creativecommons.org/licenses/by/4.0/); geometry unchanged, normalized on load.\n";
  return md;
}

std::function<void(ExperimentContext&)> prepare_dataset(const io::ConfigSection& config) {
  const io::ConfigSection s = config.section("measure", "options of the dataset experiment");
  const int width_directions = int(s.integer("width_directions", 360,
      "headings over 180° for the minimum horizontal width", 4, 100000));
  return [width_directions](ExperimentContext& ctx) {
    ctx.run_trials(ctx.all_trials(), [&](const TrialSpec& t) { return measure(ctx.objects[t.object], width_directions); });
    using results::summarize;
    auto add = [&](const char* column, const char* stat) {
      const auto s = summarize(ctx.records, "all", column, stat);
      if (s.count > 0) ctx.summaries.push_back(s);  // e.g. no analytic volumes among YCB meshes
    };
    for (const char* stat : {"mean", "max"}) {
      add("volume_error_pct", stat);
      add("area_error_pct", stat);
      add("extent_error_mm", stat);
    }
    add("watertight", "fraction");
    add("load_ms", "mean");
    for (const auto& r : ctx.records) {
      if (r.status != "ok") continue;
      const std::string obj = r.text("object");
      ctx.summaries.push_back({obj, "volume_ml", "value", r.number("volume_ml"), 1});
      ctx.summaries.push_back({obj, "area_cm2", "value", r.number("area_cm2"), 1});
    }
    ctx.write_output("dataset.csv", results::to_csv(ctx.records, kColumns));
    ctx.write_output("dataset.md", markdown(ctx));
  };
}

}  // namespace

Experiment dataset_experiment() {
  return {"dataset", "load and normalize each object; report size, area, volume, watertightness, graspable width",
          false, prepare_dataset};
}

}  // namespace symgrasp::app
