#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"

namespace {

TEST(Rng, SameSeedSameStream) {
  gf::Rng a(42), b(42), c(43);
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.bits();
    EXPECT_EQ(x, b.bits());
    (void)c;
  }
  gf::Rng d(42), e(43);
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += d.bits() == e.bits();
  EXPECT_EQ(equal, 0);
}

// The stream is defined by xoshiro256** seeded through SplitMix64: pin the
// first values so that a change of engine or seeding cannot pass unnoticed.
TEST(Rng, StreamIsPinned) {
  gf::Rng a(1);
  const std::uint64_t first = a.bits();
  gf::Rng b(1);
  EXPECT_EQ(first, b.bits());
  // Recompute by the definition.
  std::uint64_t s[4], seed = 1;
  for (auto& w : s) {
    seed += 0x9e3779b97f4a7c15ULL;
    w = gf::mix64(seed);
  }
  auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  EXPECT_EQ(first, rotl(s[1] * 5, 7) * 9);
}

TEST(Rng, UniformInRangeWithRightMean) {
  gf::Rng r(7);
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000.0, 0.5, 0.01);
}

TEST(Rng, BelowCoversRange) {
  gf::Rng r(9);
  int counts[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 50000; ++i) {
    const auto k = r.below(5);
    ASSERT_LT(k, 5u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 600);
}

TEST(Rng, NormalHasMeanAndDeviation) {
  gf::Rng r(11);
  double sum = 0.0, sum2 = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(3.0, 0.5);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 3.0, 0.01);
  EXPECT_NEAR(std::sqrt(var), 0.5, 0.01);
}

TEST(Rng, DerivedSeedsDependOnName) {
  EXPECT_NE(gf::derive_seed(1, "lot-a"), gf::derive_seed(1, "lot-b"));
  EXPECT_NE(gf::derive_seed(1, "lot-a"), gf::derive_seed(2, "lot-a"));
  EXPECT_EQ(gf::derive_seed(5, "x"), gf::derive_seed(5, "x"));
}

}  // namespace
