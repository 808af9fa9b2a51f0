// symgrasp sim: a simulated Kinect v1 looking at household objects on a table (docs/CONVENTIONS.md §3). The
// scene holds meshes at table locations; an Embree ray caster renders depth, normals and object
// ids; sensor effects (structured-light noise, projector shadow, invalid edges and grazing
// pixels, holes) turn the render into what the sensor would return. Also the paper's synthetic
// `view: cut` protocol. Ground truth (object ids, clean depth) is for evaluation only.
// Units: metres, radians; depth is the camera-frame z (OpenCV camera frame), 0 = no return.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/core.hpp"

namespace symgrasp::sim {

// ---------------------------------------------------------------------------------------------
// Camera and scene (scene.cpp).

/// Kinect v1 depth camera. Defaults: the paper's authors' intrinsics; the structured-light
/// effects use the IR camera's focal length and the projector baseline (Khoshelham & Elberink
/// 2012: f ≈ 580 px, b ≈ 7.5 cm).
struct KinectCamera {
  Intrinsics intrinsics;            ///< 640 × 480, fx = fy = 525, cx = 320, cy = 240
  double disparity_focal = 580.0;   ///< px, IR camera focal length used for disparity
  double baseline = 0.075;          ///< m, projector offset along the camera's +x
  double min_range = 0.5;           ///< m, nearer returns are dropped
  double max_range = 4.0;           ///< m, farther returns are dropped
  Pose world_T_camera = default_world_T_camera();
  Vec3 projector_position() const { return world_T_camera * Vec3(baseline, 0.0, 0.0); }
};

/// The table: a slab whose top is z = 0 (docs/CONVENTIONS.md §3), metres, world frame.
struct Table {
  double x_min = -0.05, x_max = 0.75;  ///< near (robot) edge to far edge
  double y_min = -0.50, y_max = 0.50;
  double thickness = 0.03;
  Mesh mesh() const;  ///< closed box, top face at z = 0
};

/// One mesh in the scene, posed in the world.
struct SceneObject {
  std::string name;
  Mesh mesh;                             ///< object frame (resting on z = 0, centred in x-y)
  Pose world_T_object = Pose::Identity();
  bool clutter = false;                  ///< not the object under test
};

/// Objects on a table. Object ids in renders: -1 no hit, 0 the table, i + 1 for objects[i].
struct Scene {
  Table table;
  bool has_table = true;  ///< false for bare test scenes (walls, spheres)
  std::vector<SceneObject> objects;
  /// Places `mesh` (object frame) at `location` with its yaw; returns the object's index.
  std::size_t add(std::string name, Mesh mesh, const TableLocation& location, bool clutter = false);
};

// ---------------------------------------------------------------------------------------------
// Ray casting with Embree 3 (raycaster.cpp).

/// A noiseless render: per pixel depth, world-frame normal of the hit face and object id.
struct Render {
  Image<float> depth;                  ///< camera z, metres; 0 = no hit (range is not applied)
  Image<Eigen::Vector3f> normal;       ///< world-frame unit normal facing the camera; 0 = no hit
  Image<int> object_id;                ///< -1 no hit, 0 table, i + 1 = Scene::objects[i]
};

/// Embree BVH over a scene (a copy of its triangles). Queries are const and thread-safe.
class RayCaster {
 public:
  explicit RayCaster(const Scene& scene);
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// One ray per pixel centre, pixel (u, v) at image coordinates (u, v) as in OpenCV, in coherent 4 × 4 packets (rtcIntersect16), rows of tiles spread
  /// over TBB's threads (the caller's arena decides how many).
  Render render(const Intrinsics& K, const Pose& world_T_camera) const;
  /// For each i, whether the open segment from[i] → to[i] hits any surface (16-ray occlusion
  /// packets). Segment ends are pulled in by `epsilon` metres to skip their own surfaces.
  std::vector<char> occluded(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                             double epsilon = 1e-4) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------------------------
// Sensor effects (sensor.cpp). Each is switchable; every constant is a config key.

/// Axial noise model: exactly one at a time (both describe the same physics; never stack them).
/// The sensor's axial noise models (NoiseModel::model).
enum class NoiseKind { kDisparity, kNguyen, kNone };
/// "disparity", "nguyen", "none" (the config's `sensor.noise` values).
std::string NoiseKindToString(NoiseKind kind);
/// False (and `kind` untouched) for a name that is no noise model.
bool StringToNoiseKind(const std::string& name, NoiseKind* kind);

struct NoiseModel {
  /// kDisparity: Gaussian noise in disparity, then rounding to `subpixel` px, so that the total
  /// depth error has std σ_z = khoshelham_k · z² (Khoshelham & Elberink, Sensors 2012, fitted to
  /// already-quantized data: the Gaussian part is σ_g = √(σ_z² − Δz²/12), Δz the depth step of
  /// one subpixel). kNguyen: Gaussian σ_z(z, θ) and lateral σ_L(θ) of Nguyen, Izadi & Lovell,
  /// 3DIMPVT 2012. kNone: noiseless depth.
  NoiseKind model = NoiseKind::kDisparity;
  double khoshelham_k = 1.425e-3;  ///< 1/m: σ_z = k z² (Khoshelham & Elberink 2012, eq. 10 fit)
  double subpixel = 1.0 / 8.0;     ///< px: the Kinect's disparity resolution
  // Nguyen et al. 2012, eqs. 5–6 (z in metres, θ the angle between ray and surface normal):
  double nguyen_axial_a = 0.0012, nguyen_axial_b = 0.0019, nguyen_axial_z0 = 0.4;  ///< a + b (z − z0)² m
  double nguyen_angle_c = 0.0001;  ///< m·√m: + c θ² / (√z (π/2 − θ)²) for θ > 60°
  double nguyen_lateral_a = 0.8, nguyen_lateral_b = 0.035;  ///< σ_L = a + b θ / (π/2 − θ) px
};

/// Depth step of one disparity subpixel at depth z: Δz = z² / (f b) · subpixel (metres).
double disparity_depth_step(const NoiseModel& m, const KinectCamera& cam, double z);
/// The total axial std the model predicts at depth z and incidence θ (metres): k z² for
/// "disparity" (quantization included), σ_z(z, θ) for "nguyen", 0 for "none".
double expected_axial_sigma(const NoiseModel& m, const KinectCamera& cam, double z, double theta);
/// Gaussian part of the "disparity" noise, px: σ_g = √((k·f·b)² − subpixel²/12), so that with the
/// rounding to `subpixel` the total depth std is k·z² (the fit was made on quantized data).
double disparity_noise_px(const NoiseModel& m, const KinectCamera& cam);
/// Depth returned under the "disparity" model for true depth z (metres): disparity f·b/z plus
/// `sigma_px`·g (g a standard normal draw), rounded to `subpixel`, back to depth; 0 = no return.
double disparity_depth(const NoiseModel& m, const KinectCamera& cam, double z, double sigma_px, double g);
/// Lateral std in pixels ("nguyen" only; 0 otherwise).
double expected_lateral_sigma_px(const NoiseModel& m, double theta);

struct SensorOptions {
  NoiseModel noise;
  bool shadow = true;            ///< points the projector cannot see return no depth
  bool edges = true;             ///< drop pixels at depth discontinuities
  double edge_jump = 0.02;       ///< m: a 4-neighbour this much nearer or farther makes an edge
  bool grazing = true;           ///< drop pixels seen at grazing incidence
  double grazing_max_deg = 80.0; ///< incidence angle (ray vs normal) above which no return
  bool holes = true;             ///< random blobs of missing pixels ("holes and noise", paper §V-A)
  int hole_count = 20;           ///< blobs per frame
  double hole_radius_min = 1.5, hole_radius_max = 5.0;  ///< px, uniform
};

/// The incidence angle fed to Nguyen's model is capped at grazing_max_deg (at most 89°): its
/// terms diverge at 90°, and past the grazing limit the sensor returns nothing anyway.
double nguyen_theta_cap(const SensorOptions& o);

/// One simulated frame with its ground truth and what each effect removed.
struct SensorFrame {
  Image<float> depth;        ///< what the sensor returns (metres, 0 = invalid)
  Render clean;              ///< noiseless render (evaluation only)
  std::size_t valid_pixels = 0, shadowed = 0, edge_pixels = 0, grazing_pixels = 0, hole_pixels = 0,
              out_of_range = 0;
};

/// Renders and applies the sensor effects: render → shadow → noise → edges and grazing (from the
/// clean render) → holes → range. Deterministic for a given stream whatever the thread count.
SensorFrame simulate_frame(const RayCaster& caster, const KinectCamera& camera, const SensorOptions& options,
                           const RandomStream& rng);

// ---------------------------------------------------------------------------------------------
// The paper's `view: cut` protocol (cut.cpp).

struct CutOptions {
  double fraction = 0.30;          ///< share of the surface area kept, as one connected patch
  std::size_t samples = 60000;     ///< dense area-weighted surface samples the patch grows over
  double elevation_min_deg = 0.0, elevation_max_deg = 45.0;  ///< view direction above the table
  double distance = 1.0;           ///< m: noise applied as if seen from this far along the view
  std::size_t output_points = 0;   ///< 0: keep every patch sample; else subsample to this many
};

/// A partial cloud cut from a mesh, with what made it.
struct CutView {
  Cloud cloud;               ///< noisy patch points (mesh frame), without normals: re-estimate
                             ///< them from the noisy points (perception::view_from_cloud)
  Vec3 direction = Vec3::UnitX();  ///< unit direction from the object toward the viewpoint
  Vec3 viewpoint = Vec3::Zero();   ///< mesh frame: bounding-box centre + distance · direction
  Vec3 seed = Vec3::Zero();        ///< the surface point the patch grew from
  double area_fraction = 0;  ///< patch area / total area, before holes
  std::size_t patch_samples = 0, hole_samples = 0;  ///< samples in the patch; removed by holes
};

/// \brief The paper's synthetic partial view (§V-A): "cut out a partial point cloud representing
/// 30 % of the data and simulated Kinect-like noise by adding holes and noise".
///
/// Draws `options.samples` area-weighted surface samples, a view direction (azimuth uniform in
/// [0, 2π), elevation uniform in [elevation_min, elevation_max]), seeds the patch at the sample
/// farthest along that direction, and grows one connected patch over the samples' neighbourhood
/// graph in order of geodesic distance (Dijkstra) until it holds `fraction` of the area. Noise is
/// then applied along each point's ray from the viewpoint with its incidence angle, by `noise`
/// (for "disparity": Gaussian disparity noise and 1/8-px rounding at the point's depth), and
/// `holes.hole_count` blobs of `holes.hole_radius_*` pixels (converted to metres at each blob's
/// depth with `camera.intrinsics.fx`) are removed when `holes.holes` is set.
CutView cut_view(const Mesh& mesh, const CutOptions& options, const NoiseModel& noise,
                 const SensorOptions& holes, const KinectCamera& camera, RandomStream& rng);

}  // namespace symgrasp::sim
