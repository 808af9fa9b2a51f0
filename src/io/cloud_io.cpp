// Point clouds from and to files: PLY, PCD and plain text in; binary PLY out (readable by PCL,
// CloudCompare, MeshLab, Open3D). Written by hand: assimp drops face-less PLY vertices and PCL's
// io module drags in VTK.
#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/io.hpp"

namespace symgrasp::io {
namespace {

struct Property {
  std::string name, type;  // type: float, double, uchar, int, ...
};

std::size_t type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double read_binary(const char* p, const std::string& t) {
  if (t == "float" || t == "float32") { float f; std::memcpy(&f, p, 4); return f; }
  if (t == "double" || t == "float64") { double d; std::memcpy(&d, p, 8); return d; }
  if (t == "int" || t == "int32") { std::int32_t v; std::memcpy(&v, p, 4); return v; }
  if (t == "uint" || t == "uint32") { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
  if (t == "short" || t == "int16") { std::int16_t v; std::memcpy(&v, p, 2); return v; }
  if (t == "ushort" || t == "uint16") { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
  if (t == "char" || t == "int8") return double(static_cast<signed char>(*p));
  return double(static_cast<unsigned char>(*p));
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
  const Vec3 p(v[c.x], v[c.y], v[c.z]);
  if (!p.allFinite()) throw InputError(where + ": point coordinates include NaN or Inf");
  cloud.points.push_back(p);
  if (c.has_normals()) {
    Vec3 n(v[c.nx], v[c.ny], v[c.nz]);
    if (n.allFinite() && n.norm() > 1e-12) n.normalize();
    else n = Vec3::Zero();  // unknown normal: dropped below
    cloud.normals.push_back(n);
  }
}

std::string slurp(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string() + ": cloud file not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(path.string() + ": not a regular file (a cloud file was expected)");
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Cloud read_ply(const std::string& data, const std::string& file) {
  std::istringstream in(data);
  std::string line, format;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0) throw InputError(file + ": not a PLY file (no 'ply' magic)");
  std::size_t vertices = 0;
  std::vector<Property> props;
  bool in_vertex = false, other_before_vertex = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") ls >> format;
    else if (word == "element") {
      std::string name;
      std::size_t count;
      ls >> name >> count;
      in_vertex = name == "vertex";
      if (in_vertex) vertices = count;
      else if (vertices == 0 && count > 0) other_before_vertex = true;
    } else if (word == "property" && in_vertex) {
      std::string type, name;
      ls >> type;
      if (type == "list") throw InputError(file + ": list properties in the vertex element are not supported");
      ls >> name;
      if (type_size(type) == 0) throw InputError(file + ": unknown PLY property type '" + type + "'");
      props.push_back({name, type});
    } else if (word == "end_header") break;
  }
  if (other_before_vertex) throw InputError(file + ": the vertex element must come first");
  std::vector<std::string> names;
  for (const auto& p : props) names.push_back(p.name);
  const Columns c = find_columns(names, file);
  Cloud cloud;
  std::vector<double> v(props.size());
  if (format == "ascii") {
    for (std::size_t i = 0; i < vertices; ++i) {
      for (auto& x : v)
        if (!(in >> x)) throw InputError(fmt::format("{}: vertex {} is truncated or not numeric", file, i + 1));
      add_point(cloud, v, c, fmt::format("{}: vertex {}", file, i + 1));
    }
  } else if (format == "binary_little_endian") {
    std::size_t stride = 0;
    for (const auto& p : props) stride += type_size(p.type);
    const std::size_t offset = std::size_t(in.tellg());
    if (data.size() < offset + vertices * stride)
      throw InputError(fmt::format("{}: truncated: {} vertices of {} bytes announced", file, vertices, stride));
    const char* base = data.data() + offset;
    for (std::size_t i = 0; i < vertices; ++i) {
      std::size_t at = 0;
      for (std::size_t k = 0; k < props.size(); ++k) {
        v[k] = read_binary(base + i * stride + at, props[k].type);
        at += type_size(props[k].type);
      }
      add_point(cloud, v, c, fmt::format("{}: vertex {}", file, i + 1));
    }
  } else {
    throw InputError(file + ": PLY format '" + format + "' is not supported (ascii or binary_little_endian)");
  }
  return cloud;
}

Cloud read_pcd(const std::string& data, const std::string& file) {
  std::istringstream in(data);
  std::string line, encoding;
  std::vector<std::string> fields, types;
  std::vector<std::size_t> sizes, counts;
  std::size_t points = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    std::string item;
    if (key == "FIELDS") while (ls >> item) fields.push_back(item);
    else if (key == "SIZE") while (ls >> item) sizes.push_back(std::stoul(item));
    else if (key == "TYPE") while (ls >> item) types.push_back(item);
    else if (key == "COUNT") while (ls >> item) counts.push_back(std::stoul(item));
    else if (key == "POINTS") ls >> points;
    else if (key == "DATA") { ls >> encoding; break; }
  }
  if (fields.empty() || encoding.empty()) throw InputError(file + ": not a PCD file (no FIELDS or DATA line)");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() || counts.size() != fields.size())
    throw InputError(file + ": FIELDS, SIZE, TYPE and COUNT disagree in length");
  // Expand multi-count fields into columns.
  std::vector<std::string> names;
  std::vector<std::string> col_types;
  for (std::size_t i = 0; i < fields.size(); ++i)
    for (std::size_t k = 0; k < counts[i]; ++k) {
      names.push_back(counts[i] == 1 ? fields[i] : fields[i] + "_" + std::to_string(k));
      const std::string t = types[i] == "F" ? (sizes[i] == 8 ? "double" : "float")
                          : types[i] == "U" ? (sizes[i] == 1 ? "uchar" : sizes[i] == 2 ? "ushort" : "uint")
                                            : (sizes[i] == 1 ? "char" : sizes[i] == 2 ? "short" : "int");
      col_types.push_back(t);
    }
  const Columns c = find_columns(names, file);
  Cloud cloud;
  std::vector<double> v(names.size());
  if (encoding == "ascii") {
    for (std::size_t i = 0; i < points; ++i) {
      for (auto& x : v) {
        std::string tok;
        if (!(in >> tok)) throw InputError(fmt::format("{}: point {} is truncated", file, i + 1));
        x = tok == "nan" || tok == "NaN" ? std::nan("") : std::strtod(tok.c_str(), nullptr);
      }
      if (!Vec3(v[c.x], v[c.y], v[c.z]).allFinite()) continue;  // PCD marks missing points with NaN
      add_point(cloud, v, c, fmt::format("{}: point {}", file, i + 1));
    }
  } else if (encoding == "binary") {
    std::size_t stride = 0;
    for (const auto& t : col_types) stride += type_size(t);
    const std::size_t offset = std::size_t(in.tellg());
    if (data.size() < offset + points * stride) throw InputError(file + ": truncated binary PCD data");
    for (std::size_t i = 0; i < points; ++i) {
      std::size_t at = 0;
      for (std::size_t k = 0; k < v.size(); ++k) {
        v[k] = read_binary(data.data() + offset + i * stride + at, col_types[k]);
        at += type_size(col_types[k]);
      }
      if (!Vec3(v[c.x], v[c.y], v[c.z]).allFinite()) continue;
      add_point(cloud, v, c, fmt::format("{}: point {}", file, i + 1));
    }
  } else {
    throw InputError(file + ": PCD DATA '" + encoding + "' is not supported (ascii or binary)");
  }
  return cloud;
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
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (!end || *end) {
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

}  // namespace

Cloud read_cloud(const fs::path& path) {
  const std::string data = slurp(path);
  const std::string file = path.string();
  std::string ext = path.extension().string();
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  Cloud cloud;
  if (ext == ".ply") cloud = read_ply(data, file);
  else if (ext == ".pcd") cloud = read_pcd(data, file);
  else if (ext == ".txt" || ext == ".xyz" || ext == ".csv" || ext == ".pts") cloud = read_text(data, file);
  else throw InputError(file + ": unsupported cloud format '" + ext + "' (expected .ply, .pcd, .txt, .xyz or .csv)");
  if (cloud.points.empty()) throw InputError(file + ": the cloud has no points");
  // Keep normals only if every point has one.
  for (const Vec3& n : cloud.normals)
    if (n.isZero()) { cloud.normals.clear(); break; }
  return cloud;
}

void write_cloud_ply(const Cloud& cloud, const fs::path& path) {
  const bool normals = cloud.has_normals();
  std::string out = fmt::format("ply\nformat binary_little_endian 1.0\ncomment symgrasp cloud, metres\n"
                                "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n",
                                cloud.size());
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "end_header\n";
  const std::size_t header = out.size();
  const std::size_t stride = (normals ? 6 : 3) * sizeof(float);
  out.resize(header + cloud.size() * stride);
  char* p = out.data() + header;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    float v[6];
    for (int k = 0; k < 3; ++k) v[k] = float(cloud.points[i][k]);
    if (normals)
      for (int k = 0; k < 3; ++k) v[3 + k] = float(cloud.normals[i][k]);
    std::memcpy(p, v, stride);  // x86-64 is little endian
    p += stride;
  }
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
