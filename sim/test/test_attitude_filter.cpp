// The flight controller's attitude (AttitudeFilter through ImuModel's Filter
// source): the errors it must show are those of a complementary filter on a
// real IMU, each measured against its parameter.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/sim/dynamics.hpp"
#include "kestrel/sim/imu.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

ImuConfig filter_source() {
  ImuConfig c;
  c.attitude_source = AttitudeSource::Filter;
  c.accel_bias_initial = c.accel_bias_walk = 0.0;
  c.gyro_bias_walk = 0.0;
  return c;
}

/// Tilt between the estimate and the truth: the angle between their "up" directions in the body.
double tilt_error(const Quat& estimate, const Quat& truth) {
  const Vec3 a = estimate.conjugate() * Vec3::UnitZ(), b = truth.conjugate() * Vec3::UnitZ();
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

/// Acceleration along x: `a` m/s^2 from t0 for `duration` s, ramped in and out over 0.5 s.
double ramp_acceleration(double t, double t0, double duration, double a) {
  const auto smooth = [](double x) { x = std::clamp(x, 0.0, 1.0); return x * x * (3 - 2 * x); };
  return a * (smooth((t - t0) / 0.5) - smooth((t - t0 - duration) / 0.5));
}

/// A multirotor flying that acceleration: tilted along a + g, the gyro's true rate the tilt's rate.
TruthState accelerating(double t, double t0, double duration, double a) {
  const auto pitch = [&](double tt) { return std::atan2(ramp_acceleration(tt, t0, duration, a), kGravity); };
  TruthState s;
  s.t = t;
  s.acceleration = Vec3(ramp_acceleration(t, t0, duration, a), 0.0, 0.0);
  s.pose.orientation = Quat(Eigen::AngleAxisd(pitch(t), Vec3::UnitY()));
  const double h = 1e-5;
  s.angular_velocity = Vec3(0.0, (pitch(t + h) - pitch(t - h)) / (2 * h), 0.0);
  return s;
}

}  // namespace

/// The worst tilt error at rest between 40 and 60 s, gyro bias 0.005 rad/s per axis, no other noise.
double tilt_at_rest_with_a_gyro_bias(double ki) {
  ImuConfig c = filter_source();
  c.accel_noise_density = c.gyro_noise_density = 0.0;
  c.gyro_bias_initial = 0.005;
  c.attitude_filter.ki = ki;
  Rng rng(3);
  ImuModel imu(c, rng);
  double worst = 0.0;
  for (int k = 0; k < 50 * 60; ++k) {
    const ImuSample s = imu.measure(accelerating(0.02 * k, 1e9, 0.0, 0.0), rng);
    if (k > 50 * 40) worst = std::max(worst, tilt_error(s.orientation, Quat::Identity()));
  }
  return worst;
}

TEST(AttitudeFilter, AtRestTheIntegralLearnsTheGyroBias) {
  // Without the integral a bias b holds the tilt off by b / kp; with it the error dies out.
  const double with = tilt_at_rest_with_a_gyro_bias(0.02), without = tilt_at_rest_with_a_gyro_bias(0.0);
  std::printf("at rest, gyro bias 0.005 rad/s: tilt error %.3f deg with the integral, %.3f without\n",
              with * 180 / M_PI, without * 180 / M_PI);
  EXPECT_LT(with, 0.1 * without);
  EXPECT_GT(without, 0.5 * M_PI / 180);
}

TEST(AttitudeFilter, TheGyroNoiseWandersTheTiltByTenthsOfADegree) {
  ImuConfig c = filter_source();  // the simulator's default gyro and accelerometer noise
  Rng rng(8);
  ImuModel imu(c, rng);
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 50 * 120; ++k) {
    const ImuSample s = imu.measure(accelerating(0.02 * k, 1e9, 0.0, 0.0), rng);
    if (k < 50 * 20) continue;
    sum += std::pow(tilt_error(s.orientation, Quat::Identity()), 2);
    ++n;
  }
  const double rms = std::sqrt(sum / n);
  std::printf("at rest, default sensor noise: tilt error %.3f deg RMS\n", rms * 180 / M_PI);
  EXPECT_GT(rms, 0.05 * M_PI / 180);
  EXPECT_LT(rms, 1.0 * M_PI / 180);
}

