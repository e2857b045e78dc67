// Hover after take-off with the odometry scan registration really gives:
// poses off by several millimetres whose covariance (the inverse Hessian of
// thousands of surfel residuals) claims a fraction of a millimetre. The
// indoor_gate take-off bobbed for 15 s on this: the filter pinned its
// position to every pose, its vertical velocity became the 10 Hz difference
// of the poses (0.14 m/s RMS off), and the controller chased it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ekf.hpp"
#include "synthetic_flight.hpp"

namespace kestrel::ekf {
namespace {

using testing::SensorConfig;
using testing::VerticalBobFlight;

/// Vertical velocity RMSE after the first two seconds of a 1.8 m hover bobbing +-0.1 m every 2 s.
double vz_rmse(const SensorConfig& s, const EkfConfig& c = {}) {
  const VerticalBobFlight flight(1.8, 0.1, 2.0, 20.0);
  Ekf ekf(c);
  return testing::velocity_rmse_axes(testing::run_filter(ekf, flight, testing::make_events(flight, s)), 2.0,
                                     flight.duration())
      .z();
}

SensorConfig overconfident_odometry(uint64_t seed) {
  SensorConfig s;
  s.seed = seed;
  s.odom_sigma = 0.007;             // MARS's z error in the indoor_gate hover
  s.odom_reported_sigma = 0.0005;   // what its covariance claims
  return s;
}

TEST(EkfHover, VerticalVelocityFollowsTheTruthDespiteAnOverconfidentOdometryCovariance) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const SensorConfig overconfident = overconfident_odometry(seed);
    SensorConfig honest = overconfident;
    honest.odom_reported_sigma = honest.odom_sigma;
    EkfConfig told_the_truth;  // the true noise, nothing to floor
    told_the_truth.odom_position_floor = 0.0;
    const double rmse = vz_rmse(overconfident), best = vz_rmse(honest, told_the_truth);
    std::printf("seed %lu: vertical velocity RMSE %.4f m/s (%.4f with an honest covariance)\n",
                static_cast<unsigned long>(seed), rmse, best);
    // Close to what the filter does knowing the true noise, far from the
    // odometry differences (0.007 * sqrt(2) / 0.1 s = 0.1 m/s off).
    EXPECT_LE(rmse, 1.25 * best) << "seed " << seed;
    EXPECT_LE(rmse, 0.04) << "seed " << seed;
  }
}

TEST(EkfHover, TakingTheClaimedCovarianceAtItsWordMakesTheVelocityTheOdometryDifference) {
  // The same data without the floor: the failure the floor exists for.
  EkfConfig c;
  c.odom_position_floor = 0.0;
  const double rmse = vz_rmse(overconfident_odometry(1), c);
  std::printf("no floor: vertical velocity RMSE %.4f m/s\n", rmse);
  EXPECT_GT(rmse, 0.06);
}

TEST(EkfHover, AnHonestOdometryCovarianceAboveTheFloorIsUsedAsIs) {
  // 1.5 cm poses reporting 1.5 cm: the floor (1 cm) changes nothing.
  SensorConfig s;
  EkfConfig no_floor;
  no_floor.odom_position_floor = 0.0;
  EXPECT_DOUBLE_EQ(vz_rmse(s), vz_rmse(s, no_floor));
}

TEST(EkfHover, AWeakOdometryDirectionKeepsItsLargeVariance) {
  // Registration in a corridor: 1 mm across, 0.5 m along x. The floor lifts
  // y and z to 1 cm but must not shrink or rotate the weak x axis.
  Ekf ekf;
  OdometryEstimate o;
  o.t = 0.0;
  o.covariance = Mat6::Identity() * 1e-6;
  o.covariance(0, 0) = 0.25;
  ASSERT_TRUE(ekf.add_odometry(o).accepted);
  const Vec3 sigma = ekf.position_sigma();
  const double init = EkfConfig{}.init_position_sigma;
  EXPECT_NEAR(sigma.x(), std::sqrt(0.25 + init * init), 1e-9);
  EXPECT_NEAR(sigma.y(), std::sqrt(0.01 * 0.01 + init * init), 1e-9);
  EXPECT_NEAR(sigma.z(), sigma.y(), 1e-12);
}

}  // namespace
}  // namespace kestrel::ekf
