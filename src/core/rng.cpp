// Counter-based random streams: Philox4x32-10 (Salmon, Moraes, Dror, Shaw, SC 2011), keyed by a
// hash of the trial's identity. The output of a stream depends only on its key and how many
// numbers were drawn from it, never on threads or on other streams.
#include "core/core.hpp"

#include <cmath>

namespace symgrasp {
namespace {

constexpr std::uint32_t kPhiloxM0 = 0xD2511F53u, kPhiloxM1 = 0xCD9E8D57u;
constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9u, kPhiloxW1 = 0xBB67AE85u;

// SplitMix64 finalizer (Steele, Lea, Flood 2014): a bijective 64-bit mix.
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Absorbs one field into a running hash; lengths are absorbed too, so ("ab","c") != ("a","bc").
void absorb(std::uint64_t& h, std::uint64_t v) { h = mix64(h ^ mix64(v + 0x9E3779B97F4A7C15ull)); }
void absorb(std::uint64_t& h, const std::string& s) {
  absorb(h, static_cast<std::uint64_t>(s.size()));
  std::uint64_t fnv = 0xCBF29CE484222325ull;  // FNV-1a
  for (unsigned char c : s) fnv = (fnv ^ c) * 0x100000001B3ull;
  absorb(h, fnv);
}

std::uint64_t hash_key(const StreamKey& k, std::uint64_t domain) {
  std::uint64_t h = domain;
  absorb(h, k.seed);
  absorb(h, k.experiment);
  absorb(h, k.object);
  absorb(h, k.location);
  absorb(h, static_cast<std::uint64_t>(k.trial));
  absorb(h, k.stage);
  return h;
}

}  // namespace

std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> c,
                                           std::array<std::uint32_t, 2> k) {
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = std::uint64_t(kPhiloxM0) * c[0];
    const std::uint64_t p1 = std::uint64_t(kPhiloxM1) * c[2];
    c = {std::uint32_t(p1 >> 32) ^ c[1] ^ k[0], std::uint32_t(p1),
         std::uint32_t(p0 >> 32) ^ c[3] ^ k[1], std::uint32_t(p0)};
    k[0] += kPhiloxW0;
    k[1] += kPhiloxW1;
  }
  return c;
}

RandomStream::RandomStream(const StreamKey& key) {
  // 128 bits of stream identity: 64 in Philox's key, 64 in the counter's upper half; the lower
  // half counts blocks (2^64 blocks of four 32-bit outputs per stream).
  const std::uint64_t lo = hash_key(key, 0x73796D6772617370ull);  // "symgrasp"
  key_ = {std::uint32_t(lo), std::uint32_t(lo >> 32)};
  identity_hi_ = hash_key(key, 0x53747265616D4B79ull);
}

std::uint32_t RandomStream::next_u32() {
  if (used_ == 4) {
    buffer_ = philox4x32_10({std::uint32_t(block_), std::uint32_t(block_ >> 32),
                             std::uint32_t(identity_hi_), std::uint32_t(identity_hi_ >> 32)},
                            key_);
    ++block_;
    used_ = 0;
  }
  return buffer_[used_++];
}

std::uint64_t RandomStream::next_u64() {
  const std::uint64_t hi = next_u32();
  return (hi << 32) | next_u32();
}

double RandomStream::uniform() { return double(next_u64() >> 11) * 0x1.0p-53; }

double RandomStream::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

std::uint64_t RandomStream::uniform_int(std::uint64_t n) {
  if (n == 0) throw std::invalid_argument("RandomStream::uniform_int: n must be positive");
  // Lemire-free simple rejection: accept draws below the largest multiple of n.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t x;
  do {
    x = next_u64();
  } while (x >= limit);
  return x % n;
}

double RandomStream::gaussian() {
  if (spare_gaussian_) {
    const double g = *spare_gaussian_;
    spare_gaussian_.reset();
    return g;
  }
  // Box–Muller; u1 in (0, 1] so that log(u1) is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * kPi * u2;
  spare_gaussian_ = r * std::sin(a);
  return r * std::cos(a);
}

RandomStream RandomStream::substream(std::uint64_t index) const {
  RandomStream s = *this;
  std::uint64_t lo = (std::uint64_t(key_[1]) << 32) | key_[0];
  absorb(lo, index);
  absorb(s.identity_hi_, index);
  s.key_ = {std::uint32_t(lo), std::uint32_t(lo >> 32)};
  s.block_ = 0;
  s.used_ = 4;
  s.spare_gaussian_.reset();
  return s;
}

Vec3 RandomStream::unit_vector() {
  const double z = uniform(-1.0, 1.0);
  const double a = uniform(0.0, 2.0 * kPi);
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {s * std::cos(a), s * std::sin(a), z};
}

}  // namespace symgrasp
