// Mesh import through assimp and normalization into the object frame (docs/CONVENTIONS.md §6).
#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <sstream>

#include "io/io.hpp"

namespace symgrasp::io {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, Mesh& out) {
  const aiMatrix4x4 T = parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* m = scene->mMeshes[node->mMeshes[k]];
    if (!(m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = int(out.vertices.size());
    for (unsigned i = 0; i < m->mNumVertices; ++i) {
      const aiVector3D v = T * m->mVertices[i];
      out.vertices.emplace_back(v.x, v.y, v.z);
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not surfaces
      out.faces.emplace_back(base + int(face.mIndices[0]), base + int(face.mIndices[1]),
                             base + int(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], T, out);
}

// The file system assimp sees while it reads pre-checked bytes from memory: none. Those formats
// need no second file, and an OBJ's material libraries are not symgrasp's business: assimp
// 5.2.5's MTL parser crashes (SIGSEGV) on a texture line before the first 'newmtl' (found by
// fuzz/fuzz_mesh.cpp), so no .mtl file ever reaches it.
class NoFiles : public Assimp::DefaultIOSystem {
 public:
  bool Exists(const char*) const override { return false; }
  Assimp::IOStream* Open(const char*, const char* = "rb") override { return nullptr; }
};

// 'mtllib' statements turned into comments, in place (same length: line numbers stay).
void drop_material_libraries(std::string& obj) {
  std::size_t pos = 0;
  while (pos < obj.size()) {
    std::size_t start = pos;
    while (start < obj.size() && (obj[start] == ' ' || obj[start] == '\t')) ++start;
    if (obj.compare(start, 6, "mtllib") == 0) obj[start] = '#';
    const std::size_t end = obj.find('\n', pos);
    pos = end == std::string::npos ? obj.size() : end + 1;
  }
}

constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                                  aiProcess_ValidateDataStructure;

Mesh mesh_of_scene(const aiScene* scene, const Assimp::Importer& importer, const std::string& name) {
  if (!scene || !scene->mRootNode)
    throw InputError(name + ": assimp could not read the mesh: " + importer.GetErrorString());
  Mesh mesh;
  collect(scene, scene->mRootNode, aiMatrix4x4(), mesh);
  if (mesh.faces.empty()) throw InputError(name + ": the file holds no triangles");
  for (const Vec3& v : mesh.vertices)
    if (!v.allFinite()) throw InputError(name + ": vertex coordinates include NaN or Inf");
  return mesh;
}

/// The only door assimp has inside the helper: regular files inside `folder` (after resolving
/// links and `..`), at most `max_bytes` each, read whole into memory. Every refusal is recorded.
class ConfinedIOSystem : public Assimp::DefaultIOSystem {
 public:
  ConfinedIOSystem(fs::path folder, std::uintmax_t max_bytes) : folder_(std::move(folder)), max_bytes_(max_bytes) {}

  bool Exists(const char* file) const override {
    std::error_code ec;
    const fs::path p = resolve(file);
    return !p.empty() && fs::is_regular_file(p, ec);
  }

  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override {
    if (std::strchr(mode, 'w') || std::strchr(mode, 'a') || std::strchr(mode, '+')) {
      refusals.push_back(fmt::format("'{}' (opened for writing)", file));
      return nullptr;
    }
    const fs::path p = resolve(file);
    if (p.empty()) {
      refusals.push_back(fmt::format("'{}' (outside the mesh's folder {})", as_written(file), folder_.string()));
      return nullptr;
    }
    // Opened without blocking and checked on the open descriptor: a FIFO or a device is refused
    // even if the name was swapped after the check.
    const int fd = ::open(p.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return nullptr;  // a missing file: assimp reports it
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      refusals.push_back(fmt::format("'{}' (not a regular file)", as_written(file)));
      return nullptr;
    }
    if (std::uintmax_t(st.st_size) > max_bytes_) {
      ::close(fd);
      refusals.push_back(fmt::format("'{}' ({} bytes, more than the {} allowed)", as_written(file), st.st_size, max_bytes_));
      return nullptr;
    }
    auto* buffer = new std::uint8_t[std::size_t(st.st_size) + 1];
    std::size_t got = 0;
    while (got < std::size_t(st.st_size)) {
      const ssize_t n = ::read(fd, buffer + got, std::size_t(st.st_size) - got);
      if (n <= 0) break;
      got += std::size_t(n);
    }
    ::close(fd);
    return new Assimp::MemoryIOStream(buffer, got, true);
  }

  void Close(Assimp::IOStream* stream) override { delete stream; }

  std::vector<std::string> refusals;

 private:
  // The reference as the mesh wrote it: assimp prefixes the mesh's folder.
  std::string as_written(const char* file) const {
    const std::string f = file, prefix = folder_.string() + "/";
    return f.compare(0, prefix.size(), prefix) == 0 ? f.substr(prefix.size()) : f;
  }

  // The canonical path of `file` if it lies inside the folder, else empty.
  fs::path resolve(const char* file) const {
    std::error_code ec;
    fs::path p(file);
    if (p.is_relative()) p = fs::current_path(ec) / p;
    const fs::path canonical = fs::weakly_canonical(p, ec);
    if (ec) return {};
    const auto rel = canonical.lexically_relative(folder_);
    if (rel.empty() || *rel.begin() == "..") return {};
    return canonical;
  }

  fs::path folder_;
  std::uintmax_t max_bytes_;
};

// Rotation taking the file's up axis to +z (a proper rotation, so orientation is kept).
Eigen::Matrix3d up_to_z(const std::string& up, const std::string& source) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  if (up == "z") return I;
  if (up == "-z") return Eigen::AngleAxisd(kPi, Vec3::UnitX()).toRotationMatrix();
  if (up == "y") return Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()).toRotationMatrix();   // y -> z
  if (up == "-y") return Eigen::AngleAxisd(-kPi / 2, Vec3::UnitX()).toRotationMatrix();
  if (up == "x") return Eigen::AngleAxisd(-kPi / 2, Vec3::UnitY()).toRotationMatrix();  // x -> z
  if (up == "-x") return Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix();
  throw InputError(source + ": up axis '" + up + "' is not one of x, y, z, -x, -y, -z, auto");
}

}  // namespace

