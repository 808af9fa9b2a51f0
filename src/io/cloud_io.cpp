// Point clouds from and to files: PLY, PCD and plain text in; binary PLY out (readable by PCL,
// CloudCompare, MeshLab, Open3D). Written by hand: assimp drops face-less PLY vertices and PCL's
// io module drags in VTK. Readers treat the bytes as untrusted: every count is checked against
// the bytes present (overflow-free) before anything is read or allocated.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/io.hpp"
#include "io/ply_format.hpp"

namespace symgrasp::io {
namespace {

// PCD's binary columns are decoded as the PLY scalar types of the same size and kind.
using ply::PlyType;
using ply::parse_decimal_count;

// A whole token as a number; PCD writes missing values as nan.
bool parse_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// Visits the lines of `data` ('\n', a trailing '\r' removed) until `visit` returns true; returns
// the byte offset after that line (data.size() when the file ends there), npos when none did.
template <typename F>
std::size_t header_lines(const std::string& data, F&& visit) {
  std::size_t pos = 0;
  while (pos < data.size()) {
    const std::size_t end = data.find('\n', pos);
    std::string line = data.substr(pos, (end == std::string::npos ? data.size() : end) - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end == std::string::npos ? data.size() : end + 1;
    if (visit(line)) return pos;
  }
  return std::string::npos;
}

// Columns x y z [nx ny nz] by name from a header's property list.
struct Columns {
  int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1;
  bool has_normals() const { return nx >= 0 && ny >= 0 && nz >= 0; }
};
Columns find_columns(const std::vector<std::string>& names, const std::string& file) {
  Columns c;
  for (int i = 0; i < int(names.size()); ++i) {
    const std::string& n = names[i];
    if (n == "x") c.x = i;
    else if (n == "y") c.y = i;
    else if (n == "z") c.z = i;
    else if (n == "nx" || n == "normal_x") c.nx = i;
    else if (n == "ny" || n == "normal_y") c.ny = i;
    else if (n == "nz" || n == "normal_z") c.nz = i;
  }
  if (c.x < 0 || c.y < 0 || c.z < 0) throw InputError(file + ": the cloud has no x, y, z fields");
  return c;
}

void add_point(Cloud& cloud, const std::vector<double>& v, const Columns& c, const std::string& where) {
  if (cloud.points.size() >= kMaxCloudPoints)
    throw InputError(fmt::format("{}: more than {} points: not one object's view (split the file)", where, kMaxCloudPoints));
  const Vec3 p(v[c.x], v[c.y], v[c.z]);
  if (!p.allFinite()) throw InputError(where + ": point coordinates include NaN or Inf");
  cloud.points.push_back(p);
  if (c.has_normals()) {
    Vec3 n(v[c.nx], v[c.ny], v[c.nz]);
    // A unit normal is kept bit for bit (a double-precision file round-trips exactly); others
    // are normalized.
    const double norm = n.norm();
    if (!n.allFinite() || !(norm > 1e-12)) n = Vec3::Zero();  // unknown normal: dropped below
    else if (std::abs(norm - 1.0) > 1e-12) n /= norm;
    cloud.normals.push_back(n);
  }
}

std::string slurp(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string() + ": cloud file not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(path.string() + ": not a regular file (a cloud file was expected)");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > import_limits().max_file_bytes)
    throw InputError(fmt::format("{}: {} bytes is more than the {} a cloud file may have (SYMGRASP_MAX_FILE_BYTES)",
                                 path.string(), size, import_limits().max_file_bytes));
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) throw InputError(path.string() + ": cannot read the cloud file");
  return ss.str();
}

// ---------------------------------------------------------------------------------------------
// PLY (ply_format.hpp): the header read tolerantly; the vertex element's values, ascii or binary
// little endian.

/// The vertex element of a cloud PLY: the properties of every element named "vertex", in order,
/// and the count of the last.
struct PlyVertices {
  std::size_t count = 0;
  std::vector<ply::PlyProperty> properties;
};

/// The vertices the header declares; refused when another element with items comes before them
/// (its values would be read as vertices).
PlyVertices ply_vertices(const ply::PlyHeader& header, const std::string& file) {
  PlyVertices v;
  bool other_before_vertex = false;
  for (const ply::PlyElement& e : header.elements) {
    if (e.name == "vertex") {
      v.count = e.count;
      v.properties.insert(v.properties.end(), e.properties.begin(), e.properties.end());
    } else if (v.count == 0 && e.count > 0) {
      other_before_vertex = true;
    }
  }
  if (other_before_vertex) throw InputError(file + ": the vertex element must come first");
  return v;
}

/// Ascii vertices: the values as one stream of words, line breaks anywhere.
Cloud read_ascii_ply_vertices(const std::string& data, std::size_t body, const PlyVertices& vertices, const Columns& c,
                              const std::string& file) {
  Cloud cloud;
  std::vector<double> v(vertices.properties.size());
  std::istringstream in(data.substr(body));
  for (std::size_t i = 0; i < vertices.count; ++i) {
    for (auto& x : v) {
      std::string tok;
      if (!(in >> tok) || !parse_number(tok, x))
        throw InputError(fmt::format("{}: vertex {} is truncated or not numeric", file, i + 1));
    }
    add_point(cloud, v, c, fmt::format("{}: vertex {}", file, i + 1));
  }
  return cloud;
}

/// Binary little-endian vertices, their count checked against the bytes present first.
Cloud read_binary_ply_vertices(const std::string& data, std::size_t body, const PlyVertices& vertices,
                               const Columns& c, const std::string& file) {
  std::size_t stride = 0;
  for (const auto& p : vertices.properties) stride += ply::ply_size(p.type);
  if (vertices.count > (data.size() - body) / stride)  // overflow-free: vertices * stride > bytes left
    throw InputError(fmt::format("{}: truncated: {} vertices of {} bytes announced, {} bytes present", file,
                                 vertices.count, stride, data.size() - body));
  Cloud cloud;
  std::vector<double> v(vertices.properties.size());
  ply::BinaryReader in(std::string_view(data).substr(body), false);
  for (std::size_t i = 0; i < vertices.count; ++i) {
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = in.real(vertices.properties[k].type);
    add_point(cloud, v, c, fmt::format("{}: vertex {}", file, i + 1));
  }
  return cloud;
}

Cloud read_ply(const std::string& data, const std::string& file) {
  const ply::PlyHeader header = ply::read_ply_header(data, file, ply::PlyReading::kTolerant);
  const PlyVertices vertices = ply_vertices(header, file);
  std::vector<std::string> names;
  for (const auto& p : vertices.properties) names.push_back(p.name);
  const Columns c = find_columns(names, file);
  if (header.format == "ascii") return read_ascii_ply_vertices(data, header.body, vertices, c, file);
  if (header.format == "binary_little_endian") return read_binary_ply_vertices(data, header.body, vertices, c, file);
  throw InputError(file + ": PLY format '" + header.format + "' is not supported (ascii or binary_little_endian)");
}

// ---------------------------------------------------------------------------------------------
// PCD (PCL's point cloud format, v0.7): a header of FIELDS SIZE TYPE COUNT ... POINTS, then DATA
// ascii or binary.

/// The header lines the reader uses, as written.
struct PcdHeader {
  std::string encoding;  ///< DATA's word: ascii, binary, ...
  std::vector<std::string> fields, types;
  std::vector<std::size_t> sizes, counts;
  std::size_t points = 0;
  bool have_points = false;
  std::size_t body = std::string::npos;  ///< byte offset after the DATA line
};

/// The counts of a SIZE or COUNT line after its key.
void read_pcd_counts(std::istringstream& ls, const std::string& key, std::vector<std::size_t>& out, const std::string& file) {
  std::string item;
  while (ls >> item) {
    std::size_t n = 0;
    if (!parse_decimal_count(item, n)) throw InputError(file + ": " + key + " value '" + item + "' is not a count");
    out.push_back(n);
  }
}

/// The header up to its DATA line ('#' comments and unknown keys skipped), its lists of equal
/// length (COUNT defaults to 1 per field).
PcdHeader read_pcd_header(const std::string& data, const std::string& file) {
  PcdHeader h;
  h.body = header_lines(data, [&](const std::string& line) {
    if (line.empty() || line[0] == '#') return false;
    std::istringstream ls(line);
    std::string key, item;
    ls >> key;
    if (key == "FIELDS") while (ls >> item) h.fields.push_back(item);
    else if (key == "SIZE") read_pcd_counts(ls, key, h.sizes, file);
    else if (key == "TYPE") while (ls >> item) h.types.push_back(item);
    else if (key == "COUNT") read_pcd_counts(ls, key, h.counts, file);
    else if (key == "POINTS") {
      std::string n;
      ls >> n;
      if (!parse_decimal_count(n, h.points)) throw InputError(file + ": POINTS '" + n + "' is not a count");
      h.have_points = true;
    } else if (key == "DATA") {
      ls >> h.encoding;
      return true;
    }
    return false;
  });
  if (h.fields.empty() || h.body == std::string::npos) throw InputError(file + ": not a PCD file (no FIELDS or DATA line)");
  if (!h.have_points) throw InputError(file + ": the PCD header has no POINTS line");
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() || h.counts.size() != h.fields.size())
    throw InputError(file + ": FIELDS, SIZE, TYPE and COUNT disagree in length");
  return h;
}

/// The columns of a PCD file: one per value, with its scalar type.
struct PcdColumns {
  std::vector<std::string> names;  ///< the field's name, or name_0, name_1, ... for a multi-count field
  std::vector<PlyType> types;
};

/// Multi-count fields expanded into columns; each (TYPE, SIZE) must be one the reader decodes, or
/// the columns after it would be read at the wrong offsets.
PcdColumns pcd_columns(const PcdHeader& h, const std::string& file) {
  PcdColumns out;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const std::string& type = h.types[i];
    const std::size_t size = h.sizes[i];
    PlyType t = PlyType::kFloat32;
    if (type == "F" && (size == 4 || size == 8)) t = size == 8 ? PlyType::kFloat64 : PlyType::kFloat32;
    else if (type == "U" && (size == 1 || size == 2 || size == 4)) t = size == 1 ? PlyType::kUInt8 : size == 2 ? PlyType::kUInt16 : PlyType::kUInt32;
    else if (type == "I" && (size == 1 || size == 2 || size == 4)) t = size == 1 ? PlyType::kInt8 : size == 2 ? PlyType::kInt16 : PlyType::kInt32;
    else
      throw InputError(fmt::format("{}: field '{}' has TYPE {} SIZE {}: supported are F 4, F 8, U/I 1, 2, 4", file,
                                   h.fields[i], type, size));
    if (h.counts[i] < 1 || h.counts[i] > 4096)
      throw InputError(fmt::format("{}: field '{}' has COUNT {} (expected 1 to 4096)", file, h.fields[i], h.counts[i]));
    for (std::size_t k = 0; k < h.counts[i]; ++k) {
      out.names.push_back(h.counts[i] == 1 ? h.fields[i] : h.fields[i] + "_" + std::to_string(k));
      out.types.push_back(t);
    }
  }
  return out;
}

