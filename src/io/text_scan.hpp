// Module-internal: scanning untrusted text (lines, tokens, whole-token numbers) for the mesh
// pre-check (mesh_check.cpp) and the PLY header parser (ply_format.cpp). Not part of io.hpp.
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace symgrasp::io::text {

/// \brief At most `max` bytes of `s` for an error message, bytes outside printable ASCII as '?',
/// "..." when cut.
inline std::string printable(std::string_view s, std::size_t max = 40) {
  std::string out;
  for (char c : s.substr(0, max)) out += (static_cast<unsigned char>(c) >= 32 && static_cast<unsigned char>(c) < 127) ? c : '?';
  if (s.size() > max) out += "...";
  return out;
}

/// Splits text into lines ('\n', a trailing '\r' removed).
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

/// The tokens of `line`, separated by spaces, tabs, '\v' and '\f' (not '\r': a '\r' inside a line
/// stays part of its token).
inline void split(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\v' || line[i] == '\f')) ++i;
    const std::size_t start = i;
    while (i < line.size() && !(line[i] == ' ' || line[i] == '\t' || line[i] == '\v' || line[i] == '\f')) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// A whole token (at most 64 bytes) as a double (strtod on a bounded copy: string_views are not
/// terminated).
inline bool parse_double(std::string_view t, double& out) {
  if (t.empty() || t.size() > 64) return false;
  char buf[80];
  std::memcpy(buf, t.data(), t.size());
  buf[t.size()] = '\0';
  char* end = nullptr;
  out = std::strtod(buf, &end);
  return end == buf + t.size();
}

/// A whole token (at most 24 bytes) as a decimal long long (strtoll), false on overflow.
inline bool parse_integer(std::string_view t, long long& out) {
  if (t.empty() || t.size() > 24) return false;
  char buf[32];
  std::memcpy(buf, t.data(), t.size());
  buf[t.size()] = '\0';
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(buf, &end, 10);
  return end == buf + t.size() && errno == 0;
}

/// A whole token as a count: parse_integer, and >= 0.
inline bool parse_count(std::string_view t, std::uint64_t& out) {
  long long v = 0;
  if (!parse_integer(t, v) || v < 0) return false;
  out = std::uint64_t(v);
  return true;
}

}  // namespace symgrasp::io::text