LengthUnit parse_length_unit(const std::string& text) {
  if (text == "auto") return LengthUnit::kAuto;
  if (text == "mm") return LengthUnit::kMillimetre;
  if (text == "cm") return LengthUnit::kCentimetre;
  if (text == "m") return LengthUnit::kMetre;
  throw InputError("unit '" + text + "' is not one of auto, mm, cm, m");
}

double metres_per_unit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre: return 0.001;
    case LengthUnit::kCentimetre: return 0.01;
    case LengthUnit::kMetre: return 1.0;
    case LengthUnit::kAuto: break;
  }
  throw std::logic_error("metres_per_unit: kAuto has no fixed scale");
}

std::string to_string(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kAuto: return "auto";
    case LengthUnit::kMillimetre: return "mm";
    case LengthUnit::kCentimetre: return "cm";
    case LengthUnit::kMetre: return "m";
  }
  return "?";
}

Mesh import_mesh_confined(const fs::path& path, const ImportLimits& limits) {
  const std::string name = path.string();
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(fs::absolute(path, ec), ec);
  auto io = std::make_unique<ConfinedIOSystem>(canonical.parent_path(), limits.max_file_bytes);
  ConfinedIOSystem* door = io.get();
  Assimp::Importer importer;
  importer.SetIOHandler(io.release());  // the importer owns it
  const aiScene* scene = importer.ReadFile(canonical.string(), kImportFlags);
  if (!door->refusals.empty())
    throw InputError(fmt::format("{}: the mesh refers to {}: references must be regular files inside the mesh's folder",
                                 name, door->refusals.front()));
  // assimp catches an allocation that failed under the memory limit and reports it as its error.
  if (!scene && std::string(importer.GetErrorString()).find("bad_alloc") != std::string::npos) throw std::bad_alloc();
  return mesh_of_scene(scene, importer, name);
}

Mesh import_mesh_bytes(std::string bytes, const std::string& extension, const std::string& source) {
  const std::string ext = lower(extension);
  if (!mesh_format_is_checked(ext))
    throw std::logic_error("import_mesh_bytes: " + ext + " is not a pre-checked format");
  (void)check_mesh_file(bytes, ext, source);
  if (ext == ".obj") drop_material_libraries(bytes);
  Assimp::Importer importer;
  importer.SetIOHandler(new NoFiles);  // the importer owns it
  // PreTransformVertices is not used: it drops node transforms of some formats' cameras and
  // lights; the scene graph is flattened instead (collect).
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), kImportFlags, ext.c_str() + 1);
  return mesh_of_scene(scene, importer, source);
}

