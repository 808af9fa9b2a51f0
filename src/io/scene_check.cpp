// Structural pre-checks of glTF 2.0 (JSON and GLB) and Collada files before the isolated importer
// sees them: every count, offset, stride and index against what the file holds. assimp 5.2.5
// trusts these numbers (a Collada accessor stride of 65536 reads far past its array, an index of
// 1e30 allocates without bound). Errors name the file and the element.
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "io/io.hpp"

namespace symgrasp::io {
namespace {

using Json = nlohmann::json;

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// ---------------------------------------------------------------------------------------------
// glTF 2.0

std::uint32_t le32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);  // x86-64 is little endian, as GLB is
  return v;
}

/// An unsigned integer field (absent: `fallback`); InputError naming the element otherwise.
std::uint64_t uint_field(const Json& j, const char* key, std::uint64_t fallback, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) return fallback;
  const Json& v = j.at(key);
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
    throw InputError(fmt::format("{}: '{}' must be a whole number >= 0", where, key));
  return v.get<std::uint64_t>();
}

std::string base64_decode(std::string_view in, const std::string& where) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  out.reserve(in.size() / 4 * 3);
  unsigned acc = 0;
  int bits = 0;
  for (char c : in) {
    if (c == '=') break;
    const int v = value(c);
    if (v < 0) throw InputError(where + ": the data URI is not base64");
    acc = (acc << 6) | unsigned(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(char((acc >> bits) & 0xFF));
    }
  }
  return out;
}

