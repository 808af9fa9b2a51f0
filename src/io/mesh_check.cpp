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
#include <cstring>
#include <string_view>

#include "io/io.hpp"
#include "io/ply_format.hpp"
#include "io/text_scan.hpp"

namespace symgrasp::io {
namespace {

using text::Lines;
using text::parse_count;
using text::parse_double;
using text::parse_integer;
using text::printable;
using text::split;
using namespace ply;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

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

// ---------------------------------------------------------------------------------------------
// PLY (ply_format.hpp): the header read strictly, then every item of every element, ascii or
// binary of either byte order.

/// Where a mesh is in a PLY header: the vertex element's x y z, the face element's index list.
struct PlyMeshLayout {
  const PlyElement* vertex = nullptr;
  int x = -1, y = -1, z = -1;  ///< property indices of the vertex coordinates
  const PlyElement* face = nullptr;
  int indices = -1;  ///< property index of the face's vertex_indices list
  long long vertex_count = 0;
};

/// What a mesh needs of the header: vertex x y z (scalars) before the faces, faces as integer
/// index lists, at least one vertex and one face; checked element by element in file order.
PlyMeshLayout find_ply_mesh_layout(const PlyHeader& header, const std::string& source) {
  PlyMeshLayout m;
  bool polygons = false;
  for (const PlyElement& e : header.elements) {
    if (e.properties.empty())
      throw InputError(fmt::format("{}:{}: element '{}' has no properties", source, e.line, printable(e.name)));
    int x = -1, y = -1, z = -1, indices = -1;
    for (int i = 0; i < int(e.properties.size()); ++i) {
      const PlyProperty& p = e.properties[i];
      if (e.name == "vertex" && !p.list) {
        if (p.name == "x") x = i;
        if (p.name == "y") y = i;
        if (p.name == "z") z = i;
      }
      if (e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = i;
    }
    if (e.name == "vertex") {
      if (x < 0 || y < 0 || z < 0)
        throw InputError(fmt::format("{}:{}: the vertex element lacks a scalar x, y or z property", source, e.line));
      m.vertex = &e, m.x = x, m.y = y, m.z = z;
    }
    // assimp 5.2.5 keeps one triangle of a whole 'tristrips' element and drops the rest, silently.
    if (e.name == "tristrips")
      throw InputError(fmt::format("{}:{}: triangle strips ('tristrips') are not supported (assimp 5.2.5 keeps one "
                                   "triangle of them): store the faces as a 'face' element", source, e.line));
    if (e.name == "face") {
      if (!m.vertex) throw InputError(fmt::format("{}:{}: element '{}' comes before the vertex element", source, e.line, e.name));
      if (indices < 0)
        throw InputError(fmt::format("{}:{}: element '{}' has no 'vertex_indices' list", source, e.line, e.name));
      if (!ply_integer(e.properties[indices].type))
        throw InputError(fmt::format("{}:{}: the vertex indices of '{}' are not of an integer type", source, e.line, e.name));
      m.face = &e, m.indices = indices;
      polygons |= e.count > 0;
    }
  }
  if (!m.vertex || m.vertex->count == 0) throw InputError(source + ": the PLY file has no vertices");
  if (!polygons) throw InputError(source + ": the PLY file has no faces (a point cloud, not a mesh)");
  m.vertex_count = static_cast<long long>(m.vertex->count);
  return m;
}

/// A face corner names one of the file's vertices (0-based).
void check_vertex_index(long long i, const PlyMeshLayout& m, const PlyElement& e, std::uint64_t item,
                        const std::string& source) {
  if (i < 0 || i >= m.vertex_count)
    throw InputError(fmt::format("{}: {} {} refers to vertex {}, but the file has {} vertices (indices start at 0)",
                                 source, e.name, item, i, m.vertex_count));
}

/// A list length is >= 0, and a face's is at least 3.
void check_list_count(long long count, const PlyElement& e, std::uint64_t item, bool indices, const std::string& source) {
  if (count < 0) throw InputError(fmt::format("{}: {} {}: negative list length {}", source, e.name, item, count));
  if (indices && count < 3)
    throw InputError(fmt::format("{}: face {} has {} corners (a face needs at least 3)", source, item, count));
}

/// The values of one ascii item (one line), read property by property with range checks.
struct AsciiPlyItem {
  const std::vector<std::string_view>& tok;
  std::size_t n;  ///< line number
  const PlyElement& e;
  std::uint64_t item;
  const std::string& source;
  std::size_t t = 0;  ///< next token

  /// The next token, for property `p`.
  std::string_view token(const PlyProperty& p) {
    if (t >= tok.size())
      throw InputError(fmt::format("{}:{}: {} {} ends early (no value for '{}')", source, n, e.name, item, printable(p.name)));
    return tok[t++];
  }
  /// The next token as an integer within the range of `type`.
  long long integer(PlyType type, const PlyProperty& p) {
    const std::string_view s = token(p);
    long long v = 0;
    if (!parse_integer(s, v) || v < ply_min(type) || v > ply_max(type))
      throw InputError(fmt::format("{}:{}: '{}' is not an integer of PLY type {} (property '{}')", source, n,
                                   printable(s), ply_name(type), printable(p.name)));
    return v;
  }
  /// The next token as a value of `type` (integer types range-checked).
  double real(PlyType type, const PlyProperty& p) {
    if (ply_integer(type)) return double(integer(type, p));
    const std::string_view s = token(p);
    double v = 0;
    if (!parse_double(s, v))
      throw InputError(fmt::format("{}:{}: '{}' is not a number (property '{}')", source, n, printable(s), printable(p.name)));
    return v;
  }
};

/// One ascii item: every property's values, face corners checked against the vertex count, no
/// values left over; hands vertices and faces to the sink.
void read_ascii_ply_item(AsciiPlyItem& in, const PlyMeshLayout& m, MeshFileCheck& out, GeometrySink& sink,
                         std::vector<long long>& idx) {
  const PlyElement& e = in.e;
  const bool is_vertex = &e == m.vertex, is_face = &e == m.face;
  double xyz[3] = {0, 0, 0};
  for (int pi = 0; pi < int(e.properties.size()); ++pi) {
    const PlyProperty& p = e.properties[pi];
    if (!p.list) {
      const double v = in.real(p.type, p);
      if (is_vertex && pi == m.x) xyz[0] = v;
      if (is_vertex && pi == m.y) xyz[1] = v;
      if (is_vertex && pi == m.z) xyz[2] = v;
      continue;
    }
    const long long count = in.integer(p.count_type, p);
    const bool indices = is_face && pi == m.indices;
    check_list_count(count, e, in.item, indices, in.source);
    if (std::uint64_t(count) > in.tok.size() - in.t)
      throw InputError(fmt::format("{}:{}: {} {}: list '{}' announces {} values, the line holds {}", in.source, in.n,
                                   e.name, in.item, printable(p.name), count, in.tok.size() - in.t));
    idx.clear();
    for (long long k = 0; k < count; ++k) {
      if (!indices) {
        (void)in.real(p.type, p);
        continue;
      }
      const long long i = in.integer(p.type, p);
      check_vertex_index(i, m, e, in.item, in.source);
      idx.push_back(i);
    }
    if (indices) {
      ++out.faces;
      sink.polygon(idx);
    }
  }
  if (in.t != in.tok.size())
    throw InputError(fmt::format("{}:{}: {} {} has {} values more than the header declares", in.source, in.n, e.name,
                                 in.item, in.tok.size() - in.t));
  if (is_vertex) sink.vertex(xyz[0], xyz[1], xyz[2]);
}

/// The ascii body: each item on its own (non-blank) line, element after element. Anything after
/// the last element is ignored, as by assimp.
void read_ascii_ply_mesh(std::string_view bytes, const PlyHeader& header, const PlyMeshLayout& m,
                         const std::string& source, MeshFileCheck& out, GeometrySink& sink) {
  Lines body(bytes.substr(header.body), header.body_line);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<long long> idx;
  for (const PlyElement& e : header.elements) {
    for (std::uint64_t item = 0; item < e.count; ++item) {
      do {
        if (!body.next(line))
          throw InputError(fmt::format("{}: truncated: element '{}' announces {} items, the file ends at item {}",
                                       source, printable(e.name), e.count, item));
        split(line, tok);
      } while (tok.empty());
      AsciiPlyItem in{tok, body.number(), e, item, source};
      read_ascii_ply_item(in, m, out, sink, idx);
    }
  }
}

/// One binary item: every property's values, face corners checked against the vertex count;
/// lists other than the face indices are skipped by their length.
void read_binary_ply_item(BinaryReader& in, const PlyElement& e, std::uint64_t item, const PlyMeshLayout& m,
                          const std::string& source, MeshFileCheck& out, GeometrySink& sink, std::vector<long long>& idx) {
  const bool is_vertex = &e == m.vertex, is_face = &e == m.face;
  double xyz[3] = {0, 0, 0};
  for (int pi = 0; pi < int(e.properties.size()); ++pi) {
    const PlyProperty& p = e.properties[pi];
    if (!p.list) {
      if (!in.has(ply_size(p.type)))
        throw InputError(fmt::format("{}: truncated inside {} {}", source, printable(e.name), item));
      const double v = in.real(p.type);
      if (is_vertex && pi == m.x) xyz[0] = v;
      if (is_vertex && pi == m.y) xyz[1] = v;
      if (is_vertex && pi == m.z) xyz[2] = v;
      continue;
    }
    if (!in.has(ply_size(p.count_type)))
      throw InputError(fmt::format("{}: truncated inside {} {}", source, printable(e.name), item));
    const long long count = in.integer(p.count_type);
    const bool indices = is_face && pi == m.indices;
    check_list_count(count, e, item, indices, source);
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
      check_vertex_index(i, m, e, item, source);
      idx.push_back(i);
    }
    ++out.faces;
    sink.polygon(idx);
  }
  if (is_vertex) sink.vertex(xyz[0], xyz[1], xyz[2]);
}

/// The binary body, element after element. Every item takes at least the bytes of its scalars
/// and list counts: a count the bytes left cannot hold is refused before anything loops over it.
/// Elements without lists are skipped whole unless their vertices are wanted.
void read_binary_ply_mesh(std::string_view bytes, const PlyHeader& header, const PlyMeshLayout& m,
                          const std::string& source, MeshFileCheck& out, GeometrySink& sink) {
  BinaryReader in(bytes.substr(header.body), header.format == "binary_big_endian");
  std::vector<long long> idx;
  for (const PlyElement& e : header.elements) {
    std::size_t fixed = 0;  // bytes of the scalar properties and list counts of one item
    bool has_list = false;
    for (const auto& p : e.properties) {
      fixed += p.list ? ply_size(p.count_type) : ply_size(p.type);
      has_list |= p.list;
    }
    if (e.count > in.remaining() / fixed)
      throw InputError(fmt::format("{}: truncated: element '{}' announces {} items of at least {} bytes, {} bytes are left",
                                   source, printable(e.name), e.count, fixed, in.remaining()));
    if (!has_list && !(&e == m.vertex && sink.mesh)) {
      in.skip(std::size_t(e.count) * fixed);
      continue;
    }
    for (std::uint64_t item = 0; item < e.count; ++item) read_binary_ply_item(in, e, item, m, source, out, sink, idx);
  }
}

void check_ply(std::string_view bytes, const std::string& source, MeshFileCheck& out, GeometrySink sink) {
  const PlyHeader header = read_ply_header(bytes, source, PlyReading::kStrict);
  const PlyMeshLayout m = find_ply_mesh_layout(header, source);
  out.vertices = m.vertex->count;
  out.format = "ply " + header.format;
  if (header.format == "ascii") read_ascii_ply_mesh(bytes, header, m, source, out, sink);
  else read_binary_ply_mesh(bytes, header, m, source, out, sink);
}
// ---------------------------------------------------------------------------------------------
// Wavefront OBJ: v / vt / vn counts, and every index of f, l and p in range (1-based; negative
// indices count back from the latest element, as the specification says).

const char* const kObjKindName[] = {"vertex", "texture coordinate", "normal"};

/// What an OBJ file has defined so far, by kind (0 v, 1 vt, 2 vn), and the forward references
/// to check against the final counts.
struct ObjState {
  long long counts[3] = {0, 0, 0};
  long long max_ref[3] = {0, 0, 0};     ///< largest index beyond the count where it was used
  std::size_t max_line[3] = {0, 0, 0};  ///< the line of that index
  std::size_t faces = 0;
  std::vector<std::pair<std::size_t, std::vector<long long>>> pending;  ///< faces with forward references
};

/// The logical line that starts with `line`: continuation lines (a trailing '\') joined into
/// `joined`, the '#' comment cut.
std::string_view logical_obj_line(Lines& lines, std::string_view line, std::string& joined) {
  if (!line.empty() && line.back() == '\\') {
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
  return line;
}

/// A `v`, `vt` or `vn` line: its numbers (3, 1 or 3 at least), counted; vertices to the sink.
void read_obj_vertex(const std::vector<std::string_view>& tok, std::size_t n, const std::string& source, ObjState& s,
                     GeometrySink& sink) {
  const std::string_view key = tok[0];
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
  ++s.counts[kind];
  if (kind == 0) sink.vertex(xyz[0], xyz[1], xyz[2]);
}

/// One corner (v, v/t, v//n or v/t/n): each index non-zero, a negative one resolved against the
/// count so far; its vertex (0-based) appended to `corners`. True when it refers forward.
bool read_obj_corner(std::string_view token, std::size_t n, const std::string& source, ObjState& s,
                     std::vector<long long>& corners) {
  bool forward = false;
  std::string_view c = token;
  for (int kind = 0; kind < 3; ++kind) {
    const std::size_t slash = c.find('/');
    const std::string_view part = c.substr(0, slash);
    if (!part.empty() || kind == 0) {
      long long i = 0;
      if (!parse_integer(part, i))
        throw InputError(fmt::format("{}:{}: '{}' is not a valid corner (v, v/t, v//n or v/t/n)", source, n, printable(token)));
      if (i == 0) throw InputError(fmt::format("{}:{}: index 0 in '{}' (OBJ indices start at 1)", source, n, printable(token)));
      if (i < 0) {
        const long long resolved = s.counts[kind] + i + 1;
        if (resolved < 1)
          throw InputError(fmt::format("{}:{}: relative {} index {} reaches before the first {} ({} defined so far)",
                                       source, n, kObjKindName[kind], i, kObjKindName[kind], s.counts[kind]));
        i = resolved;
      } else if (i > s.counts[kind]) {
        forward = true;  // checked against the final counts
        if (i > s.max_ref[kind]) { s.max_ref[kind] = i; s.max_line[kind] = n; }
      }
      if (kind == 0) corners.push_back(i - 1);
    }
    if (slash == std::string_view::npos) break;
    c = c.substr(slash + 1);
    if (kind == 2) throw InputError(fmt::format("{}:{}: '{}' has more than three parts", source, n, printable(token)));
  }
  return forward;
}

/// An `f`, `l` or `p` line: enough corners, each checked; a face goes to the sink now, or at the
/// end when it refers forward.
void read_obj_element(const std::vector<std::string_view>& tok, std::size_t n, const std::string& source, ObjState& s,
                      std::vector<long long>& corners, GeometrySink& sink) {
  const std::string_view key = tok[0];
  const std::size_t min_corners = key == "f" ? 3 : key == "l" ? 2 : 1;
  if (tok.size() - 1 < min_corners)
    throw InputError(fmt::format("{}:{}: '{}' needs at least {} corners, found {}", source, n, key, min_corners, tok.size() - 1));
  corners.clear();
  bool forward = false;
  for (std::size_t k = 1; k < tok.size(); ++k) forward |= read_obj_corner(tok[k], n, source, s, corners);
  if (key == "f") {
    ++s.faces;
    if (forward) s.pending.emplace_back(n, corners);
    else sink.polygon(corners);
  }
}

void check_obj(std::string_view bytes, const std::string& source, MeshFileCheck& out, GeometrySink sink) {
  ObjState s;
  std::vector<std::string_view> tok;
  std::vector<long long> corners;
  std::string joined;
  Lines lines(bytes);
  std::string_view line;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    if (line.find('\0') != std::string_view::npos)
      throw InputError(fmt::format("{}:{}: a NUL byte: not a text OBJ file", source, n));
    split(logical_obj_line(lines, line, joined), tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "v" || key == "vn" || key == "vt") read_obj_vertex(tok, n, source, s, sink);
    else if (key == "f" || key == "l" || key == "p") read_obj_element(tok, n, source, s, corners, sink);
    // groups, materials, smoothing: not geometry
  }
  for (int kind = 0; kind < 3; ++kind)
    if (s.max_ref[kind] > s.counts[kind])
      throw InputError(fmt::format("{}:{}: {} index {} is out of range (the file defines {})", source, s.max_line[kind],
                                   kObjKindName[kind], s.max_ref[kind], s.counts[kind]));
  for (const auto& [n, c] : s.pending) sink.polygon(c);
  if (s.counts[0] == 0) throw InputError(source + ": the OBJ file defines no vertices ('v' lines)");
  if (s.faces == 0) throw InputError(source + ": the OBJ file has no faces ('f' lines)");
  if (s.counts[0] > static_cast<long long>(kMaxMeshCount))
    throw InputError(fmt::format("{}: {} vertices are beyond the supported {}", source, s.counts[0], kMaxMeshCount));
  out.format = "obj";
  out.vertices = std::size_t(s.counts[0]);
  out.faces = s.faces;
}

// ---------------------------------------------------------------------------------------------
// STL: binary when the size is exactly 84 + 50 * facets (assimp's test), else ascii
// "solid ... facet normal ... outer loop vertex x3 endloop endfacet ... endsolid".

/// A binary STL (its size exactly 84 + 50 * the facet count at byte 80): its facets' corners to
/// the sink. False when the size says it is not binary.
bool check_binary_stl(std::string_view bytes, const std::string& source, MeshFileCheck& out, GeometrySink& sink) {
  if (bytes.size() < 84) return false;
  std::uint32_t facets = 0;
  std::memcpy(&facets, bytes.data() + 80, 4);
  if (84 + 50 * std::uint64_t(facets) != bytes.size()) return false;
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
  return true;
}

/// Neither binary (by its size) nor ascii (no leading "solid"): says which size a binary STL
/// with its facet count would have.
[[noreturn]] void reject_non_stl(std::string_view bytes, const std::string& source) {
  if (bytes.size() >= 84) {
    std::uint32_t facets = 0;
    std::memcpy(&facets, bytes.data() + 80, 4);
    throw InputError(fmt::format("{}: not an ascii STL (no 'solid') and not a binary STL: {} bytes, where {} facets "
                                 "need {} (truncated?)", source, bytes.size(), facets, 84 + 50 * std::uint64_t(facets)));
  }
  throw InputError(fmt::format("{}: not an STL file ({} bytes, no 'solid')", source, bytes.size()));
}

/// The ascii STL grammar, token by token: solids of facets of three vertices; a solid's name is
/// the rest of its line.
struct AsciiStlReader {
  enum class Want { kSolid, kFacetOrEnd, kNormal, kOuter, kVertexOrEndloop, kEndfacet, kName };
  const std::string& source;
  GeometrySink& sink;
  Want want = Want::kSolid;
  std::size_t facets = 0, vertices_in_facet = 0, vertices = 0;
  bool ended = false;

