// Structural pre-check of mesh files before assimp reads them (docs/CONVENTIONS.md §6).
//
// Debian's assimp 5.2.5 crashes (SIGSEGV, failed assertions that abort) or loops forever on
// malformed PLY files, and silently clamps out-of-range OBJ/OFF indices or fills missing PLY
// coordinates with zeros (docs/BUILDING.md pitfall 15). Files from users are untrusted:
// PLY, OBJ, STL and OFF are parsed here completely, without assimp, and only a file that is
// well-formed from its first byte to its last face reaches the importer. Every loop is bounded by
// the bytes present (never by a count the file announces), so a hostile header cannot make this
// allocate or spin.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

#include "io/io.hpp"

namespace symgrasp::io {
namespace {

// Largest element count accepted: assimp stores counts in 32-bit unsigned ints, and faces index
// vertices with them; int is what Mesh uses.
constexpr std::uint64_t kMaxCount = std::uint64_t(std::numeric_limits<int>::max());

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string printable(std::string_view s, std::size_t max = 40) {
  std::string out;
  for (char c : s.substr(0, max)) out += (static_cast<unsigned char>(c) >= 32 && static_cast<unsigned char>(c) < 127) ? c : '?';
  if (s.size() > max) out += "...";
  return out;
}

// Splits text into lines ('\n', a trailing '\r' removed) and tokens (spaces and tabs).
class Lines {
 public:
  explicit Lines(std::string_view text, std::size_t first_line = 1) : text_(text), number_(first_line - 1) {}
  /// The next line, or false at the end. `number()` is its 1-based line number.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }
  std::size_t offset() const { return pos_; }  ///< byte offset of the next line

