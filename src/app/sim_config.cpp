// Config readers for the simulated sensor, shared by every experiment that renders views.
#include "app/sim_config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

namespace symgrasp::app {

sim::KinectCamera read_camera(const io::ConfigSection& config) {
  const io::ConfigSection c = config.section("camera", "the Kinect v1 depth camera");
  sim::KinectCamera cam;
  Intrinsics& K = cam.intrinsics;
  K.width = int(c.integer("width", 640, "image width, px", 16, io::kMaxDepthImageSide));
  K.height = int(c.integer("height", 480, "image height, px", 16, io::kMaxDepthImageSide));
  K.fx = c.number("fx", 525.0, "focal length x, px (the paper's authors' value)", 1.0, 1e5);
  K.fy = c.number("fy", 525.0, "focal length y, px", 1.0, 1e5);
  K.cx = c.number("cx", 320.0, "principal point x, px", 0.0, 8192.0);
  K.cy = c.number("cy", 240.0, "principal point y, px", 0.0, 8192.0);
  cam.disparity_focal = c.number("disparity_focal", 580.0, "IR camera focal length for disparity, px", 1.0, 1e5);
  cam.baseline = c.number("baseline", 0.075, "projector baseline along the camera's +x, m", 0.0, 1.0);
  cam.min_range = c.number("min_range", 0.5, "nearest valid depth, m", 0.0, 100.0);
  cam.max_range = c.number("max_range", 4.0, "farthest valid depth, m", 0.0, 100.0);
  if (cam.min_range >= cam.max_range) c.fail("max_range", "must exceed min_range");
  const Pose def = default_world_T_camera();
  const Vec3 eye0 = def.translation();
  const auto position = c.numbers("position", {eye0.x(), eye0.y(), eye0.z()}, "camera position, world frame, m");
  const auto target = c.numbers("look_at", {0.35, 0.0, 0.0}, "point the optical axis goes through, world, m");
  if (position.size() != 3) c.fail("position", "expected [x, y, z]");
  if (target.size() != 3) c.fail("look_at", "expected [x, y, z]");
  const Vec3 eye(position[0], position[1], position[2]), at(target[0], target[1], target[2]);
  // A sensor beyond 100 m sees nothing of a table scene (and Embree's ray bounds give out far
  // before floating point does).
  constexpr double kMaxDistance = 100.0;
  if (eye.norm() > kMaxDistance) c.fail("position", fmt::format("is {:.3g} m from the table's origin (at most {} m)", eye.norm(), kMaxDistance));
  if (at.norm() > kMaxDistance) c.fail("look_at", fmt::format("is {:.3g} m from the table's origin (at most {} m)", at.norm(), kMaxDistance));
  if ((at - eye).norm() < 1e-6) c.fail("look_at", "must differ from position");
  cam.world_T_camera = look_at(eye, at);
  return cam;
}

sim::SensorOptions read_sensor(const io::ConfigSection& config) {
  const io::ConfigSection s = config.section("sensor", "Kinect sensor effects");
  sim::SensorOptions o;
  sim::NoiseModel& n = o.noise;
  StringToNoiseKind(s.string("noise", sim::NoiseKindToString(n.model), "axial noise model: disparity (Khoshelham & "
                             "Elberink 2012), nguyen (Nguyen et al. 2012) or none", {"disparity", "nguyen", "none"}),
                    &n.model);
  n.khoshelham_k = s.number("khoshelham_k", n.khoshelham_k, "sigma_z = k z^2 (1/m), Khoshelham & Elberink 2012", 0.0, 1.0);
  n.subpixel = s.number("subpixel", n.subpixel, "disparity resolution, px (1/8 for the Kinect)", 1e-4, 10.0);
  n.nguyen_axial_a = s.number("nguyen_axial_a", n.nguyen_axial_a, "Nguyen 2012: sigma_z = a + b (z - z0)^2, a in m", 0.0, 1.0);
  n.nguyen_axial_b = s.number("nguyen_axial_b", n.nguyen_axial_b, "Nguyen 2012: b in 1/m", 0.0, 1.0);
  n.nguyen_axial_z0 = s.number("nguyen_axial_z0", n.nguyen_axial_z0, "Nguyen 2012: z0 in m", 0.0, 10.0);
  n.nguyen_angle_c = s.number("nguyen_angle_c", n.nguyen_angle_c, "Nguyen 2012: angular term for theta > 60 deg", 0.0, 1.0);
  n.nguyen_lateral_a = s.number("nguyen_lateral_a", n.nguyen_lateral_a, "Nguyen 2012: sigma_L = a + b theta/(pi/2 - theta), a in px", 0.0, 100.0);
  n.nguyen_lateral_b = s.number("nguyen_lateral_b", n.nguyen_lateral_b, "Nguyen 2012: b in px", 0.0, 100.0);
  o.shadow = s.boolean("shadow", true, "projector shadow: points the projector cannot see return no depth");
  o.edges = s.boolean("edges", true, "drop pixels at depth discontinuities");
  o.edge_jump = s.number("edge_jump", o.edge_jump, "depth jump to a 4-neighbour that makes an edge, m", 0.0, 10.0);
  o.grazing = s.boolean("grazing", true, "drop pixels seen at grazing incidence");
  o.grazing_max_deg = s.number("grazing_max_deg", o.grazing_max_deg, "incidence angle above which no return, deg", 0.0, 90.0);
  o.holes = s.boolean("holes", true, "random blobs of missing pixels");
  o.hole_count = int(s.integer("hole_count", o.hole_count, "blobs per frame (or per cut view)", 0, 100000));
  o.hole_radius_min = s.number("hole_radius_min", o.hole_radius_min, "smallest blob radius, px", 0.0, 1000.0);
  o.hole_radius_max = s.number("hole_radius_max", o.hole_radius_max, "largest blob radius, px", 0.0, 1000.0);
  if (o.hole_radius_min > o.hole_radius_max) s.fail("hole_radius_max", "must be at least hole_radius_min");
  return o;
}

sim::CutOptions read_cut(const io::ConfigSection& config) {
  const io::ConfigSection c = config.section("cut", "the paper's view: cut protocol");
  sim::CutOptions o;
  o.fraction = c.number("fraction", o.fraction, "share of the surface area kept, one connected patch", 0.01, 1.0);
  o.samples = std::size_t(c.integer("samples", long(o.samples), "dense area-weighted samples the patch grows over", 100, 10000000));
  o.elevation_min_deg = c.number("elevation_min_deg", o.elevation_min_deg, "lowest view elevation, deg", -90.0, 90.0);
  o.elevation_max_deg = c.number("elevation_max_deg", o.elevation_max_deg, "highest view elevation, deg", -90.0, 90.0);
  if (o.elevation_min_deg > o.elevation_max_deg) c.fail("elevation_max_deg", "must be at least elevation_min_deg");
  o.distance = c.number("distance", o.distance, "noise applied as if seen from this far, m", 0.05, 10.0);
  o.output_points = std::size_t(c.integer("output_points", 0, "subsample the cut to this many points (0: keep all)", 0, 10000000));
  return o;
}

int read_normal_neighbours(const io::ConfigSection& perception) {
  const std::string doc = "k nearest neighbours for normals: auto (from each cloud's spacing and noise) or a number 3-1000";
  if (perception.string("normal_neighbours", "auto", doc) == "auto") return perception::kNeighboursFromCloud;
  return int(perception.integer("normal_neighbours", 20, doc, 3, 1000));
}

perception::PerceptionOptions read_perception(const io::ConfigSection& config) {
  const io::ConfigSection p = config.section("perception", "table plane, clusters and normals (PCL)");
  perception::PerceptionOptions o;
  o.table_inlier_threshold = p.number("table_inlier_threshold", o.table_inlier_threshold, "RANSAC plane inlier distance, m", 1e-5, 1.0);
  o.table_max_iterations = int(p.integer("table_max_iterations", o.table_max_iterations, "RANSAC iterations", 1, 10000000));
  o.object_min_height = p.number("object_min_height", o.object_min_height, "object points start this far above the table, m", 0.0, 1.0);
  o.object_max_height = p.number("object_max_height", o.object_max_height, "and end this far above it, m", 0.0, 10.0);
  o.cluster_tolerance = p.number("cluster_tolerance", o.cluster_tolerance, "Euclidean cluster distance, m", 1e-5, 1.0);
  o.cluster_min_points = int(p.integer("cluster_min_points", o.cluster_min_points, "smallest cluster kept", 1, 100000000));
  o.normal_neighbours = read_normal_neighbours(p);
  o.voxel_size = p.number("voxel_size", o.voxel_size, "voxel downsampling of object clouds, m (0: none)", 0.0, 1.0);
  return o;
}

std::vector<double> read_number_file(const fs::path& path, std::size_t count, const std::string& what,
                                     const std::string& expected) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(what + ": not a regular file");
  if (fs::file_size(path, ec) > 4096) throw InputError(what + ": larger than 4096 bytes (expected " + expected + ")");
  std::ifstream in(path);
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(x))
      throw InputError(fmt::format("{}: '{}' is not a finite number (expected {})", what, token, expected));
    v.push_back(x);
  }
  if (v.size() != count)
    throw InputError(fmt::format("{}: {} numbers (expected {})", what, v.size(), expected));
  return v;
}