/// Ascii points, one stream of words; points with a NaN coordinate (PCD's missing points) are skipped.
Cloud read_ascii_pcd_points(const std::string& data, const PcdHeader& h, std::size_t columns, const Columns& c,
                            const std::string& file) {
  Cloud cloud;
  std::vector<double> v(columns);
  std::istringstream in(data.substr(h.body));
  for (std::size_t i = 0; i < h.points; ++i) {
    for (auto& x : v) {
      std::string tok;
      if (!(in >> tok)) throw InputError(fmt::format("{}: point {} is truncated", file, i + 1));
      if (!parse_number(tok, x)) throw InputError(fmt::format("{}: point {}: '{}' is not a number", file, i + 1, tok));
    }
    if (!Vec3(v[c.x], v[c.y], v[c.z]).allFinite()) continue;  // PCD marks missing points with NaN
    add_point(cloud, v, c, fmt::format("{}: point {}", file, i + 1));
  }
  return cloud;
}

/// Binary (little-endian) points, their count checked against the bytes present first; points
/// with a NaN coordinate are skipped.
Cloud read_binary_pcd_points(const std::string& data, const PcdHeader& h, const PcdColumns& columns, const Columns& c,
                             const std::string& file) {
  std::size_t stride = 0;
  for (const PlyType t : columns.types) stride += ply::ply_size(t);
  if (h.points > (data.size() - h.body) / stride)  // overflow-free: points * stride > bytes left
    throw InputError(fmt::format("{}: truncated binary PCD data: {} points of {} bytes announced, {} bytes present",
                                 file, h.points, stride, data.size() - h.body));
  Cloud cloud;
  std::vector<double> v(columns.types.size());
  ply::BinaryReader in(std::string_view(data).substr(h.body), false);
  for (std::size_t i = 0; i < h.points; ++i) {
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = in.real(columns.types[k]);
    if (!Vec3(v[c.x], v[c.y], v[c.z]).allFinite()) continue;
    add_point(cloud, v, c, fmt::format("{}: point {}", file, i + 1));
  }
  return cloud;
}

