// symgrasp core: the value types every module speaks, the project's conventions in code, seeded
// random streams, errors and timers. Units: SI (metres, radians) everywhere inside; millimetres and
// milliseconds appear only in reports. Poses are named world_T_thing: they map thing -> world.
// See docs/CONVENTIONS.md for the rules these types encode.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace symgrasp {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Pose = Eigen::Isometry3d;  ///< world_T_thing: maps points of `thing` into the world frame.

// ---------------------------------------------------------------------------------------------
// Build information (generated at build time by cmake/WriteBuildInfo.cmake).

struct BuildInfo {
  std::string version;   ///< symgrasp version (project version in CMakeLists.txt)
  std::string revision;  ///< short git revision, "-dirty" appended for local changes, or "unknown"
  std::vector<std::pair<std::string, std::string>> libraries;  ///< name, version found at build
};
const BuildInfo& build_info();

// ---------------------------------------------------------------------------------------------
// Errors. The exit-code convention (docs/CONVENTIONS.md): 0 ok, 1 internal error, 2 bad input,
// 3 a regression check failed, 4 no completion.

/// 4: `bench complete` could not complete the cloud (the method failed on it; not an error of
/// the input's form).
enum class ExitCode : int { kOk = 0, kInternal = 1, kBadInput = 2, kRegression = 3, kNoCompletion = 4 };

/// Bad user input: a config, mesh, cloud or option that is wrong. The message names the file, key
/// or value and says what was expected. Maps to exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------
// Geometry value types.

/// Triangle mesh, vertices in metres in the frame named by its owner; faces index `vertices`,
/// counter-clockwise seen from outside (outward normals by the right-hand rule).
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> faces;
  bool empty() const { return faces.empty(); }
};

/// Point cloud with optional per-point unit normals (normals empty, or one per point).
struct Cloud {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
  std::size_t size() const { return points.size(); }
  bool has_normals() const { return !points.empty() && normals.size() == points.size(); }
};

/// Axis-aligned box; empty (min > max) until a point is added.
struct Box3 {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Vec3& p) { min = min.cwiseMin(p); max = max.cwiseMax(p); }
  bool valid() const { return (min.array() <= max.array()).all(); }
  Vec3 extents() const { return valid() ? Vec3(max - min) : Vec3::Zero(); }
  Vec3 center() const { return 0.5 * (min + max); }
};

/// Plane n·x + d = 0 with unit normal n.
struct Plane {
  Vec3 normal = Vec3::UnitZ();
  double offset = 0.0;
  double signed_distance(const Vec3& p) const { return normal.dot(p) + offset; }
};

/// Infinite line through `point` along unit `direction`.
struct Line {
  Vec3 point = Vec3::Zero();
  Vec3 direction = Vec3::UnitZ();
  double distance(const Vec3& p) const { return (p - point).cross(direction).norm(); }
};

// ---------------------------------------------------------------------------------------------
// Mesh measurements (mesh_measures.cpp).

Box3 bounding_box(const std::vector<Vec3>& points);
/// `count` of `points` at evenly spaced indices (⌊i·n/count⌋), in order: a cloud thinned keeping
/// its own density; all of them when n <= count.
std::vector<Vec3> evenly_spaced(const std::vector<Vec3>& points, std::size_t count);
double surface_area(const Mesh& mesh);  ///< m²
/// Signed volume by the divergence theorem, m³; positive for a closed outward-oriented mesh.
double signed_volume(const Mesh& mesh);
/// Applies `T` to every vertex.
Mesh transformed(const Mesh& mesh, const Pose& T);

/// Edge topology of a mesh: how many edges are shared by 1, 2 or more faces and whether the
/// two faces of every shared edge traverse it in opposite directions (consistent orientation).
struct MeshTopology {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::size_t boundary_edges = 0;      ///< edges used by one face
  std::size_t non_manifold_edges = 0;  ///< edges used by three or more faces
  std::size_t misoriented_edges = 0;   ///< two-face edges traversed the same way by both faces
  bool watertight() const { return faces > 0 && boundary_edges == 0 && non_manifold_edges == 0; }
  bool oriented() const { return misoriented_edges == 0; }
  long euler_characteristic() const {
    return static_cast<long>(vertices) - static_cast<long>(edges) + static_cast<long>(faces);
  }
};
/// Topology over the vertices that faces use. Weld first (weld_vertices) for scanned meshes.
MeshTopology mesh_topology(const Mesh& mesh);

