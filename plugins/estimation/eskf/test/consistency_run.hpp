#pragma once
// One Monte Carlo run of the error-state filter over the synthetic control-test
// flight, with the simulator's flight-controller IMU and honest 10 Hz
// odometry: the estimation errors next to the covariance the filter claims.
#include <cstdint>
#include <vector>

#include "eskf.hpp"
#include "kestrel/sim/imu.hpp"
#include "synthetic_flight.hpp"

namespace kestrel::eskf::testing {

/// The sensors of a flight controller at the level: 2 deg attitude
/// error (correlated over 0.5 s, reported as its accuracy), accelerometer
/// bias 0.1 m/s^2 and gyro bias 0.005 rad/s per axis at power-on.
sim::ImuConfig flight_controller_imu(double attitude_noise = 0.035);

/// The filter tuned to exactly that sensor model (what a consistency check needs).
EskfConfig matched_config(const sim::ImuConfig& imu);

struct RunSample {
  double t = 0.0;
  double nees = 0.0;         ///< of position, velocity and attitude (9 degrees of freedom)
  double tilt_error = 0.0;   ///< rad, between the estimated and the true gravity direction
  Vec3 velocity_error = Vec3::Zero();
};

struct Run {
  std::vector<RunSample> samples;  ///< one per IMU sample once the filter runs
  double odometry_nis_sum = 0.0;
  long odometry_updates = 0;
  Vec3 accel_bias_error = Vec3::Zero();  ///< at the end
};

/// Flies the control-test flight once (seed: all sensor noise). `bare_imu`:
/// the samples carry no fused attitude.
Run fly(const EskfConfig& config, const sim::ImuConfig& imu, uint64_t seed, bool bare_imu = false);

}  // namespace kestrel::eskf::testing
