// The IMU-response check's slow-slip statistic (imu_drift.hpp): the sum of
// consecutive response windows, judged by the biases from before the span.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/imu_drift.hpp"
#include "kestrel/imu_response.hpp"

using namespace kestrel;

namespace {
constexpr double kG = 9.81;
constexpr double kDt = 0.02;  // 50 Hz IMU and control
constexpr double kWindow = 2.0;
constexpr int kSpanWindows = 4;  // supervisor.imu_drift_span 8 s

const Vec3 kAccelBias(0.15, -0.12, 0.05);
const Vec3 kGyroBias(0.008, -0.01, 0.004);

// Level flight at a constant heading; `accel` along map x.
ImuSample imu_at(double t, double accel, double yaw) {
  const Mat3 R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  ImuSample m;
  m.t = t;
  m.specific_force = R.transpose() * Vec3(accel, 0, kG) + kAccelBias;
  m.angular_velocity = kGyroBias;
  return m;
}

VehicleState estimate_at(double t, double vx, double yaw) {
  VehicleState e;
  e.t = t;
  e.valid = true;
  e.velocity = Vec3(vx, 0, 0);
  e.orientation = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
  return e;
}

ImuResponseMonitor monitor() { return ImuResponseMonitor(kWindow, 1.0, kSpanWindows); }

/// On the ground for 10 s, then 20 s of cruise at `v` with the estimate right.
void take_off_and_cruise(ImuResponseMonitor& m, double v, double yaw) {
  for (double t = 0; t < 10; t += kDt) {
    m.imu(imu_at(t, 0, yaw));
    m.estimate(t, estimate_at(t, 0, yaw), false);
  }
  for (double t = 10; t < 30; t += kDt) {
    m.imu(imu_at(t, 0, yaw));
    m.estimate(t, estimate_at(t, v, yaw), true);
  }
}

ImuBiasFilter::Regressor regressor(double dt) {
  ImuBiasFilter::Regressor H = ImuBiasFilter::Regressor::Zero();
  H(0, 0) = H(1, 1) = dt;
  return H;
}
}  // namespace

// The tunnel's slow slip: the odometry slides 0.3 m/s^2 behind while the
// vehicle cruises on. Every 2 s window sees 0.6 m/s, under the 1 m/s limit;
// the span of four sees 2.4 m/s.
TEST(ImuDrift, ASlipUnderTheWindowLimitAddsUpOverTheSpan) {
  ImuResponseMonitor m = monitor();
  const double yaw = 0.4, v = 3.0;
  take_off_and_cruise(m, v, yaw);
  ASSERT_LT(m.margin(), 0.3) << "the biases should be learnt by now";
  double worst_window = 0, seen = -1;
  Eigen::Vector2d error_then = Eigen::Vector2d::Zero();
  for (double t = 30; t < 45 && seen < 0; t += kDt) {
    m.imu(imu_at(t, 0, yaw));
    m.estimate(t, estimate_at(t, v - 0.3 * (t - 30), yaw), true);
    worst_window = std::max(worst_window, m.discrepancy() - m.margin());
    if (m.drift().complete() && m.drift().discrepancy() > 1.5 + m.drift().margin()) {
      seen = t;
      error_then = m.drift().velocity_error();
    }
  }
  EXPECT_LT(worst_window, 1.0) << "the window alone would have seen it";
  ASSERT_GT(seen, 0) << "the slip was never seen";
  EXPECT_LT(seen - 30, 10.0);  // at most a span and a window late
  // What the span gained: the estimate lags by 0.3 m/s^2 times the span.
  EXPECT_NEAR(error_then.x(), 0.3 * m.drift().span(), 0.2);
  EXPECT_NEAR(error_then.y(), 0.0, 0.2);
  EXPECT_NEAR(m.drift().span(), kSpanWindows * kWindow, 0.1);
}