/// The bytes of buffer `i`: the GLB's BIN chunk, a base64 data URI, or a file inside `folder`.
std::string buffer_bytes(const Json& buffer, std::size_t i, std::string_view glb_bin, bool glb, const fs::path& folder,
                         std::uintmax_t max_bytes, const std::string& source) {
  const std::string where = fmt::format("{}: buffers[{}]", source, i);
  if (!buffer.contains("uri")) {
    if (!glb || i != 0) throw InputError(where + ": no 'uri' (only a GLB's first buffer may have none)");
    return std::string(glb_bin);
  }
  if (!buffer.at("uri").is_string()) throw InputError(where + ": 'uri' must be a string");
  const std::string uri = buffer.at("uri").get<std::string>();
  if (uri.rfind("data:", 0) == 0) {
    const auto comma = uri.find(',');
    if (comma == std::string::npos || uri.find(";base64") == std::string::npos || uri.find(";base64") > comma)
      throw InputError(where + ": a data URI must be base64");
    return base64_decode(std::string_view(uri).substr(comma + 1), where);
  }
  // The same confinement as the importer's: a regular file inside the mesh's folder.
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(folder / uri, ec);
  const fs::path rel = canonical.lexically_relative(fs::weakly_canonical(folder, ec));
  if (ec || rel.empty() || *rel.begin() == "..")
    throw InputError(fmt::format("{}: the mesh refers to '{}' (outside the mesh's folder {}): references must be regular "
                                 "files inside the mesh's folder", source, uri, folder.string()));
  if (!fs::is_regular_file(canonical, ec))
    throw InputError(fmt::format("{}: the mesh refers to '{}' (not a regular file)", source, uri));
  const auto size = fs::file_size(canonical, ec);
  if (ec || size > max_bytes)
    throw InputError(fmt::format("{}: the mesh refers to '{}' ({} bytes, more than the {} allowed)", source, uri, size, max_bytes));
  std::ifstream in(canonical, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t component_bytes(std::uint64_t type) {
  switch (type) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    case 5125: case 5126: return 4;
    default: return 0;
  }
}

std::size_t component_count(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

/// The chunks of a GLB file.
struct GlbChunks {
  std::string_view json, bin;  ///< bin empty when the file has no BIN chunk
};

/// The GLB header (magic, version 2, the total length) and its JSON and optional BIN chunks,
/// each within the file.
GlbChunks read_glb_chunks(std::string_view bytes, const std::string& source) {
  GlbChunks out;
  if (bytes.size() < 20 || bytes.substr(0, 4) != "glTF") throw InputError(source + ": not a GLB file (no 'glTF' magic)");
  if (le32(bytes, 4) != 2) throw InputError(fmt::format("{}: GLB version {} (2 expected)", source, le32(bytes, 4)));
  if (le32(bytes, 8) != bytes.size())
    throw InputError(fmt::format("{}: the GLB header says {} bytes, the file has {}", source, le32(bytes, 8), bytes.size()));
  const std::uint64_t json_length = le32(bytes, 12);
  if (le32(bytes, 16) != 0x4E4F534Au || 20 + json_length > bytes.size())
    throw InputError(source + ": the GLB's first chunk is not a JSON chunk within the file");
  out.json = bytes.substr(20, json_length);
  const std::uint64_t next = 20 + ((json_length + 3) & ~std::uint64_t(3));
  if (next + 8 <= bytes.size()) {
    const std::uint64_t bin_length = le32(bytes, next);
    if (le32(bytes, next + 4) != 0x004E4942u || next + 8 + bin_length > bytes.size())
      throw InputError(source + ": the GLB's second chunk is not a BIN chunk within the file");
    out.bin = bytes.substr(next + 8, bin_length);
  }
  return out;
}

/// The glTF JSON document: an object, nested at most 64 levels.
Json parse_gltf_json(std::string_view json_text, const std::string& source) {
  Json doc;
  try {
    doc = Json::parse(json_text.begin(), json_text.end(), [&](int depth, Json::parse_event_t, Json&) {
      if (depth > 64) throw InputError(source + ": JSON nested deeper than 64 levels");
      return true;
    });
  } catch (const Json::exception& e) {
    throw InputError(fmt::format("{}: not valid glTF JSON: {}", source, e.what()));
  }
  if (!doc.is_object()) throw InputError(source + ": a glTF document is a JSON object");
  return doc;
}

/// The document's array `key`, an empty one when absent.
const Json& gltf_array(const Json& doc, const char* key, const std::string& source) {
  static const Json empty = Json::array();
  if (!doc.contains(key)) return empty;
  if (!doc.at(key).is_array()) throw InputError(fmt::format("{}: '{}' must be an array", source, key));
  return doc.at(key);
}

/// Every buffer's bytes and declared byteLength.
struct GltfBuffers {
  std::vector<std::string> data;
  std::vector<std::uint64_t> length;
};

/// The bytes of every buffer, at least as many as its byteLength.
GltfBuffers read_gltf_buffers(const Json& buffers, std::string_view bin, bool glb, const fs::path& folder,
                              std::uintmax_t max_bytes, const std::string& source) {
  GltfBuffers out;
  out.data.resize(buffers.size());
  out.length.resize(buffers.size());
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const std::string where = fmt::format("{}: buffers[{}]", source, i);
    out.length[i] = uint_field(buffers[i], "byteLength", 0, where);
    out.data[i] = buffer_bytes(buffers[i], i, bin, glb, folder, max_bytes, source);
    if (out.data[i].size() < out.length[i])
      throw InputError(fmt::format("{}: byteLength {} but {} bytes present", where, out.length[i], out.data[i].size()));
  }
  return out;
}

/// A buffer view: a byte range of one buffer, with its stride (0: tightly packed).
struct GltfView {
  std::size_t buffer;
  std::uint64_t offset, length, stride;
};

/// The buffer views, each inside its buffer, strides 4..252.
std::vector<GltfView> check_gltf_views(const Json& views, const GltfBuffers& buffers, const std::string& source) {
  std::vector<GltfView> view_of(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string where = fmt::format("{}: bufferViews[{}]", source, i);
    GltfView v{std::size_t(uint_field(views[i], "buffer", ~0ull, where)), uint_field(views[i], "byteOffset", 0, where),
               uint_field(views[i], "byteLength", 0, where), uint_field(views[i], "byteStride", 0, where)};
    if (v.buffer >= buffers.length.size()) throw InputError(where + ": 'buffer' names no buffer");
    const std::uint64_t length = buffers.length[v.buffer];
    if (v.offset > length || v.length > length - v.offset)
      throw InputError(fmt::format("{}: bytes {}..{} lie outside buffer {} ({} bytes)", where, v.offset, v.offset + v.length,
                                   v.buffer, length));
    if (v.stride != 0 && (v.stride < 4 || v.stride > 252)) throw InputError(where + ": 'byteStride' must be 4..252");
    view_of[i] = v;
  }
  return view_of;
}

/// The accessors: known types, count >= 1, not sparse, their elements inside their buffer view
/// (offset + stride (count - 1) + element size, without overflow). Returns their counts.
std::vector<std::uint64_t> check_gltf_accessors(const Json& accessors, const std::vector<GltfView>& views,
                                                const std::string& source) {
  std::vector<std::uint64_t> count_of(accessors.size());
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    const Json& a = accessors[i];
    const std::string where = fmt::format("{}: accessors[{}]", source, i);
    if (!a.is_object()) throw InputError(where + ": not an object");
    if (a.contains("sparse")) throw InputError(where + ": sparse accessors are not supported");
    const std::size_t cb = component_bytes(uint_field(a, "componentType", 0, where));
    const std::size_t cc = a.contains("type") && a.at("type").is_string() ? component_count(a.at("type").get<std::string>()) : 0;
    if (!cb || !cc) throw InputError(where + ": unknown 'componentType' or 'type'");
    const std::uint64_t count = uint_field(a, "count", 0, where);
    if (count == 0) throw InputError(where + ": 'count' must be at least 1");
    count_of[i] = count;
    if (!a.contains("bufferView")) continue;  // all zeros
    const std::uint64_t vi = uint_field(a, "bufferView", 0, where);
    if (vi >= views.size()) throw InputError(where + ": 'bufferView' names no buffer view");
    const GltfView& v = views[vi];
    const std::uint64_t element = cb * cc, stride = v.stride ? v.stride : element;
    const std::uint64_t offset = uint_field(a, "byteOffset", 0, where);
    if (offset > v.length || element > v.length - offset || (count - 1) > (v.length - offset - element) / stride)
      throw InputError(fmt::format("{}: {} elements of {} bytes (stride {}) from byte {} do not fit its buffer view of {} bytes",
                                   where, count, element, stride, offset, v.length));
  }
  return count_of;
}

