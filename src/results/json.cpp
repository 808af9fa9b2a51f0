// A small ordered JSON value; written by hand, parsed through yaml-cpp (JSON is YAML 1.2).
#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "results/results.hpp"

namespace symgrasp::results {
namespace {

void escape_to(const std::string& s, std::string& out) {
  out += '"';
  for (unsigned char c : s) {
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

[[noreturn]] void type_error(const char* wanted) { throw std::runtime_error(std::string("Json: not ") + wanted); }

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
  try {
    return from_yaml(YAML::Load(text));
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("{}:{}:{}: not valid JSON: {}", source, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

Json Json::parse_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open (file not found or not readable)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path.string());
}

}  // namespace symgrasp::results
