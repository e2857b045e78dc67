// The filter's consistency (issue 29): over Monte Carlo flights with the
// simulator's flight-controller IMU at 2 deg attitude error, the errors must
// match the covariance the filter claims. NEES of position, velocity and
// attitude (9 dof) averaged over the runs, and the odometry's NIS (6 dof),
// within their two-sided 95 % chi-square bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "consistency_run.hpp"

namespace kestrel::eskf {
namespace {

constexpr int kRuns = 24;

/// Two-sided 95 % bounds of the mean of n chi-square variables with k dof
/// each (Wilson-Hilferty approximation of the chi-square quantiles).
std::pair<double, double> chi2_mean_bounds(int k, long n) {
  const double dof = static_cast<double>(k) * static_cast<double>(n);
  const auto quantile = [dof](double z) {
    const double a = 2.0 / (9.0 * dof);
    return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
  };
  return {quantile(-1.96) / static_cast<double>(n), quantile(1.96) / static_cast<double>(n)};
}

struct MonteCarlo {
  std::map<long, std::pair<double, int>> nees_at;  // by 0.5 s slot: sum, runs
  double nis_sum = 0.0;
  long nis_count = 0;
  std::vector<double> run_nis;
};

const MonteCarlo& monte_carlo() {
  static const MonteCarlo mc = [] {
    MonteCarlo m;
    const sim::ImuConfig imu = testing::flight_controller_imu();
    for (int seed = 1; seed <= kRuns; ++seed) {
      const testing::Run r = testing::fly(testing::matched_config(imu), imu, static_cast<uint64_t>(seed));
      for (const auto& s : r.samples) {
        // Every 0.5 s after a 5 s start: NEES samples this far apart are nearly independent.
        const double slot = s.t / 0.5;
        if (s.t < 5.0 || std::abs(slot - std::round(slot)) > 1e-6) continue;
        auto& acc = m.nees_at[std::lround(slot)];
        acc.first += s.nees;
        ++acc.second;
      }
      m.nis_sum += r.odometry_nis_sum;
      m.nis_count += r.odometry_updates;
      m.run_nis.push_back(r.odometry_nis_sum / static_cast<double>(r.odometry_updates));
    }
    return m;
  }();
  return mc;
}

TEST(EskfConsistency, NeesOfPositionVelocityAttitudeWithinChiSquareBounds) {
  const MonteCarlo& mc = monte_carlo();
  const auto [lo, hi] = chi2_mean_bounds(9, kRuns);
  int inside = 0, total = 0;
  double sum = 0.0;
  for (const auto& [slot, acc] : mc.nees_at) {
    if (acc.second != kRuns) continue;
    const double mean = acc.first / kRuns;
    sum += mean;
    ++total;
    if (mean >= lo && mean <= hi) ++inside;
  }
  ASSERT_GT(total, 50);
  const double anees = sum / total;
  std::printf("NEES (9 dof) averaged over %d runs: mean %.2f, %d of %d instants within [%.2f, %.2f]\n", kRuns,
              anees, inside, total, lo, hi);
  // A consistent filter has 95 % of the instants inside; neighbouring instants are correlated.
  EXPECT_GE(inside, static_cast<int>(0.85 * total));
  EXPECT_GE(anees, lo);
  EXPECT_LE(anees, hi);
}

TEST(EskfConsistency, OdometryNisWithinChiSquareBounds) {
  const MonteCarlo& mc = monte_carlo();
  const double mean = mc.nis_sum / static_cast<double>(mc.nis_count);
  // Innovations of a consistent filter are white: every run's mean over its updates is bounded.
  const long per_run = mc.nis_count / kRuns;
  const auto [lo, hi] = chi2_mean_bounds(6, per_run);
  int inside = 0;
  for (double r : mc.run_nis) inside += r >= lo && r <= hi;
  std::printf("odometry NIS (6 dof): mean %.3f over %ld updates; %d of %d runs within [%.2f, %.2f]\n", mean,
              mc.nis_count, inside, kRuns, lo, hi);
  EXPECT_GE(inside, kRuns - 3);
  EXPECT_NEAR(mean, 6.0, 0.5);
}

}  // namespace
}  // namespace kestrel::eskf