Cloud read_pcd(const std::string& data, const std::string& file) {
  const PcdHeader h = read_pcd_header(data, file);
  const PcdColumns columns = pcd_columns(h, file);
  const Columns c = find_columns(columns.names, file);
  if (h.encoding == "ascii") return read_ascii_pcd_points(data, h, columns.names.size(), c, file);
  if (h.encoding == "binary") return read_binary_pcd_points(data, h, columns, c, file);
  throw InputError(file + ": PCD DATA '" + h.encoding + "' is not supported (ascii or binary)");
}
Cloud read_text(const std::string& data, const std::string& file) {
  std::istringstream in(data);
  std::string line;
  Cloud cloud;
  int columns = -1;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    for (char& ch : line)
      if (ch == ',' || ch == ';' || ch == '\t') ch = ' ';
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::vector<double> v;
    std::string tok;
    while (ls >> tok) {
      double x = 0;
      if (!parse_number(tok, x)) {
        if (cloud.points.empty() && v.empty()) { v.clear(); break; }  // a header line
        throw InputError(fmt::format("{}:{}: '{}' is not a number", file, n, tok));
      }
      v.push_back(x);
    }
    if (v.empty()) continue;
    if (v.size() != 3 && v.size() != 6)
      throw InputError(fmt::format("{}:{}: expected 'x y z' or 'x y z nx ny nz', found {} numbers", file, n, v.size()));
    if (columns < 0) columns = int(v.size());
    if (int(v.size()) != columns)
      throw InputError(fmt::format("{}:{}: {} numbers where earlier lines had {}", file, n, v.size(), columns));
    Columns c{0, 1, 2, -1, -1, -1};
    if (columns == 6) c.nx = 3, c.ny = 4, c.nz = 5;
    add_point(cloud, v, c, fmt::format("{}:{}", file, n));
  }
  return cloud;
}