 private:
  std::string_view text_;
  std::size_t pos_ = 0, number_ = 0;
};

void split(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\v' || line[i] == '\f')) ++i;
    const std::size_t start = i;
    while (i < line.size() && !(line[i] == ' ' || line[i] == '\t' || line[i] == '\v' || line[i] == '\f')) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

// Whole-token number parsing (strtod/strtoll on a bounded copy: string_views are not terminated).
bool parse_double(std::string_view t, double& out) {
  if (t.empty() || t.size() > 64) return false;
  char buf[80];
  std::memcpy(buf, t.data(), t.size());
  buf[t.size()] = '\0';
  char* end = nullptr;
  out = std::strtod(buf, &end);
  return end == buf + t.size();
}

bool parse_integer(std::string_view t, long long& out) {
  if (t.empty() || t.size() > 24) return false;
  char buf[32];
  std::memcpy(buf, t.data(), t.size());
  buf[t.size()] = '\0';
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(buf, &end, 10);
  return end == buf + t.size() && errno == 0;
}

bool parse_count(std::string_view t, std::uint64_t& out) {
  long long v = 0;
  if (!parse_integer(t, v) || v < 0) return false;
  out = std::uint64_t(v);
  return true;
}

// ---------------------------------------------------------------------------------------------
// PLY (http://paulbourke.net/dataformats/ply/): ascii, binary_little_endian, binary_big_endian.

enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

bool ply_type(std::string_view name, PlyType& t) {
  static const std::pair<const char*, PlyType> names[] = {
      {"char", PlyType::kInt8},     {"int8", PlyType::kInt8},      {"uchar", PlyType::kUInt8},
      {"uint8", PlyType::kUInt8},   {"short", PlyType::kInt16},    {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUInt16}, {"uint16", PlyType::kUInt16},  {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},   {"uint", PlyType::kUInt32},    {"uint32", PlyType::kUInt32},
      {"float", PlyType::kFloat32}, {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [n, type] : names)
    if (name == n) { t = type; return true; }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::kInt8: case PlyType::kUInt8: return 1;
    case PlyType::kInt16: case PlyType::kUInt16: return 2;
    case PlyType::kInt32: case PlyType::kUInt32: case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 0;
}

bool ply_integer(PlyType t) { return t != PlyType::kFloat32 && t != PlyType::kFloat64; }

long long ply_min(PlyType t) {
  switch (t) {
    case PlyType::kInt8: return -128;
    case PlyType::kInt16: return -32768;
    case PlyType::kInt32: return std::numeric_limits<std::int32_t>::min();
    default: return 0;
  }
}

long long ply_max(PlyType t) {
  switch (t) {
    case PlyType::kInt8: return 127;
    case PlyType::kUInt8: return 255;
    case PlyType::kInt16: return 32767;
    case PlyType::kUInt16: return 65535;
    case PlyType::kInt32: return std::numeric_limits<std::int32_t>::max();
    default: return std::numeric_limits<std::uint32_t>::max();
  }
}

const char* ply_name(PlyType t) {
  switch (t) {
    case PlyType::kInt8: return "char";
    case PlyType::kUInt8: return "uchar";
    case PlyType::kInt16: return "short";
    case PlyType::kUInt16: return "ushort";
    case PlyType::kInt32: return "int";
    case PlyType::kUInt32: return "uint";
    case PlyType::kFloat32: return "float";
    case PlyType::kFloat64: return "double";
  }
  return "?";
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // the item type for lists
  bool list = false;
  PlyType count_type = PlyType::kUInt8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t line = 0;
  int x = -1, y = -1, z = -1;  // vertex coordinates
  int indices = -1;            // face index list
};

// Reads binary scalars of either byte order, bounds-checked.
class BinaryReader {
 public:
  BinaryReader(std::string_view data, bool big_endian) : data_(data), big_(big_endian) {}
  std::size_t remaining() const { return data_.size() - pos_; }
  std::size_t position() const { return pos_; }
  void skip(std::size_t n) { pos_ += n; }
  bool has(std::size_t n) const { return n <= remaining(); }

  double real(PlyType t) {
    // Assemble the value's bits in the file's byte order (no reinterpretation of unaligned memory).
    const std::size_t n = ply_size(t);
    std::uint64_t u = 0;
    for (std::size_t i = 0; i < n; ++i)
      u |= std::uint64_t(static_cast<unsigned char>(data_[pos_ + i])) << (8 * (big_ ? n - 1 - i : i));
    pos_ += n;
    switch (t) {
      case PlyType::kInt8: return double(std::int8_t(std::uint8_t(u)));
      case PlyType::kUInt8: return double(std::uint8_t(u));
      case PlyType::kInt16: return double(std::int16_t(std::uint16_t(u)));
      case PlyType::kUInt16: return double(std::uint16_t(u));
      case PlyType::kInt32: return double(std::int32_t(std::uint32_t(u)));
      case PlyType::kUInt32: return double(std::uint32_t(u));
      case PlyType::kFloat32: { const std::uint32_t w = std::uint32_t(u); float v; std::memcpy(&v, &w, 4); return v; }
      case PlyType::kFloat64: { double v; std::memcpy(&v, &u, 8); return v; }
    }
    return 0.0;
  }
  long long integer(PlyType t) {  // t is an integer type
    return static_cast<long long>(real(t));
  }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  bool big_;
};

// Builds geometry for the caller that asked for it (fan triangulation of polygons).
struct GeometrySink {
  Mesh* mesh = nullptr;
  void vertex(double x, double y, double z) {
    if (mesh) mesh->vertices.emplace_back(x, y, z);
  }
  void polygon(const std::vector<long long>& idx) {
    if (!mesh) return;
    for (std::size_t k = 1; k + 1 < idx.size(); ++k)
      mesh->faces.emplace_back(int(idx[0]), int(idx[k]), int(idx[k + 1]));
  }
};

void check_ply(std::string_view bytes, const std::string& source, MeshFileCheck& out, GeometrySink sink) {
  Lines lines(bytes);
  std::string_view line;
  std::vector<std::string_view> tok;
  if (!lines.next(line) || line != "ply")
    throw InputError(source + ": not a PLY file (the first line must be 'ply')");
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    for (char c : line)
      if (static_cast<unsigned char>(c) < 32 && c != '\t')
        throw InputError(fmt::format("{}:{}: binary bytes inside the PLY header (is 'end_header' missing?)", source, n));
    split(line, tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "end_header") {
      if (tok.size() != 1) throw InputError(fmt::format("{}:{}: 'end_header' takes no arguments", source, n));
      ended = true;
      break;
    }
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (!format.empty()) throw InputError(fmt::format("{}:{}: a second 'format' line", source, n));
      if (tok.size() != 3 || tok[2] != "1.0")
        throw InputError(fmt::format("{}:{}: expected 'format ascii|binary_little_endian|binary_big_endian 1.0'", source, n));
      format = std::string(tok[1]);
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        throw InputError(fmt::format("{}:{}: unknown PLY format '{}'", source, n, printable(tok[1])));
      continue;
    }
    if (key == "element") {
      PlyElement e;
      if (tok.size() != 3 || !parse_count(tok[2], e.count))
        throw InputError(fmt::format("{}:{}: expected 'element NAME COUNT' with a count >= 0", source, n));
      if (e.count > kMaxCount)
        throw InputError(fmt::format("{}:{}: element count {} is beyond the supported {}", source, n, e.count, kMaxCount));
      e.name = std::string(tok[1]);
      e.line = n;
      for (const auto& other : elements)
        if (other.name == e.name) throw InputError(fmt::format("{}:{}: element '{}' is declared twice", source, n, printable(e.name)));
      elements.push_back(std::move(e));
      continue;
    }
    if (key == "property") {
      if (elements.empty()) throw InputError(fmt::format("{}:{}: a property before any element", source, n));
      PlyProperty p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.list = true;
        if (!ply_type(tok[2], p.count_type) || !ply_integer(p.count_type))
          throw InputError(fmt::format("{}:{}: list count type '{}' is not an integer type", source, n, printable(tok[2])));
        if (!ply_type(tok[3], p.type))
          throw InputError(fmt::format("{}:{}: unknown PLY type '{}'", source, n, printable(tok[3])));
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3 && tok[1] != "list") {
        if (!ply_type(tok[1], p.type))
          throw InputError(fmt::format("{}:{}: unknown PLY type '{}'", source, n, printable(tok[1])));
        p.name = std::string(tok[2]);
      } else {
        throw InputError(fmt::format("{}:{}: expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'", source, n));
      }
      PlyElement& e = elements.back();
      for (const auto& other : e.properties)
        if (other.name == p.name)
          throw InputError(fmt::format("{}:{}: property '{}' of element '{}' is declared twice", source, n,
                                       printable(p.name), printable(e.name)));
      e.properties.push_back(std::move(p));
      continue;
    }
    throw InputError(fmt::format("{}:{}: '{}' is not a PLY header keyword", source, n, printable(key)));
  }
  if (!ended) throw InputError(source + ": the PLY header has no 'end_header' line (truncated, or not a PLY file)");
  if (format.empty()) throw InputError(source + ": the PLY header has no 'format' line");