/// Merges vertices closer than `tolerance` (metres; 0 merges bit-identical positions only) unless
/// an edge joins them, drops faces that became degenerate and vertices no face uses. Importers
/// split vertices along UV seams; topology tests are meaningless before this. Returns the number
/// of vertices merged.
std::size_t weld_vertices(Mesh& mesh, double tolerance);

/// Smallest width of the mesh's footprint over horizontal directions (the minimum caliper width
/// of the projection onto the x-y plane), metres: the jaw opening a side grasp across the body
/// needs. `directions` is the number of headings tried over 180°.
double min_horizontal_width(const Mesh& mesh, int directions = 360);

// ---------------------------------------------------------------------------------------------
// Procedural shapes (shapes.cpp). Closed, outward-oriented meshes with exactly known geometry.

/// Icosphere of `radius` metres centred at the origin; 20·4^subdivisions faces, vertices on the
/// sphere (so facets lie inside it).
Mesh make_icosphere(double radius, int subdivisions);

/// Solid of revolution about +z of a closed profile polygon in the (r, z) half-plane, r >= 0.
/// Vertices with r = 0 are poles. The polygon is traversed counter-clockwise in (r, z) (outer
/// wall upward), and may include inner walls (a mug, a hollow roll). `segments` around the axis.
Mesh make_revolved_profile(const std::vector<Vec2>& profile_rz, int segments);

/// Prism: a simple polygon in the (u, v) plane, counter-clockwise, extruded along +w from 0 to
/// `length`; (u, v, w) = (x, y, z).
Mesh make_extruded_polygon(const std::vector<Vec2>& polygon_uv, double length);

/// Exact volume of the solid of revolution of a closed (r, z) polygon (Pappus), m³.
double revolved_profile_volume(const std::vector<Vec2>& profile_rz);
/// Exact lateral + cap area of that solid (sum of frustum bands), m².
double revolved_profile_area(const std::vector<Vec2>& profile_rz);
/// Signed area of a 2-D polygon (positive when counter-clockwise), m².
double polygon_area(const std::vector<Vec2>& polygon);
double polygon_perimeter(const std::vector<Vec2>& polygon);

// ---------------------------------------------------------------------------------------------
// Images and the View: what the sensor hands to completion (docs/CONVENTIONS.md §4).

/// Row-major image, (u, v) = (column, row) with v growing downward (OpenCV convention).
template <typename T>
struct Image {
  int width = 0, height = 0;
  std::vector<T> pixels;
  Image() = default;
  Image(int w, int h, T fill = T{}) : width(w), height(h), pixels(std::size_t(w) * h, fill) {}
  T& at(int u, int v) { return pixels[std::size_t(v) * width + u]; }
  const T& at(int u, int v) const { return pixels[std::size_t(v) * width + u]; }
  bool contains(int u, int v) const { return u >= 0 && v >= 0 && u < width && v < height; }
  bool empty() const { return pixels.empty(); }
};

/// Pinhole intrinsics in pixels; camera frame x right, y down, z forward (OpenCV).
struct Intrinsics {
  int width = 640, height = 480;
  double fx = 525.0, fy = 525.0, cx = 320.0, cy = 240.0;
  /// Pixel of a camera-frame point (z > 0).
  Vec2 project(const Vec3& p_camera) const {
    return {fx * p_camera.x() / p_camera.z() + cx, fy * p_camera.y() / p_camera.z() + cy};
  }
  /// Camera-frame point at depth z (metres, along the optical axis) behind pixel (u, v).
  Vec3 back_project(double u, double v, double z) const {
    return {(u - cx) / fx * z, (v - cy) / fy * z, z};
  }
};

/// One object seen from one camera: everything completion may use. Completion code reads Views
/// and never the simulator; only evaluation and grasp execution see ground truth.
struct View {
  Image<float> depth;            ///< metres along the optical axis; 0 = no return
  Image<std::uint8_t> mask;      ///< 255 where the pixel belongs to this object, else 0
  Intrinsics intrinsics;         ///< of `depth` and `mask`
  Pose world_T_camera = Pose::Identity();
  Cloud cloud;                   ///< the object's points (world frame) with normals toward the camera
  Plane table{Vec3::UnitZ(), 0.0};  ///< supporting plane as perceived, normal pointing up
  Vec3 viewpoint() const { return world_T_camera.translation(); }
  Vec3 up() const { return table.normal; }
  bool has_image() const { return !depth.empty(); }
};

