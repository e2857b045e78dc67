#include "compare_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "kestrel/portable_random.hpp"

namespace kestrel::cli {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double midpoint(double a, double b) {
  if (a == b) return a;                            // also both +inf, or both -inf
  if (std::isinf(a) && std::isinf(b)) return 0.0;  // -inf and +inf
  return a + (b - a) / 2;                          // one infinite: that infinity
}
}  // namespace

Interval wilson_interval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  if (successes < 0 || successes > trials) throw std::invalid_argument("wilson_interval: successes outside [0, trials]");
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  // At 0/n and n/n the bound is 0 or 1 exactly (in exact arithmetic), not a rounding off it.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half), successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

double median(std::vector<double> x) {
  if (x.empty()) return kNaN;
  const size_t mid = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(mid), x.end());
  const double upper = x[mid];
  if (x.size() % 2 == 1) return upper;
  const double lower = *std::max_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(mid));
  return midpoint(lower, upper);
}

Interval bootstrap_median_interval(const std::vector<double>& x, double level, int resamples, uint64_t seed) {
  if (x.empty()) return {kNaN, kNaN};
  if (!(level > 0 && level < 1) || resamples < 1)
    throw std::invalid_argument("bootstrap_median_interval: level in (0, 1) and resamples >= 1");
  std::mt19937_64 rng(seed);
  std::vector<double> medians(static_cast<size_t>(resamples)), resample(x.size());
  for (double& m : medians) {
    for (double& v : resample) v = x[portable_index(rng, x.size())];
    m = median(resample);
  }
  std::sort(medians.begin(), medians.end());
  const double alpha = 1 - level;
  const auto B = static_cast<double>(resamples);
  const auto lo = static_cast<size_t>(std::floor(alpha / 2 * B));
  const auto hi = static_cast<size_t>(std::max(0.0, std::ceil((1 - alpha / 2) * B) - 1));
  return {medians[std::min(lo, medians.size() - 1)], medians[std::min(hi, medians.size() - 1)]};
}

MedianEstimate estimate_median(const std::vector<double>& x, uint64_t seed) {
  return {static_cast<int>(x.size()), median(x), bootstrap_median_interval(x, 0.95, 2000, seed)};
}

double paired_difference(double a, double b) {
  if (a == b) return 0.0;  // including inf == inf: both failed
  return b - a;
}

double sign_test_p(int wins, int losses) {
  const int n = wins + losses;
  if (n == 0) return 1.0;
  const int k = std::min(wins, losses);
  // P(X <= k) for X ~ Binomial(n, 1/2), summed in log space (n may be large).
  const double log_half_n = n * std::log(0.5), log_n_fact = std::lgamma(n + 1.0);
  double tail = 0;
  for (int i = 0; i <= k; ++i) tail += std::exp(log_n_fact - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) + log_half_n);
  return std::min(1.0, 2 * tail);
}

PairedComparison compare_paired(const std::vector<double>& a, const std::vector<double>& b, uint64_t seed) {
  if (a.size() != b.size()) throw std::invalid_argument("compare_paired: the variants do not hold the same problems");
  PairedComparison c;
  std::vector<double> d;
  d.reserve(a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const double di = paired_difference(a[i], b[i]);
    if (std::isnan(di)) continue;  // a missing figure pairs with nothing
    d.push_back(di);
    if (di > 0) ++c.a_better;
    else if (di < 0) ++c.b_better;
    else ++c.ties;
  }
  c.pairs = static_cast<int>(d.size());
  c.difference = estimate_median(d, seed);
  c.sign_test_p = sign_test_p(c.a_better, c.b_better);
  return c;
}

}  // namespace kestrel::cli