// What the biases leave in a flight the estimate follows, accelerating and
// turning: nothing the span adds up.
TEST(ImuDrift, AFlightTheEstimateFollowsStaysQuiet) {
  ImuResponseMonitor m = monitor();
  take_off_and_cruise(m, 0.0, 0.3);
  double worst = 0, v = 0, yaw = 0.3;
  bool judged = false;
  for (double t = 30; t < 90; t += kDt) {
    const double a = 2 * (2 * M_PI / 8) * std::cos(2 * M_PI / 8 * (t - 30));  // 2 m/s back and forth
    const double rate = t > 60 ? 0.3 : 0.0;
    yaw += rate * kDt;
    ImuSample s = imu_at(t, a, yaw);
    s.angular_velocity.z() += rate;
    m.imu(s);
    m.estimate(t, estimate_at(t, v, yaw), true);
    // The estimate's velocity along map x: the heading turns the body, not the path.
    v += a * kDt;
    if (m.drift().complete()) {
      judged = true;
      worst = std::max(worst, m.drift().discrepancy() - m.drift().margin());
    }
  }
  EXPECT_TRUE(judged);
  EXPECT_LT(worst, 0.5);
}

TEST(ImuDrift, OnlyConsecutiveWindowsInTheAirMakeASpan) {
  ImuBiasFilter biases;
  ImuDrift d(3);
  const Eigen::Vector2d raw(0.6, 0.0);
  d.add(0, 2, raw, regressor(2), true, biases);
  d.add(2.02, 4, raw, regressor(2), true, biases);
  EXPECT_FALSE(d.complete());
  d.add(4.5, 6.5, raw, regressor(2), true, biases);  // half a second unjudged: a new span
  EXPECT_FALSE(d.complete());
  d.add(6.52, 8.5, raw, regressor(2), true, biases);
  d.add(8.5, 10.5, raw, regressor(2), true, biases);
  ASSERT_TRUE(d.complete());
  EXPECT_NEAR(d.discrepancy(), 1.8, 1e-9);  // biases unknown (zero): the sum of three
  EXPECT_NEAR(d.span(), 10.5 - 4.5, 1e-9);
  // The prior's 0.3 m/s^2 over 6 s, 2 sigma: the margin of an unlearnt filter.
  EXPECT_NEAR(d.margin(), 2 * 0.3 * 6, 1e-9);
  d.add(10.5, 12.5, raw, regressor(2), false, biases);  // landed
  EXPECT_FALSE(d.complete());
  EXPECT_EQ(d.discrepancy(), 0.0);
}

// The span is judged by the biases from before it: a filter that learnt the
// slip's windows as a bias meanwhile does not excuse them.
TEST(ImuDrift, TheSpanIsJudgedByTheBiasesFromBeforeIt) {
  ImuBiasFilter before;
  ImuDrift d(2);
  const Eigen::Vector2d raw(0.6, 0.0);
  d.add(0, 2, raw, regressor(2), true, before);
  ImuBiasFilter taught = before;
  for (int i = 0; i < 20; ++i) taught.update(2.0 + i * 0.1, raw, regressor(2));  // a 0.3 m/s^2 "bias"
  ASSERT_GT(taught.biases()[0], 0.25);
  d.add(2, 4, raw, regressor(2), true, taught);
  ASSERT_TRUE(d.complete());
  EXPECT_NEAR(d.discrepancy(), 1.2, 1e-9);
}

TEST(ImuDrift, ADisabledStatisticSaysNothing) {
  ImuBiasFilter biases;
  ImuDrift d(0);
  for (int i = 0; i < 5; ++i) d.add(2 * i, 2 * i + 2, Eigen::Vector2d(5, 0), regressor(2), true, biases);
  EXPECT_FALSE(d.complete());
  ImuResponseMonitor off(kWindow, 1.0, 0);
  take_off_and_cruise(off, 3.0, 0.0);
  EXPECT_FALSE(off.drift().complete());
}
