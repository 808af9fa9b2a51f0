// Module-internal: the PLY format (http://paulbourke.net/dataformats/ply/) for the io module's two
// PLY readers, the mesh pre-check (mesh_check.cpp) and the point-cloud reader (cloud_io.cpp): one
// scalar type table, one binary scalar reader (either byte order), one header parser. Each reader
// keeps its own body reading and its own messages; the header parser takes the reading
// (PlyReading) that says which. Not part of io.hpp.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace symgrasp::io::ply {

/// \brief Largest element count accepted by the strict reading, and by the mesh pre-check of every
/// format: assimp stores counts in 32-bit unsigned ints, and faces index vertices with them; int is
/// what Mesh uses.
inline constexpr std::uint64_t kMaxMeshCount = std::uint64_t(std::numeric_limits<int>::max());

/// The scalar types of PLY 1.0 (each with its two spellings, "uchar" and "uint8", ...).
enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

/// The type spelled `name` ("char", "int8", ..., "double", "float64"); false for any other word.
bool ply_type(std::string_view name, PlyType& t);
/// Bytes of one value of type `t` in a binary body.
std::size_t ply_size(PlyType t);
/// True for the six integer types.
bool ply_integer(PlyType t);
/// Smallest value of an integer type (0 for the unsigned ones).
long long ply_min(PlyType t);
/// Largest value of an integer type (that of uint for the floating-point types).
long long ply_max(PlyType t);
/// The type's first spelling, for messages ("uchar", "float", ...).
const char* ply_name(PlyType t);

/// \brief Reads binary scalars of either byte order from `data`; the caller checks has() first.
class BinaryReader {
 public:
  BinaryReader(std::string_view data, bool big_endian) : data_(data), big_(big_endian) {}
  std::size_t remaining() const { return data_.size() - pos_; }
  std::size_t position() const { return pos_; }
  void skip(std::size_t n) { pos_ += n; }
  bool has(std::size_t n) const { return n <= remaining(); }

  /// The next value of type `t`, as a double (exact for every PLY type).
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
  /// The next value of integer type `t`.
  long long integer(PlyType t) { return static_cast<long long>(real(t)); }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  bool big_;
};

/// One `property` line: a scalar, or a list with its count type.
struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  ///< the item type for lists
  bool list = false;
  PlyType count_type = PlyType::kUInt8;
};

/// One `element` line and the properties declared after it.
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t line = 0;  ///< 1-based line of the `element` line
};

/// \brief How the header is read, and whose messages its errors carry.
enum class PlyReading {
  /// The mesh pre-check's: the first line is exactly "ply"; every line is a PLY 1.0 keyword with
  /// exactly its arguments, free of control bytes; `format ... 1.0` once; counts up to
  /// kMaxMeshCount; no element, and no property of an element, declared twice. Errors name the line.
  kStrict,
  /// The cloud reader's: the bytes start with "ply"; only the properties of elements named
  /// "vertex" are read (scalars of a known type); counts are plain decimal digits; unknown lines
  /// and extra words are ignored, and the format is checked by the caller.
  kTolerant,
};

/// The header as read; what it means for a mesh or a cloud is the caller's to check.
struct PlyHeader {
  std::string format;                ///< as written: ascii, binary_little_endian, ... ("" when absent, kTolerant)
  std::vector<PlyElement> elements;  ///< in file order (kTolerant: properties of "vertex" elements only)
  std::size_t body = 0;              ///< byte offset of the first byte after the end_header line
  std::size_t body_line = 1;         ///< 1-based line number of the body's first line
};

/// \brief Reads the header of the PLY file `bytes` up to and including its end_header line.
/// Throws InputError naming `source` (and the line, kStrict) at the first problem.
PlyHeader read_ply_header(std::string_view bytes, const std::string& source, PlyReading reading);

/// A whole token as a count of plain decimal digits (at most 19: "-1", "+3", "12abc", "1e3" are
/// not), as the cloud readers (PLY kTolerant, PCD) take counts.
bool parse_decimal_count(std::string_view s, std::size_t& out);

}  // namespace symgrasp::io::ply