std::string trial_stem(const ExperimentContext& ctx, const TrialSpec& t) {
  return fmt::format("{}_{}_t{}", ctx.objects[t.object].spec.file_stem(), t.location, t.trial);
}

FrameOutputs read_frame_outputs(const io::ConfigSection& config) {
  const io::ConfigSection out = config.section("outputs", "which files each trial writes");
  FrameOutputs o;
  o.write = out.boolean("inputs", o.write, "each trial's input to the completion: frames/ (depth TIFF and camera "
                        "pose) or views/ (cloud, table, viewpoint), for bench complete --scene or --cloud");
  return o;
}

namespace {
std::string pose_text(const Pose& T) {
  std::string text;
  const Eigen::Matrix4d m = T.matrix();
  for (int r = 0; r < 4; ++r) text += fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}\n", m(r, 0), m(r, 1), m(r, 2), m(r, 3));
  return text;
}
}  // namespace

void write_frame(ExperimentContext& ctx, const std::string& stem, const Image<float>& depth, const sim::KinectCamera& camera) {
  io::write_depth_tiff(depth, ctx.out_dir() / "frames" / (stem + "_depth.tiff"));
  write_file_atomic((ctx.out_dir() / "frames" / (stem + "_camera.txt")).string(), pose_text(camera.world_T_camera));
}

