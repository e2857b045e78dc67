// The IMU-response check (imu_response.hpp) and its bias filter
// (imu_bias_filter.hpp) on synthetic motion: a vehicle whose true motion is
// known, an IMU with body-fixed biases, an estimate that follows the truth or
// comes loose.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "kestrel/imu_response.hpp"

using namespace kestrel;

namespace {
constexpr double kG = 9.81;
constexpr double kDt = 0.02;     // 50 Hz IMU and control, as the paper pipeline
constexpr double kWindow = 2.0;  // supervisor.imu_response_window

struct Truth {
  Vec3 velocity;      ///< map
  Vec3 acceleration;  ///< map
  double yaw;
  double yaw_rate;
};

struct Sensors {
  Vec3 accel_bias = Vec3::Zero();
  Vec3 gyro_bias = Vec3::Zero();
};

// Level flight (the tilt of an acceleration is left out: the IMU still
// measures it, and the check compares accelerations, not attitudes).
ImuSample imu_of(double t, const Truth& x, const Sensors& s) {
  const Mat3 R = Eigen::AngleAxisd(x.yaw, Vec3::UnitZ()).toRotationMatrix();
  ImuSample m;
  m.t = t;
  m.specific_force = R.transpose() * (x.acceleration + Vec3(0, 0, kG)) + s.accel_bias;
  m.angular_velocity = Vec3(0, 0, x.yaw_rate) + s.gyro_bias;
  return m;
}

VehicleState estimate_of(double t, const Truth& x, const Vec3& velocity) {
  VehicleState e;
  e.t = t;
  e.valid = true;
  e.velocity = velocity;
  e.orientation = Quat(Eigen::AngleAxisd(x.yaw, Vec3::UnitZ()));
  return e;
}

// Flies `truth` from t0 to t1 in steps of kDt; `estimated` gives the
// estimate's velocity (the truth's unless it comes loose). Returns the
// largest discrepancy in the air.
double fly(ImuResponseMonitor& m, double t0, double t1, const Sensors& s, bool airborne,
           const std::function<Truth(double)>& truth,
           const std::function<Vec3(double, const Truth&)>& estimated = nullptr, double* first_over = nullptr,
           double limit = 1e9) {
  double worst = 0;
  for (double t = t0; t < t1 - 1e-9; t += kDt) {
    const Truth x = truth(t);
    m.imu(imu_of(t, x, s));
    m.estimate(t, estimate_of(t, x, estimated ? estimated(t, x) : x.velocity), airborne);
    worst = std::max(worst, m.discrepancy());
    if (first_over && *first_over < 0 && m.discrepancy() > limit + m.margin()) *first_over = t;
  }
  return worst;
}

Truth hover(double) { return {Vec3::Zero(), Vec3::Zero(), 0.3, 0.0}; }

// The attitude probe's worst biases (configs/campaign/attitude_probe.yaml).
const Sensors kBiased{Vec3(0.15, -0.12, 0.05), Vec3(0.008, -0.01, 0.004)};
}  // namespace

TEST(ImuResponse, OnTheGroundNothingIsJudged) {
  ImuResponseMonitor m(kWindow);
  EXPECT_EQ(fly(m, 0, 20, kBiased, false, hover), 0.0);
}

// Airborne at once, no ground phase: a 0.15 m/s^2 bias alone is 0.3 m/s
// over 2 s, and the gyro's tilts the IMU's acceleration by as much again.
// The biases' uncertainty widens the limit until they are learnt.
TEST(ImuResponse, UnlearntBiasesWidenTheLimitSoAHoverRaisesNoAlarm) {
  ImuResponseMonitor m(kWindow);
  double over = -1, first_margin = -1;
  for (double t = 0; t < 60; t += kDt) {
    const Truth x = hover(t);
    m.imu(imu_of(t, x, kBiased));
    m.estimate(t, estimate_of(t, x, x.velocity), true);
    if (first_margin < 0 && m.margin() > 0) first_margin = m.margin();
    if (over < 0 && m.discrepancy() > 1.0 + m.margin()) over = t;
  }
  EXPECT_LT(over, 0) << "false alarm at t = " << over;
  EXPECT_GT(first_margin, 1.0);
  EXPECT_LT(m.margin(), 0.3);  // learnt in flight
}

TEST(ImuResponse, BiasesLearntOnTheGroundLeaveAHoverQuiet) {
  ImuResponseMonitor m(kWindow);
  fly(m, 0, 10, kBiased, false, hover);
  EXPECT_LT(fly(m, 10, 60, kBiased, true, hover), 0.05);
  EXPECT_LT(m.margin(), 0.3);
}

// A low-pass of the difference could not follow a body-fixed bias through a
// turn on the spot (three false alarms in five flights of the probe).
TEST(ImuResponse, ATurnOnTheSpotWithBiasedSensorsIsNoDiscrepancy) {
  ImuResponseMonitor m(kWindow);
  fly(m, 0, 10, kBiased, false, hover);
  const auto turning = [](double t) { return Truth{Vec3::Zero(), Vec3::Zero(), 0.3 + 0.5 * (t - 10), 0.5}; };
  EXPECT_LT(fly(m, 10, 40, kBiased, true, turning), 0.15);
}

TEST(ImuResponse, AccelerationsTheEstimateFollowsAreNoDiscrepancy) {
  ImuResponseMonitor m(kWindow);
  fly(m, 0, 10, kBiased, false, hover);
  // 2 m/s back and forth along x with a period of 8 s, heading constant.
  const auto surging = [](double t) {
    const double w = 2 * M_PI / 8;
    return Truth{Vec3(2 * std::sin(w * (t - 10)), 0, 0), Vec3(2 * w * std::cos(w * (t - 10)), 0, 0), 0.3, 0.0};
  };
  EXPECT_LT(fly(m, 10, 50, kBiased, true, surging), 0.15);
}