  /// Refuses token `t` of line `n`, saying what was expected.
  [[noreturn]] void fail(std::size_t n, std::string_view t, const char* expected) const {
    throw InputError(fmt::format("{}:{}: expected {} in the ascii STL, found '{}'", source, n, expected, printable(t)));
  }
  /// The `count` numbers after token i on its line; i moves to the last of them.
  void numbers(const std::vector<std::string_view>& tok, std::size_t& i, std::size_t n, std::size_t count, double* v) const {
    if (i + count >= tok.size())
      throw InputError(fmt::format("{}:{}: '{}' needs {} numbers on its line", source, n, printable(tok[i]), count));
    for (std::size_t k = 0; k < count; ++k)
      if (!parse_double(tok[i + 1 + k], v[k]))
        throw InputError(fmt::format("{}:{}: '{}' is not a number", source, n, printable(tok[i + 1 + k])));
    i += count;
  }
  /// Inside a loop: a vertex (at most 3), or the endloop after exactly 3.
  void vertex_or_endloop(const std::vector<std::string_view>& tok, std::size_t& i, std::size_t n) {
    const std::string_view t = tok[i];
    if (t == "endloop") {
      if (vertices_in_facet != 3)
        throw InputError(fmt::format("{}:{}: facet {} has {} vertices (an STL facet has 3)", source, n, facets + 1,
                                     vertices_in_facet));
      want = Want::kEndfacet;
      return;
    }
    if (t != "vertex") fail(n, t, "'vertex' or 'endloop'");
    double v[3];
    numbers(tok, i, n, 3, v);
    if (++vertices_in_facet > 3)
      throw InputError(fmt::format("{}:{}: facet {} has more than 3 vertices", source, n, facets + 1));
    sink.vertex(v[0], v[1], v[2]);
    ++vertices;
  }
  /// Token i of line n (with the words it takes: numbers, "loop", a name); i moves past them.
  void token(const std::vector<std::string_view>& tok, std::size_t& i, std::size_t n) {
    const std::string_view t = tok[i];
    switch (want) {
      case Want::kSolid:
        if (t != "solid") fail(n, t, "'solid'");
        ended = false;
        i = tok.size();  // the name
        want = Want::kFacetOrEnd;
        break;
      case Want::kFacetOrEnd:
        if (t == "endsolid") { ended = true; want = Want::kName; i = tok.size(); break; }
        if (t != "facet") fail(n, t, "'facet' or 'endsolid'");
        want = Want::kNormal;
        break;
      case Want::kNormal: {
        if (t != "normal") fail(n, t, "'normal'");
        double v[3];
        numbers(tok, i, n, 3, v);
        want = Want::kOuter;
        break;
      }
      case Want::kOuter:
        if (t != "outer" || i + 1 >= tok.size() || tok[i + 1] != "loop") fail(n, t, "'outer loop'");
        ++i;
        vertices_in_facet = 0;
        want = Want::kVertexOrEndloop;
        break;
      case Want::kVertexOrEndloop:
        vertex_or_endloop(tok, i, n);
        break;
      case Want::kEndfacet:
        if (t != "endfacet") fail(n, t, "'endfacet'");
        if (sink.mesh) {
          const int b = 3 * int(facets);
          sink.mesh->faces.emplace_back(b, b + 1, b + 2);
        }
        ++facets;
        want = Want::kFacetOrEnd;
        break;
      case Want::kName:  // after endsolid: another solid may follow
        if (t != "solid") fail(n, t, "'solid' or the end of the file");
        i = tok.size();
        want = Want::kFacetOrEnd;
        ended = false;
        break;
    }
  }
};

void check_stl(std::string_view bytes, const std::string& source, MeshFileCheck& out, GeometrySink sink) {
  if (check_binary_stl(bytes, source, out, sink)) return;
  std::size_t start = 0;
  while (start < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[start]))) ++start;
  if (bytes.substr(start, 5) != "solid") reject_non_stl(bytes, source);
  AsciiStlReader stl{source, sink};
  Lines lines(bytes);
  std::string_view line;
  std::vector<std::string_view> tok;
  while (lines.next(line)) {
    split(line, tok);
    for (std::size_t i = 0; i < tok.size(); ++i) stl.token(tok, i, lines.number());
  }
  if (!stl.ended) throw InputError(source + ": truncated: the ascii STL ends before 'endsolid'");
  if (stl.facets == 0) throw InputError(source + ": the ascii STL file has no facets");
  out.format = "stl ascii";
  out.vertices = stl.vertices;
  out.faces = stl.facets;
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
  if (nv > kMaxMeshCount || nf > kMaxMeshCount)
    throw InputError(fmt::format("{}:{}: counts {} and {} are beyond the supported {}", source, lines.number(), nv, nf, kMaxMeshCount));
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
