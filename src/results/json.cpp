// A small ordered JSON value; written by hand, parsed by nlohmann-json (depth- and size-limited:
// the files it reads come from others), and read from YAML for a config's echo.
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "results/results.hpp"

namespace symgrasp::results {
namespace {

// Length of the valid UTF-8 sequence starting at s[i], or 0 (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF).
std::size_t utf8_length(const std::string& s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  std::size_t n = 0;
  unsigned cp = 0;
  if (c >= 0xC2 && c <= 0xDF) n = 2, cp = c & 0x1F;
  else if (c >= 0xE0 && c <= 0xEF) n = 3, cp = c & 0x0F;
  else if (c >= 0xF0 && c <= 0xF4) n = 4, cp = c & 0x07;
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  if ((n == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF))) return 0;
  return n;
}

void escape_to(const std::string& s, std::string& out) {
  out += '"';
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      // Valid UTF-8 as it is; any other byte (a file name in Latin-1, ...) as U+FFFD, so the
      // document stays valid JSON.
      const std::size_t n = utf8_length(s, i);
      if (n) out.append(s, i, n), i += n - 1;
      else out += "\\ufffd";
      continue;
    }
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) out += fmt::format("\\u{:04x}", c);
        else out += char(c);
    }
  }
  out += '"';
}

bool plain_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && s.find_first_of("xXnNiI") == std::string::npos;
}

Json from_yaml(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      Json::Object o;
      for (const auto& kv : n) o.emplace_back(kv.first.Scalar(), from_yaml(kv.second));
      return Json(std::move(o));
    }
    case YAML::NodeType::Sequence: {
      Json::Array a;
      for (const auto& item : n) a.push_back(from_yaml(item));
      return Json(std::move(a));
    }
    case YAML::NodeType::Scalar: {
      const std::string& s = n.Scalar();
      if (n.Tag() == "!") return Json(s);
      if (s == "true") return Json(true);
      if (s == "false") return Json(false);
      if (s == "null") return Json();
      double v;
      if (plain_number(s, v)) return Json(v);
      return Json(s);
    }
    default: return Json();
  }
}

[[noreturn]] void type_error(const char* wanted) { throw InputError(std::string("a JSON value is not ") + wanted); }

using Ordered = nlohmann::ordered_json;

Json from_nlohmann(const Ordered& j) {
  switch (j.type()) {
    case Ordered::value_t::object: {
      Json::Object o;
      o.reserve(j.size());
      for (const auto& [k, v] : j.items()) o.emplace_back(k, from_nlohmann(v));
      return Json(std::move(o));
    }
    case Ordered::value_t::array: {
      Json::Array a;
      a.reserve(j.size());
      for (const auto& v : j) a.push_back(from_nlohmann(v));
      return Json(std::move(a));
    }
    case Ordered::value_t::string: return Json(j.get<std::string>());
    case Ordered::value_t::boolean: return Json(j.get<bool>());
    case Ordered::value_t::number_integer: return Json(double(j.get<std::int64_t>()));
    case Ordered::value_t::number_unsigned: return Json(double(j.get<std::uint64_t>()));
    case Ordered::value_t::number_float: return Json(j.get<double>());
    default: return Json();
  }
}

}  // namespace

bool Json::as_bool() const {
  if (auto* b = std::get_if<bool>(&value_)) return *b;
  type_error("a bool");
}
double Json::as_number() const {
  if (auto* d = std::get_if<double>(&value_)) return *d;
  if (is_null()) return std::numeric_limits<double>::quiet_NaN();
  type_error("a number");
}
const std::string& Json::as_string() const {
  if (auto* s = std::get_if<std::string>(&value_)) return *s;
  type_error("a string");
}
const Json::Array& Json::as_array() const {
  if (auto* a = std::get_if<Array>(&value_)) return *a;
  type_error("an array");
}
const Json::Object& Json::as_object() const {
  if (auto* o = std::get_if<Object>(&value_)) return *o;
  type_error("an object");
}
Json::Array& Json::as_array() { return const_cast<Array&>(std::as_const(*this).as_array()); }
Json::Object& Json::as_object() { return const_cast<Object&>(std::as_const(*this).as_object()); }

Json& Json::operator[](const std::string& key) {
  if (is_null()) value_ = Object{};
  Object& o = as_object();
  for (auto& [k, v] : o)
    if (k == key) return v;
  o.emplace_back(key, Json());
  return o.back().second;
}

const Json* Json::find(const std::string& key) const {
  if (!is_object()) return nullptr;
  for (const auto& [k, v] : as_object())
    if (k == key) return &v;
  return nullptr;
}