TEST(AttitudeFilter, ASustainedAccelerationLeansTheEstimateAndItRecovers) {
  // 1 m/s^2 for 3 s: the accelerometer's "gravity" leans by atan(1 / 9.81) = 5.8 deg, the
  // estimate follows with time constant 1 / kp: 5.8 (1 - exp(-3 kp)) deg at the end.
  ImuConfig c = filter_source();
  c.accel_noise_density = c.gyro_noise_density = c.gyro_bias_initial = 0.0;
  Rng rng(4);
  ImuModel imu(c, rng);
  double at_end = 0.0, after = 0.0;
  for (int k = 0; k < 50 * 30; ++k) {
    const double t = 0.02 * k;
    const TruthState truth = accelerating(t, 5.0, 3.0, 1.0);
    const ImuSample s = imu.measure(truth, rng);
    const double e = tilt_error(s.orientation, truth.pose.orientation);
    if (std::abs(t - 8.0) < 1e-9) at_end = e;
    if (t > 8.0 + 4.0 / c.attitude_filter.kp) after = std::max(after, e);
  }
  const double expected = std::atan(1.0 / kGravity) * (1.0 - std::exp(-3.0 * c.attitude_filter.kp));
  std::printf("1 m/s^2 for 3 s: tilt error %.2f deg at its end (expected %.2f), %.3f deg after recovering\n",
              at_end * 180 / M_PI, expected * 180 / M_PI, after * 180 / M_PI);
  EXPECT_NEAR(at_end, expected, 0.15 * expected);
  EXPECT_GT(at_end, 1.0 * M_PI / 180) << "a flight controller's attitude leans by degrees in a manoeuvre";
  EXPECT_LT(after, 0.3 * M_PI / 180);
}

TEST(AttitudeFilter, VibrationHasItsRmsOnBothSensors) {
  ImuConfig c = filter_source();
  c.accel_noise_density = c.gyro_noise_density = c.gyro_bias_initial = 0.0;
  c.vibration_accel = 0.8;
  c.vibration_gyro = 0.05;
  Rng rng(5);
  ImuModel imu(c, rng);
  Vec3 sa = Vec3::Zero(), sg = Vec3::Zero();
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const ImuSample s = imu.measure(accelerating(0.02 * k, 1e9, 0.0, 0.0), rng);
    sa += (s.specific_force - Vec3(0, 0, kGravity)).cwiseAbs2() / n;
    sg += s.angular_velocity.cwiseAbs2() / n;
  }
  std::printf("vibration RMS: accel %.3f %.3f %.3f m/s^2, gyro %.4f %.4f %.4f rad/s\n", std::sqrt(sa.x()),
              std::sqrt(sa.y()), std::sqrt(sa.z()), std::sqrt(sg.x()), std::sqrt(sg.y()), std::sqrt(sg.z()));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(sa[i]), c.vibration_accel, 0.1 * c.vibration_accel);
    EXPECT_NEAR(std::sqrt(sg[i]), c.vibration_gyro, 0.1 * c.vibration_gyro);
  }
}

TEST(AttitudeFilter, ItsYawDriftsWithTheGyroZBias) {
  // No magnetometer: nothing corrects the yaw, a z bias b turns it by b per second.
  ImuConfig c = filter_source();
  c.accel_noise_density = c.gyro_noise_density = c.gyro_bias_initial = 0.0;
  Rng rng(6);
  ImuModel imu(c, rng);
  ImuSample s;
  for (int k = 0; k <= 50 * 10; ++k) {
    TruthState truth = accelerating(0.02 * k, 1e9, 0.0, 0.0);
    truth.angular_velocity = Vec3(0, 0, 0.01);  // read as a 0.01 rad/s bias: the truth does not turn
    truth.pose.orientation = Quat::Identity();
    s = imu.measure(truth, rng);
  }
  const double yaw = 2.0 * std::atan2(s.orientation.z(), s.orientation.w());
  EXPECT_NEAR(yaw, 0.1, 0.005);
}

TEST(AttitudeFilter, TheNoiseSourceIsUnchangedWithoutVibration) {
  // Old flights stay bit-identical: no extra random draws unless vibration is on.
  Rng a(7), b(7);
  ImuModel plain(ImuConfig{}, a);
  ImuConfig c;
  c.attitude_filter.kp = 1.0;  // unused by the Noise source
  ImuModel same(c, b);
  for (int k = 0; k < 100; ++k) {
    const TruthState t = accelerating(0.02 * k, 0.5, 1.0, 0.5);
    const ImuSample x = plain.measure(t, a), y = same.measure(t, b);
    ASSERT_EQ(x.specific_force, y.specific_force);
    ASSERT_EQ(x.orientation.coeffs(), y.orientation.coeffs());
  }
}