  // What a mesh needs: vertex x y z (scalars) before the faces, faces as integer index lists.
  const PlyElement* vertex = nullptr;
  bool polygons = false;
  for (PlyElement& e : elements) {
    if (e.properties.empty())
      throw InputError(fmt::format("{}:{}: element '{}' has no properties", source, e.line, printable(e.name)));
    for (int i = 0; i < int(e.properties.size()); ++i) {
      const PlyProperty& p = e.properties[i];
      if (e.name == "vertex" && !p.list) {
        if (p.name == "x") e.x = i;
        if (p.name == "y") e.y = i;
        if (p.name == "z") e.z = i;
      }
      if (e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) e.indices = i;
    }
    if (e.name == "vertex") {
      if (e.x < 0 || e.y < 0 || e.z < 0)
        throw InputError(fmt::format("{}:{}: the vertex element lacks a scalar x, y or z property", source, e.line));
      vertex = &e;
    }
    // assimp 5.2.5 keeps one triangle of a whole 'tristrips' element and drops the rest, silently.
    if (e.name == "tristrips")
      throw InputError(fmt::format("{}:{}: triangle strips ('tristrips') are not supported (assimp 5.2.5 keeps one "
                                   "triangle of them): store the faces as a 'face' element", source, e.line));
    if (e.name == "face") {
      if (!vertex) throw InputError(fmt::format("{}:{}: element '{}' comes before the vertex element", source, e.line, e.name));
      if (e.indices < 0)
        throw InputError(fmt::format("{}:{}: element '{}' has no 'vertex_indices' list", source, e.line, e.name));
      if (!ply_integer(e.properties[e.indices].type))
        throw InputError(fmt::format("{}:{}: the vertex indices of '{}' are not of an integer type", source, e.line, e.name));
      polygons |= e.count > 0;
    }
  }
  if (!vertex || vertex->count == 0) throw InputError(source + ": the PLY file has no vertices");
  if (!polygons) throw InputError(source + ": the PLY file has no faces (a point cloud, not a mesh)");
  const long long vertex_count = static_cast<long long>(vertex->count);
  out.vertices = vertex->count;
  out.format = "ply " + format;

