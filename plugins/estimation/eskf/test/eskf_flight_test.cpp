// The error-state filter on the synthetic control-test flight with the
// simulator's flight-controller IMU: what issue 29 asks of it under a real
// flight controller's 2 deg attitude error, beside the paper's EKF on the
// same data, and on a bare IMU.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "consistency_run.hpp"
#include "ekf.hpp"
#include "sim_imu_events.hpp"

namespace kestrel::eskf {
namespace {

double rmse(const testing::Run& r) {
  double sum = 0.0;
  for (const auto& s : r.samples) sum += s.velocity_error.squaredNorm();
  return std::sqrt(sum / static_cast<double>(r.samples.size()));
}

double worst_tilt(const testing::Run& r, double after) {
  double worst = 0.0;
  for (const auto& s : r.samples)
    if (s.t >= after) worst = std::max(worst, s.tilt_error);
  return worst;
}

TEST(EskfFlight, TwoDegreeAttitudeErrorLeavesTheVelocityGood) {
  const sim::ImuConfig imu = testing::flight_controller_imu(0.035);
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const testing::Run r = testing::fly(EskfConfig{}, imu, seed);  // the plugin's defaults, not a matched tuning
    const double v = rmse(r), tilt = worst_tilt(r, 2.0);
    std::printf("seed %lu, 2 deg FC attitude: velocity RMSE %.4f m/s, worst tilt error %.3f deg\n",
                static_cast<unsigned long>(seed), v, tilt * 180.0 / M_PI);
    EXPECT_LE(v, 0.05);
    EXPECT_LE(tilt, 0.5 * M_PI / 180.0) << "the LiDAR pose should hold roll and pitch well below the FC's 2 deg";
  }
}

TEST(EskfFlight, ThePaperEkfOnTheSameDataTakesTheAttitudeAsTheTruth) {
  // The mechanism the issue suspected: the paper's EKF rotates the accelerometer with the FC
  // attitude, 2 deg of tilt is 0.34 m/s^2 of false horizontal acceleration.
  const sim::ImuConfig imu = testing::flight_controller_imu(0.035);
  const ekf::testing::ControlTestFlight flight;
  ekf::testing::SensorConfig sensors;
  sensors.odom_rot_sigma = 0.003;
  const auto events = ekf::testing::sim_imu_events(flight, imu, sensors, 1);
  ekf::Ekf paper;
  Eskf error_state;
  const auto a = ekf::testing::run_filter(paper, flight, events);
  const auto b = ekf::testing::run_filter(error_state, flight, events);
  const double ekf_rmse = ekf::testing::velocity_rmse(a, 2.0, flight.duration());
  const double eskf_rmse = ekf::testing::velocity_rmse(b, 2.0, flight.duration());
  std::printf("2 deg FC attitude, same data: velocity RMSE ekf %.4f, eskf %.4f m/s\n", ekf_rmse, eskf_rmse);
  EXPECT_GT(ekf_rmse, 2.0 * eskf_rmse);
}

TEST(EskfFlight, RunsOnABareImu) {
  // A recording's gyro and accelerometer alone: the LiDAR pose aligns the filter by itself.
  const sim::ImuConfig imu = testing::flight_controller_imu();
  const testing::Run r = testing::fly(EskfConfig{}, imu, 2, /*bare_imu=*/true);
  const double v = rmse(r), tilt = worst_tilt(r, 2.0);
  std::printf("bare IMU: velocity RMSE %.4f m/s, worst tilt error %.3f deg\n", v, tilt * 180.0 / M_PI);
  EXPECT_LE(v, 0.05);
  EXPECT_LE(tilt, 0.5 * M_PI / 180.0);
}

TEST(EskfFlight, TheAccelerometerBiasIsLearned) {
  const sim::ImuConfig imu = testing::flight_controller_imu();
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const testing::Run r = testing::fly(EskfConfig{}, imu, seed);
    std::printf("seed %lu: accelerometer bias error at the end %.4f %.4f %.4f m/s^2 (bias 1-sigma %.2f)\n",
                static_cast<unsigned long>(seed), r.accel_bias_error.x(), r.accel_bias_error.y(),
                r.accel_bias_error.z(), imu.accel_bias_initial);
    EXPECT_LE(r.accel_bias_error.cwiseAbs().maxCoeff(), 0.03);
  }
}

TEST(EskfFlight, LateOdometryEqualsTimeOrder) {
  // Arrival order (odometry 50 ms late) and stamp order must give the same states.
  const ekf::testing::ControlTestFlight flight;
  auto events = ekf::testing::sim_imu_events(flight, testing::flight_controller_imu(), {}, 3);
  Eskf late, ordered;
  for (const auto& e : events) e.is_imu ? late.add_imu(e.imu, e.arrival) : late.add_odometry(e.odom, e.arrival);
  std::stable_sort(events.begin(), events.end(), [](const auto& a, const auto& b) {
    return (a.is_imu ? a.imu.t : a.odom.t) < (b.is_imu ? b.imu.t : b.odom.t);
  });
  for (const auto& e : events) e.is_imu ? ordered.add_imu(e.imu) : ordered.add_odometry(e.odom);
  EXPECT_GT(late.counters().late_inputs, 300);
  EXPECT_EQ(ordered.counters().late_inputs, 0);
  const double t = flight.duration() - 0.3;
  const VehicleState a = late.state(t), b = ordered.state(t);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_LT((a.position - b.position).norm(), 1e-9);
  EXPECT_LT((a.velocity - b.velocity).norm(), 1e-9);
  EXPECT_LT(a.orientation.angularDistance(b.orientation), 1e-9);
}

TEST(EskfFlight, OneSecondOdometryDropoutIsBridgedByTheImu) {
  ekf::testing::SensorConfig s;
  s.dropout_start = 20.0;
  s.dropout_end = 21.0;
  const ekf::testing::ControlTestFlight flight;
  const auto events = ekf::testing::sim_imu_events(flight, testing::flight_controller_imu(), s, 4);
  Eskf filter;
  const auto r = ekf::testing::run_filter(filter, flight, events);
  const double during = ekf::testing::max_velocity_error(r, s.dropout_start, s.dropout_end + s.odom_latency);
  std::printf("1 s odometry dropout: largest velocity error %.3f m/s\n", during);
  EXPECT_LT(during, 0.3);
  // The gap is reported while it lasts.
  Eskf live;
  for (const auto& e : events) {
    if (e.arrival > 20.9) break;
    e.is_imu ? live.add_imu(e.imu, e.arrival) : live.add_odometry(e.odom, e.arrival);
  }
  const EskfHealth h = live.health(20.9);
  EXPECT_FALSE(h.ok);
  EXPECT_NE(h.reason.find("odometry gap"), std::string::npos) << h.reason;
}

}  // namespace
}  // namespace kestrel::eskf
