// Portable draws (kestrel/portable_random.hpp): pinned values, so that a
// change to the generator, which would change every campaign flight and
// generated world, cannot pass unnoticed; and, with libstdc++, the same
// values as its distributions (the runs drawn before stay what they were).
#include "kestrel/portable_random.hpp"

#include <gtest/gtest.h>

#include <random>

using kestrel::fnv1a64;
using kestrel::PortableNormal;
using kestrel::portable_uniform;

TEST(PortableRandom, Fnv1aKnownValues) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);  // the offset basis
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
  static_assert(fnv1a64("a") == 0xaf63dc4c8601ec8cull, "usable at compile time");
}

TEST(PortableRandom, UnitIntervalStaysBelowOne) {
  EXPECT_EQ(kestrel::unit_interval(0), 0.0);
  EXPECT_LT(kestrel::unit_interval(UINT64_MAX), 1.0);
  EXPECT_EQ(kestrel::unit_interval(UINT64_MAX), 0x1.fffffffffffffp-1);
  EXPECT_EQ(kestrel::unit_interval(1ull << 63), 0.5);
}

TEST(PortableRandom, PinnedUniformDraws) {
  // std::mt19937_64 is the standard's, bit for bit: its first output at the
  // default seed 5489 is 14514284786278117030.
  std::mt19937_64 a;
  EXPECT_EQ(portable_uniform(a, 0.0, 1.0), 0x1.92da3239eded6p-1);
  std::mt19937_64 b(3);
  EXPECT_EQ(portable_uniform(b, -2.0, 5.0), 0x1.e94f03e8d724cp+0);
}

TEST(PortableRandom, PinnedNormalDraws) {
  std::mt19937_64 rng(42);
  PortableNormal n;
  EXPECT_EQ(n(rng), 0x1.68f438d8aec29p-1);
  EXPECT_EQ(n(rng), 0x1.4b37d0b4daa8fp+0);  // the pair's second deviate, kept from the first call
  EXPECT_EQ(n(rng), -0x1.25efc127557c7p-1);
  PortableNormal scaled(10.0, 2.0);
  std::mt19937_64 again(42);
  EXPECT_EQ(scaled(again), 0x1.68f438d8aec29p-1 * 2.0 + 10.0);
}

TEST(PortableRandom, IndexInRange) {
  std::mt19937_64 rng(1);
  std::vector<int> seen(7, 0);
  for (int i = 0; i < 7000; ++i) ++seen.at(kestrel::portable_index(rng, 7));
  for (int c : seen) EXPECT_GT(c, 800);  // about 1000 each
}

#ifdef __GLIBCXX__
TEST(PortableRandom, SameAsLibstdcxxDistributions) {
  std::mt19937_64 a(2024), b(2024);
  std::uniform_real_distribution<double> u(-3.0, 7.0);
  std::normal_distribution<double> n(1.0, 0.5);
  PortableNormal pn(1.0, 0.5);
  for (int i = 0; i < 10000; ++i) {
    ASSERT_EQ(portable_uniform(a, -3.0, 7.0), u(b)) << "draw " << i;
    ASSERT_EQ(pn(a), n(b)) << "draw " << i;
  }
}
#endif
