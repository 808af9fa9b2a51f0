#include <gtest/gtest.h>

#include <thread>

#include "core/core.hpp"

using namespace symgrasp;

TEST(Philox, MatchesRandom123KnownAnswers) {
  // Known-answer vectors of Philox4x32-10 from Random123's kat_vectors.
  EXPECT_EQ(philox4x32_10({0, 0, 0, 0}, {0, 0}),
            (std::array<std::uint32_t, 4>{0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u}));
  EXPECT_EQ(philox4x32_10({0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu}, {0xffffffffu, 0xffffffffu}),
            (std::array<std::uint32_t, 4>{0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu}));
  EXPECT_EQ(philox4x32_10({0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u}, {0xa4093822u, 0x299f31d0u}),
            (std::array<std::uint32_t, 4>{0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}));
}

namespace {
StreamKey key(std::int64_t trial, const std::string& stage = "noise") {
  return StreamKey{7, "dataset", "soda_can", "C3", trial, stage};
}
std::vector<double> draw(const StreamKey& k, int n) {
  RandomStream s(k);
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(s.gaussian());
  return v;
}
}  // namespace

TEST(RandomStream, SameKeySameNumbersWhateverOrderOrThread) {
  const auto a = draw(key(3), 100);
  // Interleave draws from another stream, then recreate: the sequence depends only on the key.
  RandomStream other(key(4));
  RandomStream again(key(3));
  std::vector<double> b;
  for (int i = 0; i < 100; ++i) {
    other.uniform();
    b.push_back(again.gaussian());
  }
  EXPECT_EQ(a, b);
  std::vector<double> c;
  std::thread t([&] { c = draw(key(3), 100); });
  t.join();
  EXPECT_EQ(a, c);
}

TEST(RandomStream, EveryKeyFieldSeparatesStreams) {
  const auto base = draw(key(3), 4);
  StreamKey k = key(3);
  k.seed = 8;
  EXPECT_NE(base, draw(k, 4));
  k = key(3); k.experiment = "table1"; EXPECT_NE(base, draw(k, 4));
  k = key(3); k.object = "soup_can"; EXPECT_NE(base, draw(k, 4));
  k = key(3); k.location = "C4"; EXPECT_NE(base, draw(k, 4));
  EXPECT_NE(base, draw(key(4), 4));
  EXPECT_NE(base, draw(key(3, "holes"), 4));
}

TEST(RandomStream, UniformAndGaussianMoments) {
  RandomStream s(key(1));
  const int n = 200000;
  double sum = 0, sum2 = 0, usum = 0;
  for (int i = 0; i < n; ++i) {
    const double g = s.gaussian(2.0, 3.0);
    sum += g;
    sum2 += g * g;
    const double u = s.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    usum += u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // Standard errors: mean 3/sqrt(n) = 0.0067, variance 9*sqrt(2/n) = 0.028; allow ~5 sigma.
  EXPECT_NEAR(mean, 2.0, 0.035);
  EXPECT_NEAR(var, 9.0, 0.15);
  EXPECT_NEAR(usum / n, 0.5, 0.0035);  // sd of the mean 0.289/sqrt(n) = 0.00065
}

TEST(RandomStream, UniformIntIsInRangeAndCoversIt) {
  RandomStream s(key(2));
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const auto v = s.uniform_int(7);
    ASSERT_LT(v, 7u);
    ++counts[v];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);  // binomial sd ≈ 93
}

TEST(RandomStream, SubstreamsDependOnKeyAndIndexOnly) {
  RandomStream a(key(1)), b(key(1));
  b.uniform();  // the parent's position does not matter
  EXPECT_EQ(a.substream(5).next_u64(), b.substream(5).next_u64());
  EXPECT_NE(a.substream(5).next_u64(), a.substream(6).next_u64());
  EXPECT_NE(a.substream(5).next_u64(), RandomStream(key(2)).substream(5).next_u64());
}