// What a cloud must be to describe a surface: its points neither coincide nor lie on one line,
// and it spans no more than a depth sensor sees. Coplanar points and duplicates are warnings.
void check_shape(const Cloud& cloud, const std::string& file, std::vector<std::string>& warnings) {
  const std::size_t n = cloud.size();
  const double extent = bounding_box(cloud.points).extents().maxCoeff();
  if (extent > kMaxCloudExtent)
    throw InputError(fmt::format("{}: the cloud spans {:.6g} m: clouds are read in metres and a depth sensor sees a few "
                                 "metres (at most {} m accepted); is the file in millimetres?", file, extent, kMaxCloudExtent));
  if (extent <= 1e-9) throw InputError(fmt::format("{}: all {} points coincide: a cloud must span a surface", file, n));
  // Spread along the principal axes (square roots of the covariance's eigenvalues, ascending).
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : cloud.points) mean += p;
  mean /= double(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : cloud.points) cov += (p - mean) * (p - mean).transpose();
  cov /= double(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
  const Vec3 spread = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  if (spread[1] <= kDegenerateSpread * spread[2])
    throw InputError(fmt::format("{}: the {} points lie on one line (spread {:.3g} m across it, {:.3g} m along it): "
                                 "a cloud must span a surface", file, n, spread[1], spread[2]));
  if (spread[0] <= kDegenerateSpread * spread[2])
    warnings.push_back(fmt::format("the {} points lie in one plane (thickness {:.3g} m, spread {:.3g} m): completion "
                                   "has no depth to go on", n, spread[0], spread[2]));
  std::vector<std::array<double, 3>> sorted(n);
  for (std::size_t i = 0; i < n; ++i) sorted[i] = {cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z()};
  std::sort(sorted.begin(), sorted.end());
  std::size_t duplicates = 0;
  for (std::size_t i = 1; i < n; ++i) duplicates += sorted[i] == sorted[i - 1];
  if (duplicates > 0)
    warnings.push_back(fmt::format("{} of the {} points repeat an earlier point's position exactly", duplicates, n));
}

