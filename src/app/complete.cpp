// `bench complete`: the pipeline's completion of a cloud from a file (a real capture, another
// simulator) or of every object of a depth frame, with the same defaults as every experiment.
#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "app/app.hpp"
#include "app/exit_codes.hpp"
#include "app/sim_config.hpp"
#include "pipeline/pipeline.hpp"

namespace symgrasp::app {
namespace {

using results::Json;

Pose read_camera_pose(const fs::path& path) {
  const std::vector<double> v = read_number_file(path, 16, "--camera-pose " + path.string(), "16 numbers: the 4 x 4 world_T_camera, row by row");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[std::size_t(4 * r + c)];
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0 ||
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-12)
    throw InputError("--camera-pose " + path.string() + ": not a rigid transform (expected a rotation, a translation "
                     "and a last row 0 0 0 1)");
  Pose pose = Pose::Identity();
  pose.linear() = R;
  pose.translation() = m.topRightCorner<3, 1>();
  return pose;
}

/// The method the options name (with the legacy --symmetry switch).
pipeline::Method chosen_method(const CompleteOptions& options) {
  pipeline::Method method;
  if (!pipeline::StringToMethod(options.method, &method))
    throw InputError("--method '" + options.method + "' is not one of: " + pipeline::method_names());
  if (options.symmetry) {
    if (method == pipeline::Method::kSuperquadric && *options.symmetry) method = pipeline::Method::kSuperquadricSymmetry;
    else if (method == pipeline::Method::kSuperquadricSymmetry && !*options.symmetry) method = pipeline::Method::kSuperquadric;
  }
  return method;
}

/// The completion settings and perception options of `--config` (the experiments' sections), or
/// the defaults.
void read_settings(const CompleteOptions& options, pipeline::CompletionSpec& spec,
                   perception::PerceptionOptions& perception) {
  if (!options.config) return;
  read_complete_settings(io::ConfigSection::load_file(*options.config), spec, perception);
}

std::optional<Plane> given_table(const CompleteOptions& options) {
  if (options.table && options.table_file) throw InputError("--table and --table-file: give one of them");
  if (options.table) return pipeline::checked_table(*options.table, options.viewpoint, "--table");
  if (options.table_file) {
    const std::vector<double> v = read_number_file(*options.table_file, 4, "--table-file " + options.table_file->string(), "one line 'a b c d': the plane a x + b y + c z + d = 0");
    return pipeline::checked_table(Eigen::Vector4d(v[0], v[1], v[2], v[3]), options.viewpoint,
                                   "--table-file " + options.table_file->string());
  }
  return std::nullopt;
}

/// Writes parameters.json, completed.ply and mesh.ply of one completion into `dir`.
void write_completion(const pipeline::Completion& c, Json params, const fs::path& dir) {
  fs::create_directories(dir);
  const Json completion = pipeline::completion_json(c);
  for (const auto& [key, value] : completion.as_object()) params[key] = value;
  params["revision"] = build_info().revision;
  if (c.completed_shape()) {
    io::write_cloud_ply(c.completed, dir / "completed.ply");
    if (!c.mesh.empty()) io::write_mesh_ply(c.mesh, dir / "mesh.ply");
  }
  write_file_atomic((dir / "parameters.json").string(), params.dump() + "\n");
}

void log_outcome(const pipeline::Completion& c, const std::string& what) {
  if (c.status == pipeline::Status::kFailed) spdlog::error("{}: no completion: {}", what, c.reason);
  else if (c.status == pipeline::Status::kSuspect) spdlog::warn("{}: suspect completion: {}", what, c.reason);
  if (!c.table_known) spdlog::info("{}: no table given: no table constraint was applied", what);
}

/// One cloud completed into `dir`: its completion's outcome (InputError for a bad file or option).
/// `given` is the --table or --table-file plane in the cloud files' units (read once for all clouds).
pipeline::Completion complete_one_cloud(const CompleteOptions& options, const std::optional<Plane>& given,
                                        const fs::path& file, const fs::path& dir, const pipeline::CompletionSpec& spec,
                                        const perception::PerceptionOptions& perception) {
  // The viewpoint and the table are in the cloud's frame and units: converted with the points.
  io::CloudUnits units;
  units.automatic = options.units == "auto";
  units.viewpoint = options.viewpoint;
  if (!units.automatic) units.metres_per_unit = io::metres_per_unit(io::parse_length_unit(options.units));
  double scale = 1.0;
  const Cloud cloud = io::read_cloud(file, nullptr, units, &scale);
  const Vec3 viewpoint = options.viewpoint * scale;
  View view;
  pipeline::Completion c = complete_cloud(cloud, scale, options.viewpoint, given, options.up.value_or(Vec3::UnitZ()),
                                          spec, perception, file.string(), &view);
  Json params = Json::object();
  params["cloud"] = file.string();
  params["viewpoint"] = Json(Json::Array{viewpoint.x(), viewpoint.y(), viewpoint.z()});
  params["metres_per_unit"] = scale;
  const Vec3 up = view.up();
  params["up"] = Json(Json::Array{up.x(), up.y(), up.z()});
  write_completion(c, params, dir);
  log_outcome(c, file.string());
  spdlog::info("wrote {}/parameters.json{}", dir.string(),
               c.completed_shape() ? (c.mesh.empty() ? ", completed.ply" : ", completed.ply, mesh.ply") : "");
  return c;
}

/// The cloud files --cloud names: files as given, folders as their .ply, .pcd and .xyz files
/// (sorted; not their .txt, which a capture folder uses for table planes).
std::vector<fs::path> cloud_files(const std::vector<fs::path>& given) {
  std::vector<fs::path> files;
  for (const fs::path& g : given) {
    std::error_code ec;
    if (!fs::is_directory(g, ec)) {
      files.push_back(g);
      continue;
    }
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(g, ec)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file(ec) && (ext == ".ply" || ext == ".pcd" || ext == ".xyz")) found.push_back(e.path());
    }
    if (found.empty()) throw InputError("--cloud " + g.string() + ": the folder holds no .ply, .pcd or .xyz cloud");
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

int complete_clouds(const CompleteOptions& options, const pipeline::CompletionSpec& spec,
                    const perception::PerceptionOptions& perception) {
  if (options.up && !(options.up->allFinite() && options.up->norm() > 1e-12))
    throw InputError("--up must be a non-zero finite vector");
  const std::optional<Plane> table = given_table(options);  // bad input before any cloud is read
  const std::vector<fs::path> files = cloud_files(options.clouds);
  const bool single = files.size() == 1 && !fs::is_directory(options.clouds.front());
  if (single) {
    const pipeline::Completion c = complete_one_cloud(options, table, files.front(), options.out, spec, perception);
    return c.completed_shape() ? int(ExitCode::kOk) : int(ExitCode::kNoCompletion);
  }
  // Several: out/STEM/ each; two files must not share a folder.
  std::map<std::string, fs::path> folders;
  for (const fs::path& f : files) {
    const auto [it, fresh] = folders.emplace(io::safe_file_stem(f.stem().string()), f);
    if (!fresh)
      throw InputError(fmt::format("--cloud: '{}' and '{}' would write the same folder '{}': rename one",
                                   it->second.string(), f.string(), it->first));
  }
  Json listing = Json::array();
  bool bad_input = false, all_completed = true;
  for (const fs::path& f : files) {
    const std::string folder = io::safe_file_stem(f.stem().string());
    Json entry = Json::object();
    entry["cloud"] = f.string();
    entry["folder"] = folder;
    try {
      const pipeline::Completion c = complete_one_cloud(options, table, f, options.out / folder, spec, perception);
      entry["status"] = pipeline::StatusToString(c.status);
      entry["reason"] = c.reason;
      entry["total_ms"] = c.times.total_ms;
      all_completed = all_completed && c.completed_shape();
    } catch (const InputError& e) {
      spdlog::error("{}", e.what());
      entry["status"] = "failed";
      entry["reason"] = e.what();
      bad_input = true;
    }
    listing.push_back(entry);
  }
  fs::create_directories(options.out);
  write_file_atomic((options.out / "clouds.json").string(), listing.dump() + "\n");
  spdlog::info("{} clouds; wrote {}/clouds.json and a folder per cloud", files.size(), options.out.string());
  if (bad_input) return int(ExitCode::kBadInput);
  return all_completed ? int(ExitCode::kOk) : int(ExitCode::kNoCompletion);
}

Intrinsics scene_intrinsics(const CompleteOptions& options, const Image<float>& depth) {
  Intrinsics K;
  if (options.intrinsics.empty()) {
    if (depth.width != K.width || depth.height != K.height)
      throw InputError(fmt::format("--scene {}: a {} x {} image: give --intrinsics FX,FY,CX,CY (the defaults are the "
                                   "Kinect v1's 640 x 480)", options.scene->string(), depth.width, depth.height));
    return K;
  }
  if (options.intrinsics.size() != 4) throw InputError("--intrinsics: expected FX,FY,CX,CY");
  for (double v : options.intrinsics)
    if (!std::isfinite(v)) throw InputError("--intrinsics: the values must be finite");
  K.width = depth.width;
  K.height = depth.height;
  K.fx = options.intrinsics[0], K.fy = options.intrinsics[1], K.cx = options.intrinsics[2], K.cy = options.intrinsics[3];
  if (!(K.fx > 0 && K.fy > 0)) throw InputError("--intrinsics: FX and FY must be > 0 pixels");
  return K;
}

int complete_scene(const CompleteOptions& options, const pipeline::CompletionSpec& spec,
                   const perception::PerceptionOptions& perception) {
  if (options.table || options.table_file || options.up)
    throw InputError("--scene finds the table itself: --table, --table-file and --up are for --cloud");
  const Image<float> depth = io::read_depth_image(*options.scene);
  const Intrinsics K = scene_intrinsics(options, depth);
  const Pose world_T_camera = options.camera_pose ? read_camera_pose(*options.camera_pose) : Pose::Identity();
  perception::Perception seen;
  try {
    seen = pipeline::observe_frame(depth, K, world_T_camera, perception);
  } catch (const std::runtime_error& e) {
    spdlog::error("{}: {}", options.scene->string(), e.what());
    fs::create_directories(options.out);
    Json scene = Json::object();
    scene["scene"] = options.scene->string();
    scene["status"] = "failed";
    scene["reason"] = e.what();
    write_file_atomic((options.out / "scene.json").string(), scene.dump() + "\n");
    return int(ExitCode::kNoCompletion);
  }
  Json scene = Json::object();
  scene["scene"] = options.scene->string();
  const Plane& t = seen.table.plane;
  scene["table_plane"] = Json(Json::Array{t.normal.x(), t.normal.y(), t.normal.z(), t.offset});
  Json objects = Json::array();
  bool all_completed = !seen.objects.empty();
  for (std::size_t k = 0; k < seen.objects.size(); ++k) {
    const View& view = seen.objects[k].view;
    const pipeline::Completion c = pipeline::complete(view, view.table, spec);
    const std::string folder = fmt::format("object_{}", k);
    Json params = Json::object();
    params["scene"] = options.scene->string();
    params["object"] = k;
    const Vec3& centroid = seen.objects[k].centroid;
    params["centroid_m"] = Json(Json::Array{centroid.x(), centroid.y(), centroid.z()});
    write_completion(c, params, options.out / folder);
    log_outcome(c, options.scene->string() + " " + folder);
    objects.push_back(Json(Json::Object{{"folder", folder}, {"points", view.cloud.size()},
                                        {"status", pipeline::StatusToString(c.status)}, {"reason", c.reason}}));
    all_completed = all_completed && c.completed_shape();
  }
  scene["objects"] = objects;
  write_file_atomic((options.out / "scene.json").string(), scene.dump() + "\n");
  if (seen.objects.empty()) spdlog::error("{}: perception found no object above the table", options.scene->string());
  spdlog::info("{}: {} objects; wrote {}/scene.json and object_K/", options.scene->string(), seen.objects.size(),
               options.out.string());
  return all_completed ? int(ExitCode::kOk) : int(ExitCode::kNoCompletion);
}

}  // namespace

