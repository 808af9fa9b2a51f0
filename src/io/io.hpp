// symgrasp io: mesh import and normalization (assimp), mesh export, strict YAML configs with
// file:line:column errors, and the object datasets (procedural household objects, YCB manifest).
// Every function that reads a user's file throws InputError naming that file on bad input.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/core.hpp"

namespace symgrasp::io {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Meshes (mesh_import.cpp, mesh_export.cpp).

/// Length unit of a mesh file. `kAuto` guesses metres or millimetres from the size (household
/// objects are 2–60 cm: a largest extent of at least 2 units is read as millimetres) and warns.
enum class LengthUnit { kAuto, kMillimetre, kCentimetre, kMetre };
LengthUnit parse_length_unit(const std::string& text);  ///< "auto" | "mm" | "cm" | "m"
double metres_per_unit(LengthUnit unit);                 ///< 0.001, 0.01, 1; not for kAuto
std::string to_string(LengthUnit unit);

/// How to bring an imported mesh into the object frame (docs/CONVENTIONS.md §6).
struct MeshImportOptions {
  LengthUnit units = LengthUnit::kAuto;  ///< unit of the file's coordinates
  /// Axis of the file that points up: "x", "y", "z", "-x", "-y", "-z", or "auto" = "y" for glTF
  /// and Collada (Y-up by specification, and assimp converts Collada to Y-up), "z" otherwise.
  std::string up = "auto";
  /// If > 0, uniform rescale so that the largest extent becomes this many metres.
  double scale_to_max_extent = 0.0;
  /// Vertex weld tolerance in metres after unit conversion (0: bit-identical positions only).
  double weld_tolerance = 0.0;
};

/// A mesh in its object frame: resting on z = 0, centred in x-y (bounding-box centre), z up,
/// metres. `object_T_file` (with `scale`) maps file coordinates into that frame:
/// p_object = object_T_file * (scale * p_file).
struct NormalizedMesh {
  Mesh mesh;
  double scale = 1.0;                   ///< metres per file unit, times any rescale
  Pose object_T_file = Pose::Identity();
  LengthUnit units_used = LengthUnit::kMetre;
  std::size_t welded_vertices = 0;      ///< vertices merged by the weld
  std::size_t dropped_faces = 0;        ///< faces whose corners the weld merged, removed
  std::vector<std::string> warnings;    ///< valid but unusual input, for the log and the record
};

/// What the structural pre-check (check_mesh_file) found in a mesh file.
struct MeshFileCheck {
  std::string format;          ///< "ply ascii", "ply binary_little_endian", "obj", "stl binary", "off", ...; "" = not checked
  std::size_t vertices = 0;    ///< as the file declares them
  std::size_t faces = 0;       ///< polygons as written
  Mesh geometry;               ///< fan-triangulated file coordinates, only when asked for (keep_geometry)
};

/// True for the formats check_mesh_file parses: .ply, .obj, .stl, .off (any case).
bool mesh_format_is_checked(const std::string& extension);

/// Structural pre-check of a mesh file's bytes before assimp sees them (docs/CONVENTIONS.md §6): Debian's
/// assimp 5.2.5 crashes, aborts or loops forever on malformed PLY files and silently clamps bad
/// OBJ/OFF indices. PLY (ascii and binary, either byte order), OBJ, STL (ascii and binary) and OFF
/// are parsed completely: header, every count against the bytes present, every number, every
/// face index against the vertex count. Loops are bounded by the bytes present, never by counts
/// the file announces. Other extensions are not checked (format ""). Throws InputError naming
/// `source` (and the line, for text) at the first problem.
MeshFileCheck check_mesh_file(std::string_view bytes, const std::string& extension, const std::string& source,
                              bool keep_geometry = false);

/// Reads any format assimp supports (OBJ, STL, PLY, DAE, glTF/GLB, OFF, ...), flattens the
/// scene graph, triangulates. PLY, OBJ, STL and OFF go through import_mesh_bytes. Throws
/// InputError naming `path` when it is missing, not a regular file, empty, unsupported, malformed,
/// or holds no triangles, and on NaN/Inf coordinates.
Mesh import_mesh(const fs::path& path);
/// import_mesh of a pre-checked format (.ply .obj .stl .off) from its bytes: check_mesh_file, then
/// assimp on those bytes with no file system at all (an OBJ's 'mtllib' material libraries are
/// not read: geometry only). `source` names the input in errors.
Mesh import_mesh_bytes(std::string bytes, const std::string& extension, const std::string& source);

/// True for the formats check_scene_file parses: .gltf, .glb, .dae (any case).
bool scene_format_is_checked(const std::string& extension);
/// \brief Structural pre-check of a glTF 2.0 (.gltf JSON or .glb) or Collada (.dae) file before the
/// isolated importer reads it. glTF: the GLB header and chunks, every buffer's bytes present (the
/// BIN chunk, a base64 data URI, or a regular file inside `folder` of at most `max_bytes`), buffer
/// views inside their buffers, accessors inside their views (offset + stride·(count − 1) + element
/// size), attribute and index accessors that exist, every index below the POSITION count; sparse
/// accessors are refused. Collada (pugixml): arrays whose count matches their values, all finite;
/// accessors inside their arrays; every primitive index a whole number below the largest accessor
/// count, and as many indices as the counts announce. InputError naming `source` and the element.
void check_scene_file(std::string_view bytes, const std::string& extension, const std::string& source,
                      const fs::path& folder, std::uintmax_t max_bytes);

/// Limits of a mesh import. Defaults documented here; the environment overrides them
/// (SYMGRASP_MAX_FILE_BYTES, SYMGRASP_IMPORT_MEMORY_BYTES, SYMGRASP_IMPORT_SECONDS).
struct ImportLimits {
  /// Largest mesh file, and largest file a mesh may refer to (glTF buffers, ...), bytes. 256 MiB.
  std::uintmax_t max_file_bytes = std::uintmax_t(256) << 20;
  /// Address space of the importer process (RLIMIT_AS), bytes. 2 GiB (not applied under ASan).
  std::uintmax_t memory_bytes = std::uintmax_t(2) << 30;
  double cpu_seconds = 30.0;   ///< CPU time of the importer process (RLIMIT_CPU), s. 30.
  double wall_seconds = 30.0;  ///< wall-clock time before the importer is killed, s. 30.
  /// Test hook of the helper: "crash", "abort", "hang", "allocate" or "spin" (tests only).
  std::string test_fault;
};
/// The limits in force: the defaults, overridden by the environment variables named above.
const ImportLimits& import_limits();
/// Exit code of symgrasp-import when an allocation failed under its memory limit.
inline constexpr int kImporterOutOfMemory = 3;

/// \brief Imports a mesh of a format without our pre-check (glTF, GLB, Collada, DirectX, ...) in
/// the helper process `symgrasp-import` (found as $SYMGRASP_IMPORTER, beside the running
/// executable, or where the build put it), started with posix_spawn under RLIMIT_AS, RLIMIT_CPU
/// and a wall-clock timeout; the mesh comes back through a pipe. A crash, abort, hang or limit is
/// an InputError naming the file ("the importer crashed (signal 11, ...)", "... exceeded 2.15 GB of
/// memory", "... timed out after 30 s"), as is every refusal of the helper.
Mesh import_mesh_isolated(const fs::path& path, const ImportLimits& limits);
/// \brief assimp on `path` in this process, with a file system confined to the mesh's own folder:
/// the mesh and the files it refers to (glTF buffers and images, Collada references, OBJ materials)
/// open only as regular files inside that folder (links and `..` resolved first), at most
/// limits.max_file_bytes each, read whole into memory; anything else is refused and the import
/// fails with an InputError naming the reference. What the helper runs; not for `bench` itself.
Mesh import_mesh_confined(const fs::path& path, const ImportLimits& limits);
/// The helper's answer on its standard output: a header line, counts, then the raw vertices
/// (double) and faces (int32).
std::string encode_mesh(const Mesh& mesh);
/// Reads encode_mesh's bytes back; InputError naming `source` when they are malformed.
Mesh decode_mesh(const std::string& bytes, const std::string& source);

/// Welds, removes degenerate faces, resolves units and up axis, rests on z = 0 and centres in
/// x-y. Throws InputError (naming `source` as the input) when nothing is left or the size is
/// absurd (largest extent under 2 mm or over 5 m after unit conversion). A closed, consistently
/// oriented mesh whose faces point inward (negative volume) is turned outward. Warnings: unit
/// guesses, zero-area and collapsed faces, non-manifold and misoriented edges, inward faces
/// turned, more than kLargeMeshFaces faces.
NormalizedMesh normalize_mesh(Mesh mesh, const MeshImportOptions& options, const std::string& source,
                              const std::string& format_hint = "");
/// Face count above which normalize_mesh warns that ray casting and evaluation will be slow.
inline constexpr std::size_t kLargeMeshFaces = 1'000'000;

/// import_mesh + normalize_mesh.
NormalizedMesh load_mesh(const fs::path& path, const MeshImportOptions& options);

/// Wavefront OBJ text of a mesh: positions at 9 significant digits, 1-based faces.
std::string obj_text(const Mesh& mesh);
/// Writes obj_text(mesh) to `path` atomically.
void write_obj(const Mesh& mesh, const fs::path& path);

// ---------------------------------------------------------------------------------------------
// Clouds and images (cloud_io.cpp, images.cpp), written atomically.

/// Reads a point cloud: PLY (ascii or binary little endian; vertex x y z [nx ny nz], float or
/// double), PCD (ascii or binary; fields x y z [normal_x normal_y normal_z]) or text ("x y z [nx ny
/// nz]" per line, '#' comments; .txt .xyz .csv with commas or spaces). Normals are kept only when
/// every point has them. InputError naming the file (and line for text) on bad content, NaN/Inf,
/// an empty cloud, and on clouds that cannot be a view of a surface: all points coinciding, all
/// on one line, or spanning more than kMaxCloudExtent (a file in millimetres). Warnings (logged,
/// and appended to `warnings` when given): coplanar points, duplicate points.
/// The units of a cloud file. One rule for meshes and clouds (docs/CONVENTIONS.md §6): a given unit is
/// used as it is; `automatic` reads the distance from the sensor to the cloud's centroid in file
/// units and takes the unit (m, cm, mm) that puts it in a depth sensor's range, 0.5-4 m (a
/// camera-frame cloud: the viewpoint is the origin), with a warning naming the guess when no unit
/// does (then the nearest).
struct CloudUnits {
  double metres_per_unit = 1.0;  ///< used unless `automatic`
  bool automatic = false;
  Vec3 viewpoint = Vec3::Zero();  ///< in file units, for `automatic`
};
/// Most points a cloud file may hold (a Kinect v1 frame has 307 200 pixels). 2 000 000.
inline constexpr std::size_t kMaxCloudPoints = 2000000;
/// `units` converts the points to metres; `metres_per_unit_used`, when given, receives the scale applied.
Cloud read_cloud(const fs::path& path, std::vector<std::string>* warnings = nullptr, const CloudUnits& units = {},
                 double* metres_per_unit_used = nullptr);
/// read_cloud on bytes in memory; `extension` (".ply", ".pcd", ".txt", ...) picks the format and
/// `source` names the input in errors. Warnings are appended to `warnings`, not logged.
Cloud parse_cloud(const std::string& bytes, const std::string& extension, const std::string& source,
                  std::vector<std::string>* warnings = nullptr, const CloudUnits& units = {},
                  double* metres_per_unit_used = nullptr);
/// Largest extent of a cloud, metres: a depth sensor sees a few metres (Kinect v1: 0.5-4 m).
inline constexpr double kMaxCloudExtent = 10.0;
/// A cloud whose spread across its main direction (second principal axis) is at most this
/// fraction of the spread along it is a line (refused); across its plane (third axis), a plane (warned).
inline constexpr double kDegenerateSpread = 1e-4;
/// Scalar type of the coordinates write_cloud_ply writes.
enum class PlyPrecision { kFloat, kDouble };
/// Binary little-endian PLY: x y z, and nx ny nz when the cloud has normals, as float (default)
/// or double (read back bit for bit by read_cloud).
void write_cloud_ply(const Cloud& cloud, const fs::path& path, PlyPrecision precision = PlyPrecision::kFloat);
/// ASCII PCD v0.7 (FIELDS x y z, VIEWPOINT 0 0 0 1 0 0 0): the layout of real Kinect capture sets,
/// the points in the sensor's frame; 9 significant digits (float precision).
void write_cloud_pcd(const Cloud& cloud, const fs::path& path);
/// Binary little-endian PLY mesh: float x y z vertices, uchar-counted int triangle lists.
void write_mesh_ply(const Mesh& mesh, const fs::path& path);
/// A density grid as a greyscale PNG, dark = dense (as the paper's Fig. 4), each cell
/// `cell_px` pixels wide, normalized to the grid's maximum.
void write_density_png(const Image<float>& density, const fs::path& path, int cell_px = 12);
/// 16-bit single-channel PNG of depth in millimetres (0 = no return; saturates at 65.535 m).
void write_depth_png(const Image<float>& depth_m, const fs::path& path);
/// 32-bit float single-channel TIFF of depth in metres (0 = no return): read back bit for bit.
void write_depth_tiff(const Image<float>& depth_m, const fs::path& path);
/// Largest side of a depth image read_depth_image accepts, pixels.
inline constexpr int kMaxDepthImageSide = 4096;
/// \brief A depth image from a file: a 16-bit single-channel PNG in millimetres (the Kinect /
/// OpenNI / TUM convention) or a 32-bit float single-channel TIFF in metres; 0, NaN and negative
/// values are "no return". At most kMaxDepthImageSide pixels a side (a PNG's declared size is
/// checked before decoding). InputError naming the file otherwise.
Image<float> read_depth_image(const fs::path& path);
/// Colour-mapped depth PNG (turbo, near = red ... far = blue over [near, far] metres; no return
/// black). near >= far picks the valid depths' range.
void write_depth_colormap_png(const Image<float>& depth_m, const fs::path& path, double near = 0, double far = 0);

// ---------------------------------------------------------------------------------------------
// Strict configuration (config.cpp). A ConfigSection reads one YAML mapping; every read names
// its default and documentation, and marks the key as known. `check_no_unknown_keys` on the root
// then reports any key nobody read, with file:line:column. Wrong types and values are InputErrors
// with the same position.

/// Documentation of one key, recorded as it is read (ConfigSection::documented_keys).
struct KeyDoc {
  std::string path, default_value, doc;
};

class ConfigSection {
 public:
  /// Parses `path`; InputError on a missing file, YAML syntax error (with line:column), an
  /// empty file or a top level that is not a mapping.
  static ConfigSection load_file(const fs::path& path);
  /// Parses YAML text; `source` names it in errors.
  static ConfigSection load_string(const std::string& text, const std::string& source);