  std::vector<long long> idx;
  auto check_index = [&](long long i, const PlyElement& e, std::uint64_t item) {
    if (i < 0 || i >= vertex_count)
      throw InputError(fmt::format("{}: {} {} refers to vertex {}, but the file has {} vertices (indices start at 0)",
                                   source, e.name, item, i, vertex_count));
  };
  auto list_count_ok = [&](long long count, const PlyElement& e, std::uint64_t item, bool indices) {
    if (count < 0) throw InputError(fmt::format("{}: {} {}: negative list length {}", source, e.name, item, count));
    if (indices && count < 3)
      throw InputError(fmt::format("{}: face {} has {} corners (a face needs at least 3)", source, item, count));
  };

  if (format == "ascii") {
    Lines body(bytes.substr(lines.offset()), lines.number() + 1);
    for (const PlyElement& e : elements) {
      const bool is_vertex = &e == vertex, is_face = e.indices >= 0;
      for (std::uint64_t item = 0; item < e.count; ++item) {
        do {
          if (!body.next(line))
            throw InputError(fmt::format("{}: truncated: element '{}' announces {} items, the file ends at item {}",
                                         source, printable(e.name), e.count, item));
          split(line, tok);
        } while (tok.empty());
        const std::size_t n = body.number();
        std::size_t t = 0;
        double xyz[3] = {0, 0, 0};
        for (int pi = 0; pi < int(e.properties.size()); ++pi) {
          const PlyProperty& p = e.properties[pi];
          auto token = [&]() {
            if (t >= tok.size())
              throw InputError(fmt::format("{}:{}: {} {} ends early (no value for '{}')", source, n, e.name, item, printable(p.name)));
            return tok[t++];
          };
          auto integer = [&](PlyType type) {
            const std::string_view s = token();
            long long v = 0;
            if (!parse_integer(s, v) || v < ply_min(type) || v > ply_max(type))
              throw InputError(fmt::format("{}:{}: '{}' is not an integer of PLY type {} (property '{}')", source, n,
                                           printable(s), ply_name(type), printable(p.name)));
            return v;
          };
          auto real = [&](PlyType type) {
            if (ply_integer(type)) return double(integer(type));
            const std::string_view s = token();
            double v = 0;
            if (!parse_double(s, v))
              throw InputError(fmt::format("{}:{}: '{}' is not a number (property '{}')", source, n, printable(s), printable(p.name)));
            return v;
          };
          if (!p.list) {
            const double v = real(p.type);
            if (is_vertex && pi == e.x) xyz[0] = v;
            if (is_vertex && pi == e.y) xyz[1] = v;
            if (is_vertex && pi == e.z) xyz[2] = v;
            continue;
          }
          const long long count = integer(p.count_type);
          const bool indices = is_face && pi == e.indices;
          list_count_ok(count, e, item, indices);
          if (std::uint64_t(count) > tok.size() - t)
            throw InputError(fmt::format("{}:{}: {} {}: list '{}' announces {} values, the line holds {}", source, n,
                                         e.name, item, printable(p.name), count, tok.size() - t));
          idx.clear();
          for (long long k = 0; k < count; ++k) {
            if (!indices) {
              (void)real(p.type);
              continue;
            }
            const long long i = integer(p.type);
            check_index(i, e, item);
            idx.push_back(i);
          }
          if (indices) {
            ++out.faces;
            sink.polygon(idx);
          }
        }
        if (t != tok.size())
          throw InputError(fmt::format("{}:{}: {} {} has {} values more than the header declares", source, n, e.name,
                                       item, tok.size() - t));
        if (is_vertex) sink.vertex(xyz[0], xyz[1], xyz[2]);
      }
    }
    return;  // anything after the last element is ignored, as by assimp
  }