// The hole of the command check: coasting at 1.5 m/s while the odometry
// holds a pose. The estimate stops within a second; nothing is commanded.
TEST(ImuResponse, AnEstimateThatStopsWhileTheVehicleCoastsIsSeenWithinSeconds) {
  ImuResponseMonitor m(kWindow);
  fly(m, 0, 10, kBiased, false, hover);
  const auto coasting = [](double) { return Truth{Vec3(1.5, 0, 0), Vec3::Zero(), 0.3, 0.0}; };
  fly(m, 10, 30, kBiased, true, coasting);
  const auto stopping = [](double t, const Truth& x) {
    return t < 30 ? x.velocity : x.velocity * std::max(0.0, 1.0 - (t - 30));
  };
  double over = -1;
  Eigen::Vector2d error_then = Eigen::Vector2d::Zero();
  for (double t = 30; t < 40 && over < 0; t += kDt) {
    const Truth x = coasting(t);
    m.imu(imu_of(t, x, kBiased));
    m.estimate(t, estimate_of(t, x, stopping(t, x)), true);
    if (m.discrepancy() > 1.0 + m.margin()) {
      over = t;
      error_then = m.velocity_error();
    }
  }
  ASSERT_GT(over, 0) << "never seen";
  EXPECT_LT(over - 30, 2.0);
  // How much faster the vehicle moves than estimated, as the blind descent
  // brakes from it: the estimate's velocity plus this is the truth's.
  EXPECT_NEAR(stopping(over, coasting(over)).x() + error_then.x(), 1.5, 0.2);
  EXPECT_NEAR(error_then.y(), 0.0, 0.2);
}

TEST(ImuResponse, ALooseEstimateIsNotLearntAsABias) {
  ImuResponseMonitor m(kWindow);
  fly(m, 0, 10, kBiased, false, hover);
  const auto coasting = [](double) { return Truth{Vec3(1.5, 0, 0), Vec3::Zero(), 0.3, 0.0}; };
  fly(m, 10, 30, kBiased, true, coasting);
  const Eigen::Matrix<double, 6, 1> before = m.biases().biases();
  // The estimate stops within a second; while the difference is in the
  // window it is seen, and not one of those windows is learnt.
  double over = -1;
  fly(m, 30, 33, kBiased, true, coasting, [](double t, const Truth& x) { return x.velocity * std::max(0.0, 30 - t + 1); },
      &over, 1.0);
  EXPECT_GT(over, 0) << "never seen";
  const Eigen::Matrix<double, 6, 1> after = m.biases().biases();
  EXPECT_LT((after.head<3>() - before.head<3>()).norm(), 0.01) << "m/s^2";
  EXPECT_LT((after.tail<3>() - before.tail<3>()).norm(), 0.001) << "rad/s";
  // Stopped for good: once the stop has left the window, estimate (stopped)
  // and IMU (no acceleration) agree again.
  const auto stopped = [](double, const Truth&) { return Vec3::Zero(); };
  EXPECT_LT(fly(m, 33, 50, kBiased, true, coasting, stopped), 0.1);
}

TEST(ImuResponse, AnImuGapIsNotJudged) {
  ImuResponseMonitor m(kWindow);
  fly(m, 0, 10, kBiased, false, hover);
  fly(m, 10, 20, kBiased, true, hover);
  // Estimates on, IMU off for 2 s, the estimate off by 1 m/s: nothing measured to compare with.
  for (double t = 20; t < 22; t += kDt) {
    m.estimate(t, estimate_of(t, hover(t), Vec3(1, 0, 0)), true);
    if (t > 20.1) {  // a shorter gap is bridged by the last sample
      EXPECT_EQ(m.discrepancy(), 0.0) << t;
    }
  }
}

// The hardware threw for a second while the vehicle braked from 1.5 m/s:
// once the IMU is back, its last sample before the gap must not be taken
// to have held through it (it was: a landing's braking seen as a loose
// estimate in the hardware_throw and imu_nan scenarios).
TEST(ImuResponse, NoSampleIsHeldAcrossAGapThatEnded) {
  ImuResponseMonitor m(kWindow);
  fly(m, 0, 10, kBiased, false, hover);
  const auto braking = [](double t) {
    if (t < 20) return Truth{Vec3(1.5, 0, 0), Vec3::Zero(), 0.3, 0.0};
    if (t < 21.5) return Truth{Vec3(1.5 - (t - 20), 0, 0), Vec3(-1, 0, 0), 0.3, 0.0};
    return Truth{Vec3::Zero(), Vec3::Zero(), 0.3, 0.0};
  };
  fly(m, 10, 20, kBiased, true, braking);
  for (double t = 20; t < 21; t += kDt) m.estimate(t, estimate_of(t, braking(t), braking(t).velocity), true);
  EXPECT_LT(fly(m, 21, 30, kBiased, true, braking), 0.15);
}

TEST(ImuResponse, ADisabledCheckSaysNothing) {
  ImuResponseMonitor m(0.0);
  const auto coasting = [](double) { return Truth{Vec3(1.5, 0, 0), Vec3::Zero(), 0.3, 0.0}; };
  EXPECT_EQ(fly(m, 0, 20, kBiased, true, coasting, [](double, const Truth&) { return Vec3::Zero(); }), 0.0);
}