void Json::push_back(Json v) {
  if (is_null()) value_ = Array{};
  as_array().push_back(std::move(v));
}

void Json::dump_to(std::string& out, int indent, int depth) const {
  const auto newline = [&](int d) {
    if (indent <= 0) return;
    out += '\n';
    out.append(std::size_t(indent * d), ' ');
  };
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) out += "null";
        else if constexpr (std::is_same_v<T, bool>) out += v ? "true" : "false";
        else if constexpr (std::is_same_v<T, double>) out += std::isfinite(v) ? fmt::format("{}", v) : "null";
        else if constexpr (std::is_same_v<T, std::string>) escape_to(v, out);
        else if constexpr (std::is_same_v<T, Array>) {
          if (v.empty()) { out += "[]"; return; }
          // Arrays of scalars stay on one line: short and readable.
          const bool flat = std::all_of(v.begin(), v.end(), [](const Json& j) { return !j.is_array() && !j.is_object(); });
          out += '[';
          for (std::size_t i = 0; i < v.size(); ++i) {
            if (i) out += flat ? ", " : ",";
            if (!flat) newline(depth + 1);
            v[i].dump_to(out, indent, depth + 1);
          }
          if (!flat) newline(depth);
          out += ']';
        } else {
          if (v.empty()) { out += "{}"; return; }
          out += '{';
          for (std::size_t i = 0; i < v.size(); ++i) {
            if (i) out += ',';
            newline(depth + 1);
            escape_to(v[i].first, out);
            out += indent > 0 ? ": " : ":";
            v[i].second.dump_to(out, indent, depth + 1);
          }
          newline(depth);
          out += '}';
        }
      },
      value_);
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

Json Json::parse(const std::string& text, const std::string& source) {
  if (text.size() > kMaxJsonBytes)
    throw InputError(fmt::format("{}: {} bytes of JSON, more than the {} allowed", source, text.size(), kMaxJsonBytes));
  const auto depth_limit = [&](int depth, Ordered::parse_event_t, Ordered&) {
    if (depth > kMaxJsonDepth)
      throw InputError(fmt::format("{}: JSON nested deeper than {} levels", source, kMaxJsonDepth));
    return true;
  };
  try {
    return from_nlohmann(Ordered::parse(text, depth_limit));
  } catch (const Ordered::parse_error& e) {
    // line:column of the byte where parsing stopped (1-based)
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i)
      if (text[i] == '\n') ++line, column = 1;
      else ++column;
    throw InputError(fmt::format("{}:{}:{}: not valid JSON: {}", source, line, column, e.what()));
  } catch (const Ordered::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON: {}", source, e.what()));
  }
}

Json Json::parse_yaml(const std::string& text, const std::string& source) {
  try {
    return from_yaml(YAML::Load(text));
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("{}:{}:{}: not valid YAML: {}", source, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

Json Json::parse_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path.string() + ": cannot open (not found, or not a regular file)");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxJsonBytes)
    throw InputError(fmt::format("{}: {} bytes of JSON, more than the {} allowed", path.string(), size, kMaxJsonBytes));
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open (not readable)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path.string());
}

namespace {
const char* type_name(const Json& j) {
  return j.is_null() ? "null" : j.is_bool() ? "a boolean" : j.is_number() ? "a number" : j.is_string() ? "a string"
         : j.is_array() ? "an array" : "an object";
}
[[noreturn]] void field_error(const std::string& source, const std::string& key, const char* wanted, const Json* found) {
  throw InputError(fmt::format("{}: field '{}': expected {}, {}", source, key, wanted,
                               found ? std::string("found ") + type_name(*found) : std::string("missing")));
}
}  // namespace

const Json& json_field(const Json& object, const std::string& key, const std::string& source) {
  if (!object.is_object()) throw InputError(fmt::format("{}: expected a JSON object, found {}", source, type_name(object)));
  const Json* v = object.find(key);
  if (!v) field_error(source, key, "a value", nullptr);
  return *v;
}
double json_number(const Json& object, const std::string& key, const std::string& source) {
  const Json& v = json_field(object, key, source);
  if (!v.is_number()) field_error(source, key, "a number", &v);
  return v.as_number();
}
const std::string& json_string(const Json& object, const std::string& key, const std::string& source) {
  const Json& v = json_field(object, key, source);
  if (!v.is_string()) field_error(source, key, "a string", &v);
  return v.as_string();
}
const Json::Array& json_array(const Json& object, const std::string& key, const std::string& source) {
  const Json& v = json_field(object, key, source);
  if (!v.is_array()) field_error(source, key, "an array", &v);
  return v.as_array();
}

}  // namespace symgrasp::results