Mesh import_mesh(const fs::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(name + ": mesh file not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(name + ": not a regular file (a mesh file was expected)");
  if (fs::file_size(path, ec) == 0) throw InputError(name + ": mesh file is empty");
  Assimp::Importer importer;
  const std::string ext = lower(path.extension().string());
  if (ext.empty() || !importer.IsExtensionSupported(ext))
    throw InputError(name + ": unsupported mesh format '" + ext +
                     "' (expected one assimp reads: .obj .stl .ply .dae .gltf .glb .off ...)");
  // Untrusted bytes never reach assimp unchecked where its readers are known to crash or hang:
  // the pre-check parses the whole file, and assimp reads those same bytes (docs/CONVENTIONS.md §6).
  const auto size = fs::file_size(path, ec);
  if (!ec && size > import_limits().max_file_bytes)
    throw InputError(fmt::format("{}: {} bytes is more than the {} a mesh file may have (SYMGRASP_MAX_FILE_BYTES)", name,
                                 size, import_limits().max_file_bytes));
  if (mesh_format_is_checked(ext)) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in) throw InputError(name + ": cannot read the mesh file");
    return import_mesh_bytes(std::move(bytes).str(), ext, name);
  }
  // Other formats (glTF with its buffers, Collada, DirectX, ...) are read by assimp in the
  // helper process, under limits, confined to the mesh's folder (isolated_import.cpp); glTF, GLB
  // and Collada are pre-checked here first (scene_check.cpp).
  if (scene_format_is_checked(ext)) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in) throw InputError(name + ": cannot read the mesh file");
    check_scene_file(bytes.str(), ext, name, path.parent_path().empty() ? fs::path(".") : path.parent_path(),
                     import_limits().max_file_bytes);
  }
  return import_mesh_isolated(path, import_limits());
}

namespace {

/// Refuses a mesh without faces, with NaN or Inf coordinates, or with a face naming no vertex.
void check_mesh_content(const Mesh& mesh, const std::string& source) {
  if (mesh.faces.empty()) throw InputError(source + ": the mesh has no faces");
  for (const Vec3& v : mesh.vertices)
    if (!v.allFinite()) throw InputError(source + ": vertex coordinates include NaN or Inf");
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k)
      if (f[k] < 0 || std::size_t(f[k]) >= mesh.vertices.size())
        throw InputError(source + ": a face refers to a vertex that does not exist");
}

/// The unit of the file's coordinates: `units`, or for kAuto millimetres when the largest extent
/// is 2 units or more (with a warning), metres otherwise.
LengthUnit resolve_units(const Mesh& mesh, LengthUnit units, std::vector<std::string>& warnings) {
  const double raw_extent = bounding_box(mesh.vertices).extents().maxCoeff();
  LengthUnit unit = units;
  if (unit == LengthUnit::kAuto) {
    unit = raw_extent >= 2.0 ? LengthUnit::kMillimetre : LengthUnit::kMetre;
    if (unit == LengthUnit::kMillimetre)
      warnings.push_back("units: auto read the mesh as millimetres (largest extent " +
                         std::to_string(raw_extent) + " units); set `units` to be sure");
  }
  return unit;
}

/// Welds vertices (dropping the faces that collapse) and refuses a mesh whose faces all have
/// zero area. Zero-area faces with three distinct corners (needles on collinear points) stay:
/// they are part of the surface's topology, and removing them would open a closed scan.
void weld_and_check_faces(Mesh& mesh, double weld_tolerance, const std::string& source, NormalizedMesh& out) {
  const std::size_t before = mesh.faces.size();
  out.welded_vertices = weld_vertices(mesh, weld_tolerance);
  out.dropped_faces = before - mesh.faces.size();
  std::size_t zero_area = 0;
  for (const auto& f : mesh.faces) {
    const Vec3& a = mesh.vertices[f[0]];
    zero_area += (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).squaredNorm() == 0.0;
  }
  if (mesh.faces.empty() || zero_area == mesh.faces.size())
    throw InputError(source + ": every face is degenerate (zero area)");
  if (out.dropped_faces > 0)
    out.warnings.push_back(std::to_string(out.dropped_faces) + " faces collapsed by the vertex weld were removed");
  if (zero_area > 0) out.warnings.push_back(std::to_string(zero_area) + " zero-area faces");
}

