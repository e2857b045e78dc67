// The compare's statistics against known values (tools/kestrel/compare_stats.hpp).
#include "compare_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "kestrel/portable_random.hpp"

using namespace kestrel::cli;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

TEST(WilsonInterval, EightOfTenAtNinetyFivePercent) {
  // p = 0.8, n = 10, z = 1.96: the textbook (0.490, 0.943).
  const Interval w = wilson_interval(8, 10);
  EXPECT_NEAR(w.lo, 0.4902, 1e-4);
  EXPECT_NEAR(w.hi, 0.9433, 1e-4);
}

TEST(WilsonInterval, AllOrNothingStaysInsideTheUnitInterval) {
  // 0/n: [0, z^2 / (n + z^2)]; n/n: [n / (n + z^2), 1].
  const double z2 = kZ95 * kZ95;
  const Interval none = wilson_interval(0, 10), all = wilson_interval(10, 10);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, z2 / (10 + z2), 1e-12);
  EXPECT_NEAR(all.lo, 10 / (10 + z2), 1e-12);
  EXPECT_EQ(all.hi, 1.0);
  const Interval nothing = wilson_interval(0, 0);
  EXPECT_EQ(nothing.lo, 0.0);
  EXPECT_EQ(nothing.hi, 1.0);
  EXPECT_THROW(wilson_interval(11, 10), std::invalid_argument);
}

TEST(Median, OddEvenAndInfinite) {
  EXPECT_EQ(median({3, 1, 2}), 2);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(median({1, kInf, kInf}), kInf);     // most failed: the median failed
  EXPECT_EQ(median({1, 2, kInf, kInf}), kInf);  // half failed: the midpoint with inf is inf
  EXPECT_EQ(median({1, 2, 3, kInf}), 2.5);      // a failure moves the median, it is not dropped
  EXPECT_EQ(median({-kInf, kInf}), 0.0);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(BootstrapMedian, ContainsTheTrueMedianAndIsReproducible) {
  std::mt19937_64 rng(7);
  std::vector<double> x(201);
  for (double& v : x) v = kestrel::portable_uniform(rng, 0.0, 10.0);  // true median 5
  const Interval ci = bootstrap_median_interval(x, 0.95, 2000, 1);
  EXPECT_LT(ci.lo, 5.0);
  EXPECT_GT(ci.hi, 5.0);
  EXPECT_LE(ci.lo, median(x));
  EXPECT_GE(ci.hi, median(x));
  EXPECT_LT(ci.hi - ci.lo, 3.0);  // n = 201: the median's standard error is about 0.35
  const Interval again = bootstrap_median_interval(x, 0.95, 2000, 1);
  EXPECT_EQ(again.lo, ci.lo);
  EXPECT_EQ(again.hi, ci.hi);
}

TEST(BootstrapMedian, CoversTheTrueMedianAboutNinetyFivePercentOfTheTime) {
  int covered = 0;
  const int samples = 200;
  for (int s = 0; s < samples; ++s) {
    std::mt19937_64 rng(1000 + s);
    std::vector<double> x(41);
    for (double& v : x) v = kestrel::portable_uniform(rng, 0.0, 1.0);
    const Interval ci = bootstrap_median_interval(x, 0.95, 1000, s + 1);
    covered += ci.lo <= 0.5 && 0.5 <= ci.hi;
  }
  EXPECT_GE(covered, 0.88 * samples);
  EXPECT_LT(covered, samples);  // an interval that always covers is too wide to be a 95 % one
}

TEST(BootstrapMedian, FailuresReachTheUpperBound) {
  std::vector<double> x = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  x.insert(x.end(), 8, kInf);  // 8 of 18 failed
  const MedianEstimate m = estimate_median(x);
  EXPECT_EQ(m.n, 18);
  EXPECT_EQ(m.median, 9.5);  // the 9th and 10th of 18 in order: 9 and 10
  EXPECT_EQ(m.ci.hi, kInf);
  EXPECT_GT(m.ci.lo, 4.0);
}

TEST(PairedDifferences, InfiniteEntriesAreFailures) {
  EXPECT_EQ(paired_difference(kInf, kInf), 0.0);  // both failed: a tie
  EXPECT_EQ(paired_difference(1.0, kInf), kInf);  // only the variant failed
  EXPECT_EQ(paired_difference(kInf, 1.0), -kInf);
  EXPECT_EQ(paired_difference(1.0, 3.5), 2.5);
  // a: reference, b: variant; d = b - a = {1, inf, -inf, 0, -1}.
  const PairedComparison c = compare_paired({1, 2, kInf, kInf, 5}, {2, kInf, 3, kInf, 4});
  EXPECT_EQ(c.pairs, 5);
  EXPECT_EQ(c.a_better, 2);
  EXPECT_EQ(c.b_better, 2);
  EXPECT_EQ(c.ties, 1);
  EXPECT_EQ(c.difference.median, 0.0);
  EXPECT_EQ(c.sign_test_p, 1.0);
  EXPECT_THROW(compare_paired({1, 2}, {1}), std::invalid_argument);
}

TEST(PairedDifferences, AVariantThatAlwaysWins) {
  std::vector<double> a, b;
  for (int i = 0; i < 10; ++i) {
    a.push_back(10.0 + i);
    b.push_back(i == 0 ? kInf : 8.0 + i);  // 2 faster on 9 problems, failed on one
  }
  const PairedComparison c = compare_paired(a, b);
  EXPECT_EQ(c.b_better, 9);
  EXPECT_EQ(c.a_better, 1);
  EXPECT_EQ(c.difference.median, -2.0);
  EXPECT_NEAR(c.sign_test_p, 2.0 * 11 / 1024, 1e-15);  // P(X <= 1 | n = 10) doubled
}

TEST(SignTest, KnownValues) {
  EXPECT_EQ(sign_test_p(0, 0), 1.0);
  EXPECT_NEAR(sign_test_p(0, 5), 2.0 / 32, 1e-15);
  EXPECT_NEAR(sign_test_p(9, 1), 0.021484375, 1e-15);
  EXPECT_NEAR(sign_test_p(3, 3), 1.0, 1e-15);
  EXPECT_NEAR(sign_test_p(600, 400) / 2.7284641560660184e-10, 1.0, 1e-7);  // exact, large n (log space)
}