/// What the primitives are checked against: the accessors, their views, counts and bytes.
struct GltfData {
  const Json& accessors;
  const std::vector<GltfView>& views;
  const std::vector<std::uint64_t>& count_of;
  const std::vector<std::string>& buffers;
};

/// One primitive: its attributes name accessors; its indices, when stored, are unsigned and
/// every one below the POSITION count.
void check_gltf_primitive(const Json& prim, const std::string& where, const GltfData& d) {
  if (!prim.is_object() || !prim.contains("attributes") || !prim.at("attributes").is_object())
    throw InputError(where + ": no attributes");
  std::uint64_t positions = 0;
  for (const auto& [name, index] : prim.at("attributes").items()) {
    if (!index.is_number_unsigned() || index.get<std::uint64_t>() >= d.accessors.size())
      throw InputError(fmt::format("{}: attribute {} names no accessor", where, name));
    if (name == "POSITION") positions = d.count_of[index.get<std::size_t>()];
  }
  if (!prim.contains("indices")) return;
  const std::uint64_t ai = uint_field(prim, "indices", 0, where);
  if (ai >= d.accessors.size()) throw InputError(where + ": 'indices' names no accessor");
  const Json& a = d.accessors[ai];
  if (!a.contains("bufferView")) return;
  const std::uint64_t type = uint_field(a, "componentType", 0, where);
  if (type != 5121 && type != 5123 && type != 5125)
    throw InputError(where + ": indices must be unsigned byte, short or int");
  const GltfView& v = d.views[uint_field(a, "bufferView", 0, where)];
  const std::size_t cb = component_bytes(type);
  const std::uint64_t stride = v.stride ? v.stride : cb, start = v.offset + uint_field(a, "byteOffset", 0, where);
  const std::string& bytes = d.buffers[v.buffer];
  for (std::uint64_t k = 0; k < d.count_of[ai]; ++k) {
    std::uint32_t index = 0;
    std::memcpy(&index, bytes.data() + start + k * stride, cb);
    if (index >= positions)
      throw InputError(fmt::format("{}: index {} of {} is {}, but there are {} positions", where, k, d.count_of[ai], index, positions));
  }
}