/// The file's up axis: `up`, or for "auto" y for glTF, GLB and Collada and z for the rest.
std::string resolve_up(const std::string& up, const std::string& format_hint) {
  if (up != "auto") return up;
  const std::string hint = lower(format_hint);
  return (hint == ".gltf" || hint == ".glb" || hint == ".dae") ? "y" : "z";
}

/// Turns `up` to +z, scales to options.scale_to_max_extent (updating `scale`) or refuses an
/// absurd size, and moves the mesh to rest on z = 0, centred in x-y. Returns that shift.
Vec3 place_in_object_frame(Mesh& mesh, const std::string& up, const MeshImportOptions& options, LengthUnit unit,
                           double& scale, const std::string& source) {
  Pose R = Pose::Identity();
  R.linear() = up_to_z(up, source);
  for (Vec3& v : mesh.vertices) v = R * v;
  Box3 box = bounding_box(mesh.vertices);
  const double extent = box.extents().maxCoeff();
  if (options.scale_to_max_extent > 0.0) {
    const double s = options.scale_to_max_extent / extent;
    for (Vec3& v : mesh.vertices) v *= s;
    scale *= s;
    box = bounding_box(mesh.vertices);
  } else if (extent < 0.002 || extent > 5.0) {
    throw InputError(source + ": absurd size: largest extent " + std::to_string(extent) +
                     " m after reading it as " + to_string(unit) + " (expected 2 mm to 5 m; set `units`)");
  }
  const Vec3 shift(-box.center().x(), -box.center().y(), -box.min.z());
  for (Vec3& v : mesh.vertices) v += shift;
  return shift;
}

/// Warnings for non-manifold and misoriented edges and for a large mesh. A closed, consistently
/// oriented surface with negative volume has every face pointing inward (a mirrored export): its
/// faces are turned outward, as Mesh promises, so that volumes and normals hold.
void check_topology(NormalizedMesh& out) {
  const MeshTopology topo = mesh_topology(out.mesh);
  if (topo.non_manifold_edges > 0)
    out.warnings.push_back(std::to_string(topo.non_manifold_edges) + " non-manifold edges");
  if (topo.misoriented_edges > 0)
    out.warnings.push_back(std::to_string(topo.misoriented_edges) +
                           " edges whose two faces disagree in orientation");
  if (topo.watertight() && topo.oriented()) {
    const double volume = signed_volume(out.mesh);
    if (volume < 0.0) {
      for (auto& f : out.mesh.faces) std::swap(f[1], f[2]);
      out.warnings.push_back("faces pointed inward (volume " + std::to_string(volume * 1e6) +
                             " ml); their orientation was reversed");
    }
  }
  if (out.mesh.faces.size() > kLargeMeshFaces)
    out.warnings.push_back("large mesh: " + std::to_string(out.mesh.faces.size()) + " faces (more than " +
                           std::to_string(kLargeMeshFaces) + "): ray casting and evaluation will be slow");
}

}  // namespace

NormalizedMesh normalize_mesh(Mesh mesh, const MeshImportOptions& options, const std::string& source,
                              const std::string& format_hint) {
  NormalizedMesh out;
  check_mesh_content(mesh, source);
  // Units first, so that the weld tolerance and the size checks are in metres.
  const LengthUnit unit = resolve_units(mesh, options.units, out.warnings);
  out.units_used = unit;
  double scale = metres_per_unit(unit);
  for (Vec3& v : mesh.vertices) v *= scale;
  weld_and_check_faces(mesh, options.weld_tolerance, source, out);
  const std::string up = resolve_up(options.up, format_hint);
  const Vec3 shift = place_in_object_frame(mesh, up, options, unit, scale, source);
  Pose T = Pose::Identity();
  T.linear() = up_to_z(up, source);
  T.translation() = shift;
  out.object_T_file = T;
  out.scale = scale;
  out.mesh = std::move(mesh);
  check_topology(out);
  return out;
}

NormalizedMesh load_mesh(const fs::path& path, const MeshImportOptions& options) {
  NormalizedMesh m = normalize_mesh(import_mesh(path), options, path.string(), path.extension().string());
  for (const auto& w : m.warnings) spdlog::warn("{}: {}", path.string(), w);
  return m;
}

}  // namespace symgrasp::io