void read_complete_settings(const io::ConfigSection& config, pipeline::CompletionSpec& spec,
                            perception::PerceptionOptions& perception) {
  spec = pipeline::read_completion_spec(config);
  perception = read_perception(config);
  // An experiment's config may be given as it is: its other sections are not for this verb.
  for (const std::string& key : config.keys())
    if (key != "symmetry" && key != "superquadric" && key != "extrusion" && key != "perception") config.skip(key);
  config.check_no_unknown_keys();
}

pipeline::Completion complete_cloud(const Cloud& cloud, double metres_per_unit, const Vec3& viewpoint_in_units,
                                    const std::optional<Plane>& given, const Vec3& up,
                                    const pipeline::CompletionSpec& spec,
                                    const perception::PerceptionOptions& perception, const std::string& source,
                                    View* view_out) {
  // The viewpoint and the table are in the cloud's frame and units: converted with the points.
  const Vec3 viewpoint = viewpoint_in_units * metres_per_unit;
  std::optional<Plane> table = given;
  if (table) table->offset *= metres_per_unit;
  if (cloud.size() > 0) {
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& p : cloud.points) centroid += p;
    centroid /= double(cloud.size());
    const double d = (centroid - viewpoint).norm();
    if (d < 0.3 || d > 6.0)
      spdlog::warn("{}: the cloud's centre is {:.3g} m from the viewpoint, outside a depth sensor's range: check "
                   "--viewpoint and --units", source, d);
  }
  View view = pipeline::observe_cloud(cloud, viewpoint, table, up, perception.normal_neighbours);
  pipeline::Completion c = pipeline::complete(view, table, spec);
  if (view_out) *view_out = std::move(view);
  return c;
}

int complete_command(const CompleteOptions& options) {
  return run_verb([&] {
    if (options.clouds.empty() == !options.scene) throw InputError("give --cloud FILE (or several, or a folder) or --scene FILE");
    if (!options.viewpoint.allFinite()) throw InputError("--viewpoint must be finite");
    pipeline::CompletionSpec spec;
    perception::PerceptionOptions perception;
    read_settings(options, spec, perception);
    spec.method = chosen_method(options);
    spec.seed = options.seed;
    return options.scene ? complete_scene(options, spec, perception) : complete_clouds(options, spec, perception);
  });
}

}  // namespace symgrasp::app
