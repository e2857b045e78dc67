#include "consistency_run.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "sim_imu_events.hpp"

namespace kestrel::eskf::testing {

sim::ImuConfig flight_controller_imu(double attitude_noise) {
  sim::ImuConfig c;
  c.attitude_noise = attitude_noise;
  c.accel_bias_initial = 0.1;
  c.gyro_bias_initial = 0.005;
  return c;
}

EskfConfig matched_config(const sim::ImuConfig& imu) {
  EskfConfig c;
  c.accel_noise = imu.accel_noise_density;
  c.gyro_noise = imu.gyro_noise_density;
  c.accel_bias_walk = imu.accel_bias_walk;
  c.gyro_bias_walk = imu.gyro_bias_walk;
  c.attitude_correlation = imu.attitude_noise_tau;
  c.init_accel_bias_sigma = imu.accel_bias_initial;
  c.init_gyro_bias_sigma = imu.gyro_bias_initial;
  c.odom_position_floor = c.odom_rotation_floor = 0.0;  // the synthetic odometry's covariance is honest
  return c;
}

Run fly(const EskfConfig& config, const sim::ImuConfig& imu, uint64_t seed, bool bare_imu) {
  const ekf::testing::ControlTestFlight flight;
  ekf::testing::SensorConfig sensors;
  sensors.odom_rot_sigma = 0.003;
  Vec3 true_accel_bias = Vec3::Zero();
  auto events = ekf::testing::sim_imu_events(flight, imu, sensors, seed, &true_accel_bias);
  Eskf filter(config);
  Run run;
  for (auto& e : events) {
    if (!e.is_imu) {
      filter.add_odometry(e.odom, e.arrival);
      continue;
    }
    if (bare_imu) e.imu.has_orientation = false;
    filter.add_imu(e.imu, e.arrival);
    if (!filter.initialized()) continue;
    const ekf::testing::Truth tr = flight.at(filter.time());
    const NominalState& x = filter.nominal();
    Eigen::Matrix<double, 9, 1> err;
    err.segment<3>(0) = tr.p - x.p;
    err.segment<3>(3) = tr.v - x.v;
    err.segment<3>(6) = log_rotation(x.q.conjugate() * tr.q);
    const Eigen::Matrix<double, 9, 9> P = filter.covariance().topLeftCorner<9, 9>();
    RunSample s;
    s.t = filter.time();
    s.nees = err.dot(P.ldlt().solve(err));
    const Vec3 up_est = x.q.conjugate() * Vec3::UnitZ(), up_true = tr.q.conjugate() * Vec3::UnitZ();
    s.tilt_error = std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0));
    s.velocity_error = err.segment<3>(3);
    run.samples.push_back(s);
  }
  run.odometry_nis_sum = filter.counters().odometry_nis.sum;
  run.odometry_updates = filter.counters().odometry_nis.count;
  run.accel_bias_error = true_accel_bias - filter.nominal().accel_bias;
  return run;
}

}  // namespace kestrel::eskf::testing