// ---------------------------------------------------------------------------------------------
// The table, the robot and the camera: the world's fixed layout (conventions.cpp, documented in
// docs/CONVENTIONS.md). World: origin on the table top at the middle of its near (robot-side)
// edge, +x away from the robot, +y to the robot's left, +z up; table top z = 0.

/// A named place on the table: grid cell "A1".."D5", or a Table I placement "P1".."P5".
struct TableLocation {
  std::string name;
  Vec2 xy;             ///< object centre on the table, metres (world)
  double yaw = 0.0;    ///< object rotation about +z, radians
};

struct TableGrid {
  static constexpr int kRows = 4;           ///< A..D, A nearest the robot
  static constexpr int kColumns = 5;        ///< 1..5, 1 on the robot's left (+y)
  static constexpr double kPitch = 0.10;    ///< metres between cell centres
  static constexpr double kRowA_x = 0.15;   ///< x of row A's centres
  static constexpr double kColumn3_y = 0.0; ///< y of column 3's centres
};

/// Every named location: A1..D5 then P1..P5.
const std::vector<TableLocation>& table_locations();
/// The location called `name` (case-sensitive); throws InputError listing the valid names.
TableLocation table_location(const std::string& name);

/// Default pose of the Kinect on the robot's head, looking down at grid cell C3.
Pose default_world_T_camera();
/// Pose of the arm's base frame (shoulder centre, axes parallel to the world's).
Pose default_world_T_arm_base();
/// A camera pose at `eye` looking at `target` with the image's "up" as close to +z as possible.
Pose look_at(const Vec3& eye, const Vec3& target);

// ---------------------------------------------------------------------------------------------
// Seeded random streams (rng.cpp). Every random draw comes from a stream keyed by
// (seed, experiment, object, location, trial, stage): the same key gives the same sequence
// whatever the call order or thread. Philox4x32-10 (Salmon et al., "Parallel random numbers:
// as easy as 1, 2, 3", SC 2011) plus the project's own uniform and Gaussian transforms, because
// the standard library's distributions differ between implementations.

struct StreamKey {
  std::uint64_t seed = 0;
  std::string experiment, object, location;
  std::int64_t trial = 0;
  std::string stage;
};

/// One Philox4x32-10 block: 4 outputs for a 128-bit counter and 64-bit key.
std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> counter,
                                           std::array<std::uint32_t, 2> key);

class RandomStream {
 public:
  explicit RandomStream(const StreamKey& key);
  std::uint32_t next_u32();
  std::uint64_t next_u64();
  double uniform();                           ///< [0, 1), 53 random bits
  double uniform(double lo, double hi);       ///< [lo, hi)
  std::uint64_t uniform_int(std::uint64_t n); ///< [0, n), unbiased (rejection)
  double gaussian();                          ///< standard normal (Box–Muller)
  double gaussian(double mean, double stddev) { return mean + stddev * gaussian(); }
  Vec3 unit_vector();                         ///< uniform on the sphere
  /// An independent stream derived from this stream's key and `index` (not its position):
  /// lets parallel loops draw per row or per item and stay identical whatever the threads.
  RandomStream substream(std::uint64_t index) const;

 private:
  std::array<std::uint32_t, 2> key_;
  std::uint64_t identity_hi_;  // second 64 bits of the stream identity, in the counter
  std::uint64_t block_ = 0;
  std::array<std::uint32_t, 4> buffer_{};
  int used_ = 4;
  std::optional<double> spare_gaussian_;
};

// ---------------------------------------------------------------------------------------------
// Files (files.cpp).

/// Writes `content` to `path` through a temporary file in the same folder (`path` + ".tmpPID.N")
/// and a rename, so that a killed run never leaves a half-written file. Creates missing parent
/// folders. On any failure the temporary is removed and an InputError names the path with the
/// system's reason ("cannot write F: No space left on device"): a full disk or an unwritable
/// folder is the user's to fix (exit 2).
void write_file_atomic(const std::string& path, const std::string& content);
/// Appends `content` to `path` (created if missing) in one write, checked to the last byte and
/// flushed to the disk (fdatasync) before it returns; InputError with the system's reason otherwise.
void append_file(const std::string& path, const std::string& content);
/// True for the names write_file_atomic gives its temporaries (what `--resume` clears away).
bool is_temporary_file(const std::string& name);

// ---------------------------------------------------------------------------------------------
// Timing: the algorithm alone, steady clock, milliseconds in reports.

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  void restart() { start_ = std::chrono::steady_clock::now(); }
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace symgrasp