// The unit that puts the sensor-to-cloud distance in a depth sensor's range (0.5-4 m).
double guess_metres_per_unit(const Cloud& cloud, const Vec3& viewpoint, const std::string& file,
                             std::vector<std::string>& warnings) {
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : cloud.points) centroid += p;
  centroid /= double(cloud.size());
  const double d = (centroid - viewpoint).norm();
  const std::pair<const char*, double> units[] = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}};
  double best = 1.0, best_miss = std::numeric_limits<double>::infinity();
  const char* name = "m";
  for (const auto& [u, s] : units) {
    const double depth = d * s;
    if (depth >= 0.5 && depth <= 4.0) return s;
    const double miss = std::abs(std::log(depth / (depth < 0.5 ? 0.5 : 4.0)));
    if (miss < best_miss) best_miss = miss, best = s, name = u;
  }
  warnings.push_back(fmt::format("units: the cloud is {:.4g} units from the sensor, which no unit (m, cm, mm) puts in "
                                 "a depth sensor's 0.5-4 m: read as {} (give --units to be sure)", d, name));
  (void)file;
  return best;
}

}  // namespace

Cloud parse_cloud(const std::string& bytes, const std::string& extension, const std::string& source,
                  std::vector<std::string>* warnings, const CloudUnits& units, double* metres_per_unit_used) {
  std::string ext = extension;
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  Cloud cloud;
  if (ext == ".ply") cloud = read_ply(bytes, source);
  else if (ext == ".pcd") cloud = read_pcd(bytes, source);
  else if (ext == ".txt" || ext == ".xyz" || ext == ".csv" || ext == ".pts") cloud = read_text(bytes, source);
  else throw InputError(source + ": unsupported cloud format '" + ext + "' (expected .ply, .pcd, .txt, .xyz or .csv)");
  if (cloud.points.empty()) throw InputError(source + ": the cloud has no points");
  // Keep normals only if every point has one.
  for (const Vec3& n : cloud.normals)
    if (n.isZero()) { cloud.normals.clear(); break; }
  std::vector<std::string> found;
  const double scale = units.automatic ? guess_metres_per_unit(cloud, units.viewpoint, source, found) : units.metres_per_unit;
  if (!(scale > 0) || !std::isfinite(scale)) throw std::invalid_argument("parse_cloud: metres_per_unit must be > 0");
  if (scale != 1.0)
    for (Vec3& p : cloud.points) p *= scale;
  if (metres_per_unit_used) *metres_per_unit_used = scale;
  check_shape(cloud, source, found);
  if (warnings) warnings->insert(warnings->end(), found.begin(), found.end());
  return cloud;
}

