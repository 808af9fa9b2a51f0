// Seeded random streams (rng.cpp). Every random draw comes from a stream keyed by
// (seed, experiment, object, location, trial, stage): the same key gives the same sequence
// whatever the call order or thread. Philox4x32-10 (Salmon et al., "Parallel random numbers:
// as easy as 1, 2, 3", SC 2011) plus the project's own uniform and Gaussian transforms, because
// the standard library's distributions differ between implementations.
#pragma once

#include "core/geometry.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace symgrasp {

struct StreamKey {
  std::uint64_t seed = 0;
  std::string experiment, object, location;
  std::int64_t trial = 0;
  std::string stage;
};

/// One Philox4x32-10 block: 4 outputs for a 128-bit counter and 64-bit key.
std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> counter,
                                           std::array<std::uint32_t, 2> key);

class RandomStream {
 public:
  explicit RandomStream(const StreamKey& key);
  std::uint32_t next_u32();
  std::uint64_t next_u64();
  double uniform();                           ///< [0, 1), 53 random bits
  double uniform(double lo, double hi);       ///< [lo, hi)
  std::uint64_t uniform_int(std::uint64_t n); ///< [0, n), unbiased (rejection)
  double gaussian();                          ///< standard normal (Box–Muller)
  double gaussian(double mean, double stddev) { return mean + stddev * gaussian(); }
  Vec3 unit_vector();                         ///< uniform on the sphere
  /// An independent stream derived from this stream's key and `index` (not its position):
  /// lets parallel loops draw per row or per item and stay identical whatever the threads.
  RandomStream substream(std::uint64_t index) const;

 private:
  std::array<std::uint32_t, 2> key_;
  std::uint64_t identity_hi_;  // second 64 bits of the stream identity, in the counter
  std::uint64_t block_ = 0;
  std::array<std::uint32_t, 4> buffer_{};
  int used_ = 4;
  std::optional<double> spare_gaussian_;
};

}  // namespace symgrasp
