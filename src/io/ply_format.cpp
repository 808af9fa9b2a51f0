// The PLY type table and the one PLY header parser (ply_format.hpp). The strict reading is the
// mesh pre-check's (Debian's assimp 5.2.5 crashes or loops on malformed headers, docs/BUILDING.md
// pitfall 15); the tolerant one is the cloud reader's. Each error keeps its reader's wording.
#include "io/ply_format.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/errors.hpp"
#include "io/text_scan.hpp"

namespace symgrasp::io::ply {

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

bool parse_decimal_count(std::string_view s, std::size_t& out) {
  if (s.empty() || s.size() > 19 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  out = std::stoull(std::string(s));
  return true;
}

namespace {

using text::printable;

/// The words of a header line, split at the C locale's white space (space, \t, \n, \v, \f, \r).
/// The strict reading refuses every control byte but \t before it looks at the words, so for it
/// only spaces and tabs ever separate them.
void split_header_line(std::string_view line, std::vector<std::string_view>& tokens) {
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; };
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// Word `i` of a line, "" when the line has fewer (as `istringstream >> word` leaves it).
std::string word(const std::vector<std::string_view>& tok, std::size_t i) {
  return i < tok.size() ? std::string(tok[i]) : std::string();
}

/// The magic: the first line is "ply" (strict), or the bytes start with "ply" (tolerant).
void read_magic(std::string_view bytes, text::Lines& lines, const std::string& source, PlyReading reading) {
  std::string_view line;
  if (reading == PlyReading::kTolerant) {
    if (bytes.substr(0, 3) != "ply") throw InputError(source + ": not a PLY file (no 'ply' magic)");
    lines.next(line);  // the rest of the first line is not looked at
    return;
  }
  if (!lines.next(line) || line != "ply")
    throw InputError(source + ": not a PLY file (the first line must be 'ply')");
}

/// Strict: a header line holds no control bytes but tabs (a binary body where the header goes on).
void reject_control_bytes(std::string_view line, std::size_t n, const std::string& source) {
  for (char c : line)
    if (static_cast<unsigned char>(c) < 32 && c != '\t')
      throw InputError(fmt::format("{}:{}: binary bytes inside the PLY header (is 'end_header' missing?)", source, n));
}

/// `format ascii|binary_little_endian|binary_big_endian 1.0`, once (strict).
void read_strict_format(const std::vector<std::string_view>& tok, std::size_t n, const std::string& source,
                        std::string& format) {
  if (!format.empty()) throw InputError(fmt::format("{}:{}: a second 'format' line", source, n));
  if (tok.size() != 3 || tok[2] != "1.0")
    throw InputError(fmt::format("{}:{}: expected 'format ascii|binary_little_endian|binary_big_endian 1.0'", source, n));
  format = std::string(tok[1]);
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    throw InputError(fmt::format("{}:{}: unknown PLY format '{}'", source, n, printable(tok[1])));
}

/// `element NAME COUNT` with a count up to kMaxMeshCount and a name not declared before (strict).
PlyElement read_strict_element(const std::vector<std::string_view>& tok, std::size_t n, const std::string& source,
                               const std::vector<PlyElement>& elements) {
  PlyElement e;
  if (tok.size() != 3 || !text::parse_count(tok[2], e.count))
    throw InputError(fmt::format("{}:{}: expected 'element NAME COUNT' with a count >= 0", source, n));
  if (e.count > kMaxMeshCount)
    throw InputError(fmt::format("{}:{}: element count {} is beyond the supported {}", source, n, e.count, kMaxMeshCount));
  e.name = std::string(tok[1]);
  e.line = n;
  for (const auto& other : elements)
    if (other.name == e.name) throw InputError(fmt::format("{}:{}: element '{}' is declared twice", source, n, printable(e.name)));
  return e;
}

/// `element NAME COUNT` with a count of decimal digits; extra words ignored (tolerant).
PlyElement read_tolerant_element(const std::vector<std::string_view>& tok, std::size_t n, const std::string& source) {
  PlyElement e;
  e.name = word(tok, 1);
  const std::string count_text = word(tok, 2);
  std::size_t count = 0;
  if (!parse_decimal_count(count_text, count))
    throw InputError(source + ": element '" + e.name + "' has no valid count ('" + count_text + "')");
  e.count = count;
  e.line = n;
  return e;
}

/// `property TYPE NAME` or `property list COUNT_TYPE TYPE NAME` of the latest element, its name
/// not declared before in that element (strict).
void read_strict_property(const std::vector<std::string_view>& tok, std::size_t n, const std::string& source,
                          std::vector<PlyElement>& elements) {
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
}

/// `property TYPE NAME` of a "vertex" element: a scalar of a known type; properties of other
/// elements are not read (tolerant).
void read_tolerant_property(const std::vector<std::string_view>& tok, const std::string& source,
                            std::vector<PlyElement>& elements) {
  if (elements.empty() || elements.back().name != "vertex") return;
  PlyProperty p;
  const std::string type = word(tok, 1);
  if (type == "list") throw InputError(source + ": list properties in the vertex element are not supported");
  p.name = word(tok, 2);
  if (!ply_type(type, p.type)) throw InputError(source + ": unknown PLY property type '" + type + "'");
  elements.back().properties.push_back(std::move(p));
}

}  // namespace

PlyHeader read_ply_header(std::string_view bytes, const std::string& source, PlyReading reading) {
  const bool strict = reading == PlyReading::kStrict;
  text::Lines lines(bytes);
  read_magic(bytes, lines, source, reading);
  PlyHeader header;
  std::string_view line;
  std::vector<std::string_view> tok;
  bool ended = false;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    if (strict) reject_control_bytes(line, n, source);
    split_header_line(line, tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "end_header") {
      if (strict && tok.size() != 1) throw InputError(fmt::format("{}:{}: 'end_header' takes no arguments", source, n));
      header.body = lines.offset();
      header.body_line = n + 1;
      ended = true;
      break;
    }
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (strict) read_strict_format(tok, n, source, header.format);
      else if (tok.size() > 1) header.format = std::string(tok[1]);
    } else if (key == "element") {
      header.elements.push_back(strict ? read_strict_element(tok, n, source, header.elements)
                                       : read_tolerant_element(tok, n, source));
    } else if (key == "property") {
      if (strict) read_strict_property(tok, n, source, header.elements);
      else read_tolerant_property(tok, source, header.elements);
    } else if (strict) {
      throw InputError(fmt::format("{}:{}: '{}' is not a PLY header keyword", source, n, printable(key)));
    }
  }
  if (!ended)
    throw InputError(strict ? source + ": the PLY header has no 'end_header' line (truncated, or not a PLY file)"
                            : source + ": the PLY header has no 'end_header' line (truncated?)");
  if (strict && header.format.empty()) throw InputError(source + ": the PLY header has no 'format' line");
  return header;
}

}  // namespace symgrasp::io::ply