Cloud read_cloud(const fs::path& path, std::vector<std::string>* warnings, const CloudUnits& units,
                 double* metres_per_unit_used) {
  const std::string data = slurp(path);
  std::vector<std::string> found;
  Cloud cloud = parse_cloud(data, path.extension().string(), path.string(), &found, units, metres_per_unit_used);
  for (const auto& w : found) spdlog::warn("{}: {}", path.string(), w);
  if (warnings) warnings->insert(warnings->end(), found.begin(), found.end());
  return cloud;
}

void write_cloud_ply(const Cloud& cloud, const fs::path& path, PlyPrecision precision) {
  const bool normals = cloud.has_normals();
  const bool dbl = precision == PlyPrecision::kDouble;
  const char* type = dbl ? "double" : "float";
  std::string out = fmt::format("ply\nformat binary_little_endian 1.0\ncomment symgrasp cloud, metres\n"
                                "element vertex {}\nproperty {} x\nproperty {} y\nproperty {} z\n",
                                cloud.size(), type, type, type);
  if (normals) out += fmt::format("property {} nx\nproperty {} ny\nproperty {} nz\n", type, type, type);
  out += "end_header\n";
  const std::size_t header = out.size();
  const std::size_t fields = normals ? 6 : 3;
  const std::size_t stride = fields * (dbl ? sizeof(double) : sizeof(float));
  out.resize(header + cloud.size() * stride);
  char* p = out.data() + header;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    double v[6];
    for (int k = 0; k < 3; ++k) v[k] = cloud.points[i][k];
    if (normals)
      for (int k = 0; k < 3; ++k) v[3 + k] = cloud.normals[i][k];
    if (dbl) {
      std::memcpy(p, v, stride);  // x86-64 is little endian
    } else {
      float f[6];
      for (std::size_t k = 0; k < fields; ++k) f[k] = float(v[k]);
      std::memcpy(p, f, stride);
    }
    p += stride;
  }
  write_file_atomic(path.string(), out);
}

void write_cloud_pcd(const Cloud& cloud, const fs::path& path) {
  std::string out = fmt::format("# .PCD v0.7 - Point Cloud Data file format (symgrasp capture, metres)\nVERSION 0.7\n"
                                "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {}\nHEIGHT 1\n"
                                "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA ascii\n", cloud.size(), cloud.size());
  for (const Vec3& p : cloud.points) out += fmt::format("{:.9g} {:.9g} {:.9g}\n", p.x(), p.y(), p.z());
  write_file_atomic(path.string(), out);
}

void write_mesh_ply(const Mesh& mesh, const fs::path& path) {
  std::string out = fmt::format("ply\nformat binary_little_endian 1.0\ncomment symgrasp mesh, metres\n"
                                "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n"
                                "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
                                mesh.vertices.size(), mesh.faces.size());
  for (const Vec3& v : mesh.vertices) {
    const float f[3] = {float(v.x()), float(v.y()), float(v.z())};
    out.append(reinterpret_cast<const char*>(f), sizeof f);
  }
  for (const auto& face : mesh.faces) {
    out.push_back(char(3));
    const std::int32_t idx[3] = {face[0], face[1], face[2]};
    out.append(reinterpret_cast<const char*>(idx), sizeof idx);
  }
  write_file_atomic(path.string(), out);
}

}  // namespace symgrasp::io