void check_gltf(std::string_view bytes, bool glb, const std::string& source, const fs::path& folder, std::uintmax_t max_bytes) {
  GlbChunks chunks{bytes, {}};
  if (glb) chunks = read_glb_chunks(bytes, source);
  const Json doc = parse_gltf_json(chunks.json, source);
  const Json &buffers = gltf_array(doc, "buffers", source), &views = gltf_array(doc, "bufferViews", source),
             &accessors = gltf_array(doc, "accessors", source), &meshes = gltf_array(doc, "meshes", source);
  const GltfBuffers data = read_gltf_buffers(buffers, chunks.bin, glb, folder, max_bytes, source);
  const std::vector<GltfView> view_of = check_gltf_views(views, data, source);
  const std::vector<std::uint64_t> count_of = check_gltf_accessors(accessors, view_of, source);
  const GltfData d{accessors, view_of, count_of, data.data};
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    if (!meshes[m].is_object() || !meshes[m].contains("primitives") || !meshes[m].at("primitives").is_array())
      throw InputError(fmt::format("{}: meshes[{}] has no primitives array", source, m));
    const Json& prims = meshes[m].at("primitives");
    for (std::size_t p = 0; p < prims.size(); ++p)
      check_gltf_primitive(prims[p], fmt::format("{}: meshes[{}].primitives[{}]", source, m, p), d);
  }
}

// ---------------------------------------------------------------------------------------------
// Collada

