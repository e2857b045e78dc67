#pragma once
// The statistics of `kestrel compare` (docs/comparisons.md): success rates
// with their Wilson interval, medians with percentile-bootstrap intervals,
// and per-problem paired differences between two variants.
//
// A failed task enters the figures as +infinity (time, duration, cost), not
// left out: a planner that fails the hard problems must not look faster for
// it. Medians and sign tests are well defined on such samples; means are not.
#include <cstdint>
#include <vector>

namespace kestrel::cli {

struct Interval {
  double lo = 0, hi = 0;
};

/// The normal quantile of a two-sided 95 % interval.
constexpr double kZ95 = 1.959963984540054;

/// Wilson's score interval for `successes` of `trials` (Wilson 1927). Unlike
/// the normal approximation it stays inside [0, 1] and is not degenerate at
/// 0/n or n/n. No trials: [0, 1].
Interval wilson_interval(int successes, int trials, double z = kZ95);

/// The sample median (the midpoint of the two middle values for an even
/// count). Infinite entries are ordered as usual; when the two middle values
/// are -inf and +inf the median is 0 (the two sides balance). Empty: NaN.
double median(std::vector<double> sample);

/// Percentile-bootstrap interval of the median: `resamples` resamples with
/// replacement, drawn with std::mt19937_64(seed) through portable_index, so
/// a seed gives the same interval everywhere. Empty sample: [NaN, NaN].
Interval bootstrap_median_interval(const std::vector<double>& sample, double level = 0.95, int resamples = 2000,
                                   uint64_t seed = 1);

struct MedianEstimate {
  int n = 0;
  double median = 0;
  Interval ci;  ///< 95 % bootstrap
};
MedianEstimate estimate_median(const std::vector<double>& sample, uint64_t seed = 1);

/// b - a for one problem, where either may be +inf (failed): inf - inf is 0
/// (both failed: a tie), inf - x is +inf, x - inf is -inf.
double paired_difference(double a, double b);

/// Per-problem paired comparison of variant b against reference a (smaller
/// is better): the differences b - a, how often each was better, the median
/// difference with its bootstrap interval, and the two-sided exact sign test.
struct PairedComparison {
  int pairs = 0, a_better = 0, b_better = 0, ties = 0;
  MedianEstimate difference;
  double sign_test_p = 1;
};
/// `a` and `b` hold the same problems in the same order; throws
/// std::invalid_argument if their sizes differ.
PairedComparison compare_paired(const std::vector<double>& a, const std::vector<double>& b, uint64_t seed = 1);

/// Two-sided exact binomial (sign) test of `wins` against `losses` at p = 1/2.
double sign_test_p(int wins, int losses);

}  // namespace kestrel::cli
