// `bench complete`: completion of a cloud from a file (a real Kinect capture, another simulator),
// by a registered method. Without a depth image, the symmetry test projects into a virtual image
// seen from the viewpoint.
#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include "app/app.hpp"
#include "app/exit_codes.hpp"
#include "completion/extrusion/extrusion.hpp"
#include "completion/superquadric/superquadric.hpp"
#include "completion/surface/surface.hpp"
#include "completion/symmetry/symmetry.hpp"
#include "perception/perception.hpp"

namespace symgrasp::app {
namespace {

using results::Json;

Json vec_json(const Vec3& v) { return Json(Json::Array{v.x(), v.y(), v.z()}); }

Json superquadric_method(const View& view, const CompleteOptions& options, const fs::path& out) {
  Json params = Json::object();
  params["method"] = "superquadric";
  params["points"] = view.cloud.size();
  Stopwatch clock;
  std::vector<Vec3> input = view.cloud.points;
  if (options.symmetry) {
    const completion::SymmetryResult sym = completion::find_symmetry(view, {});
    Json s = Json::object();
    s["found"] = sym.found;
    s["plane_normal"] = vec_json(sym.plane.normal);
    s["plane_offset_m"] = sym.plane.offset;
    s["delta1_px"] = sym.delta1_px;
    s["delta2_m"] = sym.delta2;
    s["mirrored_points"] = sym.mirrored.size();
    s["ms"] = clock.elapsed_ms();
    params["symmetry"] = s;
    if (sym.found) input = sym.completed.points;
    else spdlog::warn("no symmetry plane passed the tests; fitting the observed points alone");
  }
  completion::SuperquadricOptions sq;
  sq.size_max = 1.5 * bounding_box(view.cloud.points).extents().maxCoeff();
  sq.table = view.table;
  const completion::SuperquadricFit fit = completion::fit_superquadric(input, sq);
  params["fit_ms"] = clock.elapsed_ms();
  Json shape = Json::object();
  shape["half_axes_m"] = vec_json(fit.shape.size);
  shape["e1"] = fit.shape.e1;
  shape["e2"] = fit.shape.e2;
  shape["centre_m"] = vec_json(fit.shape.world_T_sq.translation());
  const Eigen::Quaterniond q(fit.shape.world_T_sq.linear());
  shape["rotation_wxyz"] = Json(Json::Array{q.w(), q.x(), q.y(), q.z()});
  shape["cost"] = fit.cost;
  shape["iterations"] = fit.iterations;
  shape["converged"] = fit.converged;
  params["superquadric"] = shape;
  io::write_cloud_ply(completion::sample_superquadric(fit.shape, 5000), out / "completed.ply");
  io::write_mesh_ply(completion::mesh_superquadric(fit.shape, 64), out / "mesh.ply");
  return params;
}

Json extrusion_method(const View& view, const CompleteOptions&, const fs::path& out) {
  Json params = Json::object();
  params["method"] = "extrusion";
  params["points"] = view.cloud.size();
  completion::LinearOptions linear;
  linear.table = view.table;
  // The object stands on the plane below it (--up), as for the linear extrusion: walls continue
  // down to it and the upright axis is tried (RotationalOptions::table, table_start).
  completion::RotationalOptions rotational;
  rotational.table = view.table;
  RandomStream rng(StreamKey{1, "complete", "cloud", "-", 0, "extrusion"});
  Stopwatch clock;
  const completion::ExtrusionChoice choice = completion::choose_extrusion(view.cloud, rotational, linear, {}, rng);
  params["analysis_ms"] = clock.elapsed_ms();
  params["kind"] = choice.kind;
  params["rotational_score"] = choice.rotational_score;
  params["linear_score"] = choice.linear_score;
  if (choice.kind == "none")
    throw InputError("no extrusion explains the cloud (rotational " + std::to_string(choice.rotational_score) +
                     ", linear " + std::to_string(choice.linear_score) + " of the normals)");
  Mesh mesh;
  if (choice.kind == "rotational") {
    const auto& f = choice.rotational;
    params["axis_point_m"] = vec_json(f.axis.point);
    params["axis_direction"] = vec_json(f.axis.direction);
    Json profile = Json::array();
    for (const Vec2& p : f.profile) profile.push_back(Json(Json::Array{p.x(), p.y()}));
    params["profile_rh_m"] = profile;
    mesh = completion::lathe_mesh(f.axis, f.profile, 72);
  } else {
    const auto& f = choice.linear;
    params["axis_direction"] = vec_json(f.axis);
    params["profile_origin_m"] = vec_json(f.world_T_profile.translation());
    Json polygon = Json::array();
    for (const Vec2& p : f.polygon) polygon.push_back(Json(Json::Array{p.x(), p.y()}));
    params["profile_uv_m"] = polygon;
    params["extent_m"] = Json(Json::Array{f.w_min, f.w_max});
    mesh = completion::extrusion_mesh(f.world_T_profile, f.polygon, f.w_min, f.w_max);
  }
  io::write_cloud_ply(choice.completed, out / "completed.ply");
  io::write_mesh_ply(mesh, out / "mesh.ply");
  return params;
}

}  // namespace

const std::vector<CompletionMethod>& completion_methods() {
  static const std::vector<CompletionMethod> methods = {
      {"superquadric", "symmetry mirroring (Bohg et al. 2011) + superquadric fit (paper §III-A)", superquadric_method},
      {"extrusion", "rotational or linear extrusion, whichever explains the normals (paper §III-B)", extrusion_method},
  };
  return methods;
}

int complete_command(const CompleteOptions& options) {
  return run_verb([&] {
    const CompletionMethod* method = nullptr;
    std::string names;
    for (const auto& m : completion_methods()) {
      if (m.name == options.method) method = &m;
      names += (names.empty() ? "" : ", ") + m.name;
    }
    if (!method) throw InputError("--method '" + options.method + "' is not one of: " + names);
    if (options.up.norm() < 1e-9) throw InputError("--up must not be the zero vector");
    Cloud cloud = io::read_cloud(options.cloud);
    if (cloud.size() < 20)
      throw InputError(fmt::format("{}: {} points are too few to complete (at least 20 expected)",
                                   options.cloud.string(), cloud.size()));
    const View view = perception::view_from_cloud(cloud, options.viewpoint, options.up.normalized());
    fs::create_directories(options.out);
    Json params = method->run(view, options, options.out);
    params["cloud"] = options.cloud.string();
    params["viewpoint"] = Json(Json::Array{options.viewpoint.x(), options.viewpoint.y(), options.viewpoint.z()});
    params["up"] = Json(Json::Array{options.up.x(), options.up.y(), options.up.z()});
    params["revision"] = build_info().revision;
    write_file_atomic((options.out / "parameters.json").string(), params.dump() + "\n");
    spdlog::info("wrote {}/parameters.json, completed.ply, mesh.ply", options.out.string());
    return int(ExitCode::kOk);
  });
}

}  // namespace symgrasp::app