void write_view(ExperimentContext& ctx, const std::string& stem, const View& view) {
  io::write_cloud_ply(view.cloud, ctx.out_dir() / "views" / (stem + ".ply"), io::PlyPrecision::kDouble);
  const Plane& t = view.table;
  write_file_atomic((ctx.out_dir() / "views" / (stem + "_table.txt")).string(),
                    fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}\n", t.normal.x(), t.normal.y(), t.normal.z(), t.offset));
  const Vec3 v = view.viewpoint();
  write_file_atomic((ctx.out_dir() / "views" / (stem + "_viewpoint.txt")).string(),
                    fmt::format("{:.17g},{:.17g},{:.17g}\n", v.x(), v.y(), v.z()));
}

const View* object_view(const perception::Perception& seen, const Image<int>& object_id, int id) {
  const View* best = nullptr;
  std::size_t best_overlap = 0;
  for (const auto& o : seen.objects) {
    std::size_t overlap = 0;
    for (std::size_t i = 0; i < o.view.mask.pixels.size(); ++i) overlap += o.view.mask.pixels[i] && object_id.pixels[i] == id;
    if (overlap > best_overlap) best_overlap = overlap, best = &o.view;
  }
  return best;
}

std::vector<ClutterSpec> read_clutter(const io::ConfigSection& config) {
  std::vector<ClutterSpec> out;
  for (const auto& item : config.list("clutter", "other objects on the table: {object: dataset/name, location: C4, yaw_deg: 0}")) {
    if (item.scalar()) item.fail("", "expected a mapping {object, location, yaw_deg}");
    ClutterSpec c;
    c.object = item.required_string("object", "dataset reference of the clutter object");
    const std::string loc = item.required_string("location", "table location of the clutter object");
    try {
      c.location = table_location(loc);
    } catch (const InputError& e) {
      item.fail("location", e.what());
    }
    c.location.yaw = item.number("yaw_deg", 0.0, "yaw about +z, deg", -360.0, 360.0) * kPi / 180.0;
    out.push_back(c);
  }
  return out;
}

std::vector<LoadedObject> load_clutter(const std::vector<ClutterSpec>& clutter, const ObjectResolver& resolver,
                                       const fs::path& mesh_cache) {
  std::vector<LoadedObject> out;
  for (const ClutterSpec& c : clutter) {
    const auto specs = resolver.resolve(c.object);
    if (specs.size() != 1) throw InputError("clutter object '" + c.object + "' must name one object");
    LoadedObject o;
    o.spec = specs[0];
    o.mesh = io::load_object_mesh(o.spec, mesh_cache);
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace symgrasp::app
