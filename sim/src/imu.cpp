#include "kestrel/sim/imu.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "kestrel/sim/dynamics.hpp"

namespace kestrel::sim {
namespace {

Vec3 gaussian3(Rng& rng, double sigma) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double x = n(rng), y = n(rng), z = n(rng);  // fixed draw order
  return sigma * Vec3(x, y, z);
}

}  // namespace

void ImuConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("IMU config: " + what); };
  if (!(rate_hz >= 1 && rate_hz <= 2000)) fail("rate_hz must be in [1, 2000]");
  if (!(accel_noise_density >= 0) || !(accel_bias_walk >= 0) || !(accel_bias_initial >= 0)) fail("accelerometer noise terms must be >= 0");
  if (!(gyro_noise_density >= 0) || !(gyro_bias_walk >= 0) || !(gyro_bias_initial >= 0)) fail("gyro noise terms must be >= 0");
  if (!(attitude_noise >= 0) || !(attitude_noise_tau > 0)) fail("attitude_noise must be >= 0 and attitude_noise_tau > 0");
  if (!(yaw_drift_walk >= 0)) fail("yaw_drift_walk must be >= 0");
}

ImuModel::ImuModel(const ImuConfig& config, Rng& rng) : config_(config) {
  config_.validate();
  accel_bias_ = gaussian3(rng, config_.accel_bias_initial);
  gyro_bias_ = gaussian3(rng, config_.gyro_bias_initial);
  // Start the correlated attitude error in its stationary distribution.
  attitude_error_ = gaussian3(rng, config_.attitude_noise);
}

ImuSample ImuModel::measure(const TruthState& truth, Rng& rng) {
  if (last_t_ >= 0 && truth.t < last_t_) throw std::invalid_argument("ImuModel::measure: samples out of time order");
  const double dt = last_t_ < 0 ? 1.0 / config_.rate_hz : std::max(truth.t - last_t_, 1e-9);
  last_t_ = truth.t;
  const double sq = std::sqrt(dt);
  accel_bias_ += gaussian3(rng, config_.accel_bias_walk * sq);
  gyro_bias_ += gaussian3(rng, config_.gyro_bias_walk * sq);
  const double phi = std::exp(-dt / config_.attitude_noise_tau);
  attitude_error_ = phi * attitude_error_ + gaussian3(rng, config_.attitude_noise * std::sqrt(1.0 - phi * phi));
  yaw_drift_ += std::normal_distribution<double>(0.0, config_.yaw_drift_walk * sq)(rng);

  const Quat q = truth.pose.orientation.normalized();
  ImuSample s;
  s.t = truth.t;
  // Specific force: what the accelerometer feels, +g up at rest.
  const Vec3 f = q.conjugate() * (truth.acceleration + Vec3(0, 0, kGravity));
  // White noise of density D sampled at 1/dt has sigma D / sqrt(dt).
  s.specific_force = f + accel_bias_ + gaussian3(rng, config_.accel_noise_density / sq);
  s.angular_velocity = truth.angular_velocity + gyro_bias_ + gaussian3(rng, config_.gyro_noise_density / sq);
  const double ang = attitude_error_.norm();
  const Quat err = ang > 0 ? Quat(Eigen::AngleAxisd(ang, attitude_error_ / ang)) : Quat::Identity();
  s.orientation = (Quat(Eigen::AngleAxisd(yaw_drift_, Vec3::UnitZ())) * q * err).normalized();
  s.orientation_std = config_.attitude_noise;  // what a flight controller reports of its own estimate
  return s;
}

}  // namespace kestrel::sim