std::vector<std::string> tokens(const char* text) {
  std::vector<std::string> out;
  std::istringstream in(text ? text : "");
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

/// The whole-number attribute `attr` of `n` (below 10^12; absent: `fallback`).
std::uint64_t count_attr(const pugi::xml_node& n, const char* attr, std::uint64_t fallback, const std::string& source) {
  const pugi::xml_attribute a = n.attribute(attr);
  if (!a) return fallback;
  const std::string v = a.value();
  if (v.empty() || v.size() > 12 || v.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(fmt::format("{}: <{}> {}=\"{}\": expected a whole number below 10^12", source, n.name(), attr, v));
  return std::uint64_t(std::stoull(v));
}

/// Arrays: their count against the values present; every value a finite number. Returns each
/// array's size by id.
std::map<std::string, std::uint64_t> check_collada_arrays(const pugi::xml_document& doc, const std::string& source) {
  std::map<std::string, std::uint64_t> array_size;
  for (const pugi::xpath_node& x : doc.select_nodes("//float_array | //int_array")) {
    const pugi::xml_node a = x.node();
    const std::vector<std::string> values = tokens(a.child_value());
    const std::uint64_t count = count_attr(a, "count", values.size(), source);
    if (count != values.size())
      throw InputError(fmt::format("{}: <{} id=\"{}\"> count=\"{}\" but {} values", source, a.name(), a.attribute("id").value(),
                                   count, values.size()));
    for (const std::string& v : values) {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (*end || !std::isfinite(d))
        throw InputError(fmt::format("{}: <{} id=\"{}\"> holds '{}', not a finite number", source, a.name(), a.attribute("id").value(), v));
    }
    array_size[a.attribute("id").value()] = values.size();
  }
  return array_size;
}

/// Accessors: offset + stride (count - 1) + params within their array. Returns the largest count.
std::uint64_t check_collada_accessors(const pugi::xml_document& doc, const std::map<std::string, std::uint64_t>& array_size,
                                      const std::string& source) {
  std::uint64_t largest_accessor = 0;
  for (const pugi::xpath_node& x : doc.select_nodes("//accessor")) {
    const pugi::xml_node a = x.node();
    std::string ref = a.attribute("source").value();
    if (!ref.empty() && ref[0] == '#') ref.erase(0, 1);
    const auto it = array_size.find(ref);
    if (it == array_size.end()) throw InputError(fmt::format("{}: <accessor source=\"#{}\"> names no array", source, ref));
    const std::uint64_t count = count_attr(a, "count", 0, source), stride = count_attr(a, "stride", 1, source),
                        offset = count_attr(a, "offset", 0, source);
    std::uint64_t params = 0;
    for (pugi::xml_node p = a.child("param"); p; p = p.next_sibling("param")) ++params;
    if (stride < params || stride == 0)
      throw InputError(fmt::format("{}: <accessor source=\"#{}\"> stride {} is less than its {} params", source, ref, stride, params));
    if (count > 0 && (offset > it->second || params > it->second - offset || (count - 1) > (it->second - offset - params) / stride))
      throw InputError(fmt::format("{}: <accessor source=\"#{}\"> {} elements of stride {} from {} do not fit the array's {} values",
                                   source, ref, count, stride, offset, it->second));
    largest_accessor = std::max(largest_accessor, count);
  }
  return largest_accessor;
}

/// One primitive of kind `kind`: every index a whole number below the largest accessor count,
/// and as many indices as its count (triangles) or vcount (polylist) needs per input.
void check_collada_primitive(const pugi::xml_node& prim, const char* kind, std::uint64_t largest_accessor,
                             const std::string& source) {
  std::uint64_t inputs = 0;
  for (pugi::xml_node in = prim.child("input"); in; in = in.next_sibling("input"))
    inputs = std::max(inputs, count_attr(in, "offset", 0, source) + 1);
  std::uint64_t indices = 0;
  for (pugi::xml_node p = prim.child("p"); p; p = p.next_sibling("p")) {
    for (const std::string& t : tokens(p.child_value())) {
      if (t.empty() || t.size() > 12 || t.find_first_not_of("0123456789") != std::string::npos ||
          std::stoull(t) >= largest_accessor)
        throw InputError(fmt::format("{}: <{}> index '{}' is not a whole number below {} (the largest accessor's count)",
                                     source, kind, t, largest_accessor));
      ++indices;
    }
  }
  const std::uint64_t count = count_attr(prim, "count", 0, source);
  std::uint64_t corners = 0;
  if (std::string(kind) == "triangles") corners = 3 * count;
  if (std::string(kind) == "polylist") {
    const std::vector<std::string> vcount = tokens(prim.child("vcount").child_value());
    if (vcount.size() != count) throw InputError(fmt::format("{}: <polylist> count=\"{}\" but {} vcount values", source, count, vcount.size()));
    for (const std::string& v : vcount) {
      if (v.empty() || v.size() > 6 || v.find_first_not_of("0123456789") != std::string::npos)
        throw InputError(fmt::format("{}: <polylist> vcount '{}' is not a whole number below 10^6", source, v));
      corners += std::stoull(v);
    }
  }
  if (corners && indices < corners * std::max<std::uint64_t>(inputs, 1))
    throw InputError(fmt::format("{}: <{}> needs {} indices ({} corners x {} inputs), has {}", source, kind,
                                 corners * std::max<std::uint64_t>(inputs, 1), corners, inputs, indices));
}

void check_collada(std::string_view bytes, const std::string& source) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(bytes.data(), bytes.size(), pugi::parse_default, pugi::encoding_auto);
  if (!parsed) throw InputError(fmt::format("{}: not valid XML at byte {}: {}", source, parsed.offset, parsed.description()));
  const pugi::xml_node root = doc.child("COLLADA");
  if (!root) throw InputError(source + ": no <COLLADA> root element");
  const std::map<std::string, std::uint64_t> array_size = check_collada_arrays(doc, source);
  const std::uint64_t largest_accessor = check_collada_accessors(doc, array_size, source);
  for (const char* kind : {"triangles", "polylist", "polygons", "lines", "linestrips", "trifans", "tristrips"})
    for (const pugi::xpath_node& x : doc.select_nodes((std::string("//") + kind).c_str()))
      check_collada_primitive(x.node(), kind, largest_accessor, source);
}
}  // namespace

bool scene_format_is_checked(const std::string& extension) {
  const std::string e = lower(extension);
  return e == ".gltf" || e == ".glb" || e == ".dae";
}

void check_scene_file(std::string_view bytes, const std::string& extension, const std::string& source, const fs::path& folder,
                      std::uintmax_t max_bytes) {
  const std::string e = lower(extension);
  if (e == ".gltf") check_gltf(bytes, false, source, folder, max_bytes);
  else if (e == ".glb") check_gltf(bytes, true, source, folder, max_bytes);
  else if (e == ".dae") check_collada(bytes, source);
  else throw std::logic_error("check_scene_file: " + e + " is not a checked scene format");
}

}  // namespace symgrasp::io
