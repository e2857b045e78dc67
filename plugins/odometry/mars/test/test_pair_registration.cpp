// Two sweeps registered on their own (register_pair, `kestrel register`):
// the basin on the simulator's geometry, and a covariance that matches the
// errors actually made (NEES within its chi-square bounds).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "flight.hpp"
#include "pair_registration.hpp"

using namespace kestrel;
using namespace kestrel::mars;

namespace {
synth::Flight still_at(const Iso3& T) {
  synth::Flight f;
  f.base = [T](double) { return T; };
  return f;
}
Iso3 pose(const Vec3& t, double yaw, double roll = 0.0) {
  Iso3 T = Iso3::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
  T.translation() = t;
  return T;
}
Eigen::Matrix<double, 6, 1> error_of(const Iso3& est, const Iso3& truth) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = est.translation() - truth.translation();
  const Eigen::AngleAxisd d(est.rotation() * truth.rotation().transpose());
  e.tail<3>() = d.angle() * d.axis();
  return e;
}
}  // namespace

// From a guess 1 m and 15 degrees off, a sweep of the room is brought back
// onto another taken from elsewhere (different rays, different noise).
TEST(PairRegistration, RecoversALargeGuessErrorInTheRoom) {
  const synth::BoxWorld world = synth::box_room();
  const Iso3 A = pose(Vec3(-2, 0, 1.5), 0.3), B = pose(Vec3(-1.2, 0.6, 1.6), 0.55, 0.03);
  synth::Recorder ta{&world, {}, still_at(A)}, tb{&world, {}, still_at(B)};
  tb.rng.seed(99);
  const Scan target = ta.scan(0), source = tb.scan(0);
  const Iso3 truth = A.inverse() * B;
  const Iso3 guess = truth * pose(Vec3(0.6, -0.8, 0.0), 15 * M_PI / 180);
  std::vector<Vec3f> placed;
  const PairRegistration r = register_pair(MarsConfig{}, Iso3::Identity(), target, source, guess, &placed);
  const Eigen::Matrix<double, 6, 1> e = error_of(r.T_target_source, truth);
  EXPECT_LT(e.head<3>().norm(), 0.01);
  EXPECT_LT(e.tail<3>().norm(), 0.1 * M_PI / 180);
  EXPECT_FALSE(r.degenerate) << r.note;
  ASSERT_EQ(placed.size(), source.points.size());
  // The source's points, placed, are where the truth puts them.
  double worst = 0;
  for (size_t k = 0; k < placed.size(); k += 97) {
    const LidarPoint& p = source.points[k];
    worst = std::max(worst, (placed[k].cast<double>() - truth * Vec3(p.x, p.y, p.z)).norm());
  }
  EXPECT_LT(worst, 0.05);
}

// The reported covariance is as large as the errors: over independent
// pairs of sweeps (poses, rays and noise all differ), the mean NEES of the
// 6-dof error lies inside the two-sided 99 % chi-square interval.
TEST(PairRegistration, CovarianceMatchesTheErrorsMade) {
  const synth::BoxWorld world = synth::box_room();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(-6, 6), y(-3, 3), z(1.0, 3.0), yaw(-M_PI, M_PI), small(-0.3, 0.3);
  const int pairs = 24;
  double sum = 0;
  for (int i = 0; i < pairs; ++i) {
    const Iso3 A = pose(Vec3(x(rng), y(rng), z(rng)), yaw(rng));
    const Iso3 B = A * pose(Vec3(small(rng), small(rng), 0.5 * small(rng)), small(rng));
    synth::Recorder ta{&world, {}, still_at(A)}, tb{&world, {}, still_at(B)};
    ta.rng.seed(1000 + i);
    tb.rng.seed(2000 + i);
    const Iso3 truth = A.inverse() * B;
    const PairRegistration r =
        register_pair(MarsConfig{}, Iso3::Identity(), ta.scan(0), tb.scan(0), Iso3::Identity(), nullptr);
    const Eigen::Matrix<double, 6, 1> e = error_of(r.T_target_source, truth);
    const double n = e.dot(r.covariance.ldlt().solve(e));
    sum += n;
    std::printf("  pair %2d: error %.4f m %.4f deg, NEES %.2f\n", i, e.head<3>().norm(), e.tail<3>().norm() * 180 / M_PI,
                n);
  }
  const double mean = sum / pairs;
  // chi-square(6 * 24 = 144): 0.5 % and 99.5 % quantiles 104.0 and 191.0, divided by 24.
  std::printf("mean NEES over %d pairs: %.2f (honest: 6, 99 %% interval [4.33, 7.96])\n", pairs, mean);
  EXPECT_GT(mean, 104.0 / pairs) << "the covariance is too pessimistic";
  EXPECT_LT(mean, 191.0 / pairs) << "the covariance is too confident";
}