  BinaryReader in(bytes.substr(lines.offset()), format == "binary_big_endian");
  for (const PlyElement& e : elements) {
    const bool is_vertex = &e == vertex, is_face = e.indices >= 0;
    std::size_t fixed = 0;  // bytes of the scalar properties and list counts of one item
    bool has_list = false;
    for (const auto& p : e.properties) {
      fixed += p.list ? ply_size(p.count_type) : ply_size(p.type);
      has_list |= p.list;
    }
    // Every item takes at least `fixed` bytes: a count the bytes cannot hold is refused before
    // anything loops over it.
    if (e.count > in.remaining() / fixed)
      throw InputError(fmt::format("{}: truncated: element '{}' announces {} items of at least {} bytes, {} bytes are left",
                                   source, printable(e.name), e.count, fixed, in.remaining()));
    if (!has_list && !(is_vertex && sink.mesh)) {
      in.skip(std::size_t(e.count) * fixed);
      continue;
    }
    for (std::uint64_t item = 0; item < e.count; ++item) {
      double xyz[3] = {0, 0, 0};
      for (int pi = 0; pi < int(e.properties.size()); ++pi) {
        const PlyProperty& p = e.properties[pi];
        if (!p.list) {
          if (!in.has(ply_size(p.type)))
            throw InputError(fmt::format("{}: truncated inside {} {}", source, printable(e.name), item));
          const double v = in.real(p.type);
          if (is_vertex && pi == e.x) xyz[0] = v;
          if (is_vertex && pi == e.y) xyz[1] = v;
          if (is_vertex && pi == e.z) xyz[2] = v;
          continue;
        }
        if (!in.has(ply_size(p.count_type)))
          throw InputError(fmt::format("{}: truncated inside {} {}", source, printable(e.name), item));
        const long long count = in.integer(p.count_type);
        const bool indices = is_face && pi == e.indices;
        list_count_ok(count, e, item, indices);
        const std::size_t item_size = ply_size(p.type);
        if (std::uint64_t(count) > in.remaining() / item_size)
          throw InputError(fmt::format("{}: truncated: {} {} announces a list of {} values, {} bytes are left", source,
                                       printable(e.name), item, count, in.remaining()));
        if (!indices) {
          in.skip(std::size_t(count) * item_size);
          continue;
        }
        idx.clear();
        for (long long k = 0; k < count; ++k) {
          const long long i = in.integer(p.type);
          check_index(i, e, item);
          idx.push_back(i);
        }
        ++out.faces;
        sink.polygon(idx);
      }
      if (is_vertex) sink.vertex(xyz[0], xyz[1], xyz[2]);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Wavefront OBJ: v / vt / vn counts, and every index of f, l and p in range (1-based; negative
// indices count back from the latest element, as the specification says).

void check_obj(std::string_view bytes, const std::string& source, MeshFileCheck& out, GeometrySink sink) {
  struct Ref {
    long long index;
    std::size_t line;
    int kind;  // 0 v, 1 vt, 2 vn
  };
  static const char* kind_name[] = {"vertex", "texture coordinate", "normal"};
  long long counts[3] = {0, 0, 0};
  long long max_ref[3] = {0, 0, 0};
  std::size_t max_line[3] = {0, 0, 0};
  std::vector<std::string_view> tok;
  std::vector<long long> corners;
  std::vector<std::pair<std::size_t, std::vector<long long>>> pending;  // faces with forward references
  std::string joined;
  Lines lines(bytes);
  std::string_view line;
  std::size_t faces = 0;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    if (line.find('\0') != std::string_view::npos)
      throw InputError(fmt::format("{}:{}: a NUL byte: not a text OBJ file", source, n));
    if (!line.empty() && line.back() == '\\') {  // continuation lines
      joined.assign(line.substr(0, line.size() - 1));
      std::string_view more;
      while (lines.next(more)) {
        const bool again = !more.empty() && more.back() == '\\';
        joined.append(" ").append(more.substr(0, more.size() - (again ? 1 : 0)));
        if (!again) break;
      }
      line = joined;
    }
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    split(line, tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "v" || key == "vn" || key == "vt") {
      const std::size_t need = key == "vt" ? 1 : 3;
      double xyz[3] = {0, 0, 0};
      if (tok.size() < need + 1)
        throw InputError(fmt::format("{}:{}: '{}' needs {} numbers, found {}", source, n, key, need, tok.size() - 1));
      for (std::size_t k = 1; k < tok.size(); ++k) {
        double v = 0;
        if (!parse_double(tok[k], v))
          throw InputError(fmt::format("{}:{}: '{}' is not a number", source, n, printable(tok[k])));
        if (k <= 3) xyz[k - 1] = v;
      }
      const int kind = key == "v" ? 0 : key == "vt" ? 1 : 2;
      ++counts[kind];
      if (kind == 0) sink.vertex(xyz[0], xyz[1], xyz[2]);
      continue;
    }
    if (key != "f" && key != "l" && key != "p") continue;  // groups, materials, smoothing: not geometry
    const std::size_t min_corners = key == "f" ? 3 : key == "l" ? 2 : 1;
    if (tok.size() - 1 < min_corners)
      throw InputError(fmt::format("{}:{}: '{}' needs at least {} corners, found {}", source, n, key, min_corners, tok.size() - 1));
    corners.clear();
    bool forward = false;
    for (std::size_t k = 1; k < tok.size(); ++k) {
      // v, v/t, v//n, v/t/n
      std::string_view c = tok[k];
      for (int kind = 0; kind < 3; ++kind) {
        const std::size_t slash = c.find('/');
        const std::string_view part = c.substr(0, slash);
        if (!part.empty() || kind == 0) {
          long long i = 0;
          if (!parse_integer(part, i))
            throw InputError(fmt::format("{}:{}: '{}' is not a valid corner (v, v/t, v//n or v/t/n)", source, n, printable(tok[k])));
          if (i == 0) throw InputError(fmt::format("{}:{}: index 0 in '{}' (OBJ indices start at 1)", source, n, printable(tok[k])));
          if (i < 0) {
            const long long resolved = counts[kind] + i + 1;
            if (resolved < 1)
              throw InputError(fmt::format("{}:{}: relative {} index {} reaches before the first {} ({} defined so far)",
                                           source, n, kind_name[kind], i, kind_name[kind], counts[kind]));
            i = resolved;
          } else if (i > counts[kind]) {
            forward = true;  // checked against the final counts below
            if (i > max_ref[kind]) { max_ref[kind] = i; max_line[kind] = n; }
          }
          if (kind == 0) corners.push_back(i - 1);
        }
        if (slash == std::string_view::npos) break;
        c = c.substr(slash + 1);
        if (kind == 2) throw InputError(fmt::format("{}:{}: '{}' has more than three parts", source, n, printable(tok[k])));
      }
    }
    if (key == "f") {
      ++faces;
      if (forward) pending.emplace_back(n, corners);
      else sink.polygon(corners);
    }
  }
  for (int kind = 0; kind < 3; ++kind)
    if (max_ref[kind] > counts[kind])
      throw InputError(fmt::format("{}:{}: {} index {} is out of range (the file defines {})", source, max_line[kind],
                                   kind_name[kind], max_ref[kind], counts[kind]));
  for (const auto& [n, c] : pending) sink.polygon(c);
  if (counts[0] == 0) throw InputError(source + ": the OBJ file defines no vertices ('v' lines)");
  if (faces == 0) throw InputError(source + ": the OBJ file has no faces ('f' lines)");
  if (counts[0] > static_cast<long long>(kMaxCount))
    throw InputError(fmt::format("{}: {} vertices are beyond the supported {}", source, counts[0], kMaxCount));
  out.format = "obj";
  out.vertices = std::size_t(counts[0]);
  out.faces = faces;
}

// ---------------------------------------------------------------------------------------------
// STL: binary when the size is exactly 84 + 50 * facets (assimp's test), else ascii
// "solid ... facet normal ... outer loop vertex x3 endloop endfacet ... endsolid".

void check_stl(std::string_view bytes, const std::string& source, MeshFileCheck& out, GeometrySink sink) {
  if (bytes.size() >= 84) {
    std::uint32_t facets = 0;
    std::memcpy(&facets, bytes.data() + 80, 4);
    if (84 + 50 * std::uint64_t(facets) == bytes.size()) {
      if (facets == 0) throw InputError(source + ": the binary STL file has no facets");
      if (sink.mesh)
        for (std::uint32_t f = 0; f < facets; ++f) {
          const char* p = bytes.data() + 84 + 50 * std::size_t(f) + 12;
          float v[9];
          std::memcpy(v, p, sizeof v);
          for (int k = 0; k < 3; ++k) sink.vertex(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
          const int b = 3 * int(f);
          sink.mesh->faces.emplace_back(b, b + 1, b + 2);
        }
      out.format = "stl binary";
      out.vertices = 3 * std::size_t(facets);
      out.faces = facets;
      return;
    }
  }
  std::size_t start = 0;
  while (start < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[start]))) ++start;
  if (bytes.substr(start, 5) != "solid") {
    if (bytes.size() >= 84) {
      std::uint32_t facets = 0;
      std::memcpy(&facets, bytes.data() + 80, 4);
      throw InputError(fmt::format("{}: not an ascii STL (no 'solid') and not a binary STL: {} bytes, where {} facets "
                                   "need {} (truncated?)", source, bytes.size(), facets, 84 + 50 * std::uint64_t(facets)));
    }
    throw InputError(fmt::format("{}: not an STL file ({} bytes, no 'solid')", source, bytes.size()));
  }
  // Ascii: a token stream; the solid's name is the rest of its line.
  Lines lines(bytes);
  std::string_view line;
  std::vector<std::string_view> tok;
  enum class Want { kSolid, kFacetOrEnd, kNormal, kOuter, kVertexOrEndloop, kEndfacet, kName } want = Want::kSolid;
  std::size_t facets = 0, vertices_in_facet = 0, vertices = 0;
  bool ended = false;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    split(line, tok);
    for (std::size_t i = 0; i < tok.size(); ++i) {
      const std::string_view t = tok[i];
      auto fail = [&](const char* expected) {
        throw InputError(fmt::format("{}:{}: expected {} in the ascii STL, found '{}'", source, n, expected, printable(t)));
      };
      auto numbers = [&](std::size_t count, double* v) {
        if (i + count >= tok.size())
          throw InputError(fmt::format("{}:{}: '{}' needs {} numbers on its line", source, n, printable(t), count));
        for (std::size_t k = 0; k < count; ++k)
          if (!parse_double(tok[i + 1 + k], v[k]))
            throw InputError(fmt::format("{}:{}: '{}' is not a number", source, n, printable(tok[i + 1 + k])));
        i += count;
      };
      switch (want) {
        case Want::kSolid:
          if (t != "solid") fail("'solid'");
          ended = false;
          i = tok.size();  // the name
          want = Want::kFacetOrEnd;
          break;
        case Want::kFacetOrEnd:
          if (t == "endsolid") { ended = true; want = Want::kName; i = tok.size(); break; }
          if (t != "facet") fail("'facet' or 'endsolid'");
          want = Want::kNormal;
          break;
        case Want::kNormal: {
          if (t != "normal") fail("'normal'");
          double v[3];
          numbers(3, v);
          want = Want::kOuter;
          break;
        }
        case Want::kOuter:
          if (t != "outer" || i + 1 >= tok.size() || tok[i + 1] != "loop") fail("'outer loop'");
          ++i;
          vertices_in_facet = 0;
          want = Want::kVertexOrEndloop;
          break;
        case Want::kVertexOrEndloop: {
          if (t == "endloop") {
            if (vertices_in_facet != 3)
              throw InputError(fmt::format("{}:{}: facet {} has {} vertices (an STL facet has 3)", source, n, facets + 1,
                                           vertices_in_facet));
            want = Want::kEndfacet;
            break;
          }
          if (t != "vertex") fail("'vertex' or 'endloop'");
          double v[3];
          numbers(3, v);
          if (++vertices_in_facet > 3)
            throw InputError(fmt::format("{}:{}: facet {} has more than 3 vertices", source, n, facets + 1));
          sink.vertex(v[0], v[1], v[2]);
          ++vertices;
          break;
        }
        case Want::kEndfacet:
          if (t != "endfacet") fail("'endfacet'");
          if (sink.mesh) {
            const int b = 3 * int(facets);
            sink.mesh->faces.emplace_back(b, b + 1, b + 2);
          }
          ++facets;
          want = Want::kFacetOrEnd;
          break;
        case Want::kName:  // after endsolid: another solid may follow
          if (t != "solid") fail("'solid' or the end of the file");
          i = tok.size();
          want = Want::kFacetOrEnd;
          ended = false;
          break;
      }
    }
  }
  if (!ended) throw InputError(source + ": truncated: the ascii STL ends before 'endsolid'");
  if (facets == 0) throw InputError(source + ": the ascii STL file has no facets");
  out.format = "stl ascii";
  out.vertices = vertices;
  out.faces = facets;
}

// ---------------------------------------------------------------------------------------------
// OFF: "OFF" (or COFF, NOFF, CNOFF), "nv nf ne", nv vertex lines, nf face lines "k i1 .. ik".

void check_off(std::string_view bytes, const std::string& source, MeshFileCheck& out, GeometrySink sink) {
  Lines lines(bytes);
  std::string_view line;
  std::vector<std::string_view> tok;
  auto next = [&](const char* what) {
    while (lines.next(line)) {
      if (line.find('\0') != std::string_view::npos)
        throw InputError(fmt::format("{}:{}: a NUL byte: not a text OFF file", source, lines.number()));
      const std::size_t hash = line.find('#');
      split(hash == std::string_view::npos ? line : line.substr(0, hash), tok);
      if (!tok.empty()) return;
    }
    throw InputError(fmt::format("{}: truncated: the file ends before {}", source, what));
  };
  next("the OFF header");
  const std::string_view magic = tok[0];
  if (magic != "OFF" && magic != "COFF" && magic != "NOFF" && magic != "CNOFF")
    throw InputError(fmt::format("{}:{}: expected the OFF header ('OFF', 'COFF', 'NOFF' or 'CNOFF'), found '{}'", source,
                                 lines.number(), printable(magic)));
  std::vector<std::string_view> counts(tok.begin() + 1, tok.end());
  if (counts.empty()) {
    next("the vertex and face counts");
    counts = tok;
  }
  std::uint64_t nv = 0, nf = 0, ne = 0;
  if (counts.size() < 2 || counts.size() > 3 || !parse_count(counts[0], nv) || !parse_count(counts[1], nf) ||
      (counts.size() == 3 && !parse_count(counts[2], ne)))
    throw InputError(fmt::format("{}:{}: expected 'VERTICES FACES [EDGES]' (integers >= 0)", source, lines.number()));
  if (nv > kMaxCount || nf > kMaxCount)
    throw InputError(fmt::format("{}:{}: counts {} and {} are beyond the supported {}", source, lines.number(), nv, nf, kMaxCount));
  if (nv == 0) throw InputError(source + ": the OFF file has no vertices");
  if (nf == 0) throw InputError(source + ": the OFF file has no faces");
  // Each vertex line needs at least 6 bytes ("0 0 0\n"), each face 8: refuse counts the file cannot hold.
  if (nv > bytes.size() / 6 || nf > bytes.size() / 8)
    throw InputError(fmt::format("{}: truncated: {} vertices and {} faces announced in {} bytes", source, nv, nf, bytes.size()));
  for (std::uint64_t i = 0; i < nv; ++i) {
    next("the last vertex");
    double v[3];
    if (tok.size() < 3)
      throw InputError(fmt::format("{}:{}: vertex {} needs x y z", source, lines.number(), i));
    for (int k = 0; k < 3; ++k)
      if (!parse_double(tok[k], v[k]))
        throw InputError(fmt::format("{}:{}: '{}' is not a number", source, lines.number(), printable(tok[k])));
    sink.vertex(v[0], v[1], v[2]);
  }
  std::vector<long long> idx;
  for (std::uint64_t f = 0; f < nf; ++f) {
    next("the last face");
    long long k = 0;
    if (!parse_integer(tok[0], k) || k < 3)
      throw InputError(fmt::format("{}:{}: face {} must start with its corner count (at least 3), found '{}'", source,
                                   lines.number(), f, printable(tok[0])));
    if (std::uint64_t(k) > tok.size() - 1)
      throw InputError(fmt::format("{}:{}: face {} announces {} corners, the line holds {}", source, lines.number(), f, k,
                                   tok.size() - 1));
    idx.clear();
    for (long long c = 1; c <= k; ++c) {
      long long i = 0;
      if (!parse_integer(tok[std::size_t(c)], i) || i < 0 || std::uint64_t(i) >= nv)
        throw InputError(fmt::format("{}:{}: face {} refers to vertex '{}', but the file has {} vertices (indices start at 0)",
                                     source, lines.number(), f, printable(tok[std::size_t(c)]), nv));
      idx.push_back(i);
    }
    sink.polygon(idx);
  }
  out.format = "off";
  out.vertices = nv;
  out.faces = nf;
}

}  // namespace

bool mesh_format_is_checked(const std::string& extension) {
  const std::string e = lower(extension);
  return e == ".ply" || e == ".obj" || e == ".stl" || e == ".off";
}

MeshFileCheck check_mesh_file(std::string_view bytes, const std::string& extension, const std::string& source,
                              bool keep_geometry) {
  MeshFileCheck out;
  GeometrySink sink;
  if (keep_geometry) sink.mesh = &out.geometry;
  const std::string e = lower(extension);
  if (bytes.empty()) throw InputError(source + ": mesh file is empty");
  if (e == ".ply") check_ply(bytes, source, out, sink);
  else if (e == ".obj") check_obj(bytes, source, out, sink);
  else if (e == ".stl") check_stl(bytes, source, out, sink);
  else if (e == ".off") check_off(bytes, source, out, sink);
  return out;  // other formats: not checked (format "")
}

}  // namespace symgrasp::io