  ConfigSection(const ConfigSection&);
  ConfigSection& operator=(const ConfigSection&);
  ~ConfigSection();

  const fs::path& file() const;     ///< the YAML file ("" for strings)
  fs::path directory() const;       ///< folder against which relative paths resolve
  std::string path() const;         ///< dotted key path of this section ("" at the root)
  bool has(const std::string& key) const;
  std::vector<std::string> keys() const;  ///< keys present, in file order
  /// Marks `key` and everything below it as read without reading it (a verb that takes only
  /// some sections of a file made for another, e.g. `bench complete --config` on an experiment's).
  void skip(const std::string& key) const;

  double number(const std::string& key, double fallback, const std::string& doc,
                double min = -std::numeric_limits<double>::infinity(),
                double max = std::numeric_limits<double>::infinity()) const;
  long integer(const std::string& key, long fallback, const std::string& doc,
               long min = std::numeric_limits<long>::min(), long max = std::numeric_limits<long>::max()) const;
  bool boolean(const std::string& key, bool fallback, const std::string& doc) const;
  /// A string; when `choices` is not empty the value must be one of them.
  std::string string(const std::string& key, const std::string& fallback, const std::string& doc,
                     const std::vector<std::string>& choices = {}) const;
  /// A required string (InputError when absent).
  std::string required_string(const std::string& key, const std::string& doc,
                              const std::vector<std::string>& choices = {}) const;
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback,
                              const std::string& doc) const;
  /// A required list of [a, b] number pairs (2-D points), at least `min_count` of them.
  std::vector<Vec2> points2(const std::string& key, const std::string& doc, std::size_t min_count = 1) const;
  /// A list of strings; a single scalar is accepted as a one-element list.
  std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& fallback,
                                   const std::string& doc) const;
  /// A path resolved against directory(); "" when absent and `fallback` is empty.
  fs::path file_path(const std::string& key, const std::string& fallback, const std::string& doc) const;

  /// A nested mapping (an empty section when absent).
  ConfigSection section(const std::string& key, const std::string& doc) const;
  /// Items of a sequence of mappings or scalars. A scalar item is returned as a section whose
  /// `scalar()` holds it.
  std::vector<ConfigSection> list(const std::string& key, const std::string& doc) const;
  std::optional<std::string> scalar() const;  ///< set when this section is a scalar list item

  /// "file:line:column" of `key` (or of this section when `key` is empty).
  std::string location(const std::string& key = "") const;
  /// Throws InputError "file:line:col: key 'path.key': message".
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  /// Throws InputError for the first key in the whole file that no read asked for.
  void check_no_unknown_keys() const;
  /// Keys documented so far, in reading order.
  std::vector<KeyDoc> documented_keys() const;
  /// The YAML text as read (echoed into results.json).
  const std::string& text() const;

 private:
  struct State;
  struct Impl;
  explicit ConfigSection(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------------------------
// Datasets (dataset.cpp, procedural.cpp).

/// What an object really is, for evaluation and grasp execution only.
struct GroundTruth {
  std::string category = "unknown";  ///< "rotational" | "linear" | "irregular" | "unknown"
  std::optional<Line> axis;          ///< symmetry axis (rotational) or extrusion axis (linear)
  /// Closed profile: (r, z) half-plane polygon for rotational objects, inner walls included;
  /// the cross-section polygon (u, v) for linear ones (u = v × axis, v the polygon's second axis).
  std::vector<Vec2> profile;
  bool hollow = false;               ///< profile has inner walls (mug, cup, bowl, roll)
  double graspable_width = std::numeric_limits<double>::quiet_NaN();  ///< m, see CONVENTIONS
  double volume = std::numeric_limits<double>::quiet_NaN();           ///< m³, analytic
  double area = std::numeric_limits<double>::quiet_NaN();             ///< m², analytic
};

/// How a procedural object's mesh is built: a closed (r, z) profile revolved about +z, or a
/// counter-clockwise (u, v) polygon extruded by `length` along `axis` (u = v × axis, v = +z for
/// a horizontal axis; u = x, v = y for axis z).
struct ProceduralShape {
  std::string kind;           ///< "revolve" | "extrude"
  std::vector<Vec2> polygon;  ///< the profile (revolve) or cross-section (extrude), metres
  int segments = 96;          ///< around the axis (revolve)
  double length = 0.0;        ///< extrusion length, metres
  std::string axis = "z";     ///< extrusion axis: "x", "y" or "z"
};

/// One object of a dataset: where its mesh comes from and what it is.
struct ObjectSpec {
  std::string dataset;      ///< "household", "ycb", or "file" for a mesh given by path
  std::string name;         ///< unique within the dataset
  std::string description;
  std::string license;      ///< e.g. "CC-BY-4.0 (YCB ...)" for attribution in reports
  fs::path mesh_path;       ///< file to import ("" for procedural objects until materialized)
  MeshImportOptions import;
  GroundTruth truth;
  std::optional<Vec3> expected_extents;  ///< manifest's bbox extents in metres, where known
  std::optional<ProceduralShape> procedural;  ///< set for generated objects
  std::string shape_kind;  ///< as written in the manifest: revolve, spheroid, box, rounded_box, extrude, mesh
  std::string full_name() const { return dataset + "/" + name; }
  /// The name as it appears in file names (safe_file_stem of `name`).
  std::string file_stem() const;
};

/// \brief The one sanitizer from names to file names: letters, digits, '.', '_' and '-' are kept,
/// every other byte (separators, spaces, non-ASCII) becomes '_', and a leading '.' becomes '_', so
/// the result names a file inside the folder it is joined to ("../../x" -> "_._.._x"). Empty -> "_".
std::string safe_file_stem(const std::string& name);

/// Where the datasets live; each path can be overridden by config, CLI or environment.
struct DatasetPaths {
  fs::path household_manifest;  ///< datasets/household.yaml
  fs::path ycb_folder;          ///< the folder holding MANIFEST.yaml (../shared/meshes)
  /// Defaults: <source>/datasets/household.yaml; $SYMGRASP_MESHES, else <source>/../shared/meshes.
  static DatasetPaths defaults();
};

/// The procedural household objects of `manifest` (InputError naming the file and key on error).
std::vector<ObjectSpec> load_household_dataset(const fs::path& manifest);
/// Objects of ../shared/meshes/MANIFEST.yaml; InputError when the folder or manifest is missing.
std::vector<ObjectSpec> load_ycb_dataset(const fs::path& folder);

/// The mesh of a procedural object in its object frame (exact, before any file round trip).
Mesh build_procedural_mesh(const ObjectSpec& spec);
/// Ground-truth axis of a procedural shape in the object frame.
Line procedural_axis(const ProceduralShape& shape);
/// Writes a procedural object's mesh to `folder/<name>.obj` (if not already identical) and
/// points `spec.mesh_path` at it, so that it is read back through assimp like any other mesh.
void materialize_procedural(ObjectSpec& spec, const fs::path& folder);

/// Loads an object's mesh in its object frame (materializes procedural objects into
/// `mesh_cache` first).
NormalizedMesh load_object_mesh(ObjectSpec& spec, const fs::path& mesh_cache);

}  // namespace symgrasp::io
