#include "kestrel/sim/imu.hpp"
#include "kestrel/portable_random.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "kestrel/sim/dynamics.hpp"

namespace kestrel::sim {
namespace {

Vec3 gaussian3(Rng& rng, double sigma) {
  PortableNormal n(0.0, 1.0);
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
  if (!(vibration_accel >= 0) || !(vibration_gyro >= 0)) fail("vibration amplitudes must be >= 0");
  if (!(vibration_hz > 0)) fail("vibration_hz must be > 0");
  attitude_filter.validate();
}

ImuModel::ImuModel(const ImuConfig& config, Rng& rng) : config_(config), filter_(config.attitude_filter) {
  config_.validate();
  accel_bias_ = gaussian3(rng, config_.accel_bias_initial);
  gyro_bias_ = gaussian3(rng, config_.gyro_bias_initial);
  // Start the correlated attitude error in its stationary distribution.
  attitude_error_ = gaussian3(rng, config_.attitude_noise);
  // Drawn only when used: without vibration the random stream is what it always was.
  if (config_.vibration_accel > 0 || config_.vibration_gyro > 0)
    vibration_phase_ = portable_uniform(rng, 0.0, 2 * M_PI) * Vec3(1.0, 1.7, 2.3);
}

ImuSample ImuModel::measure(const TruthState& truth, Rng& rng) {
  if (last_t_ >= 0 && truth.t < last_t_) throw std::invalid_argument("ImuModel::measure: samples out of time order");
  const bool first = last_t_ < 0;
  const double dt = first ? 1.0 / config_.rate_hz : std::max(truth.t - last_t_, 1e-9);
  last_t_ = truth.t;
  const double sq = std::sqrt(dt);
  accel_bias_ += gaussian3(rng, config_.accel_bias_walk * sq);
  gyro_bias_ += gaussian3(rng, config_.gyro_bias_walk * sq);
  const double phi = std::exp(-dt / config_.attitude_noise_tau);
  attitude_error_ = phi * attitude_error_ + gaussian3(rng, config_.attitude_noise * std::sqrt(1.0 - phi * phi));
  yaw_drift_ += PortableNormal(0.0, config_.yaw_drift_walk * sq)(rng);

  const Quat q = truth.pose.orientation.normalized();
  ImuSample s;
  s.t = truth.t;
  // Specific force: what the accelerometer feels, +g up at rest.
  const Vec3 f = q.conjugate() * (truth.acceleration + Vec3(0, 0, kGravity));
  // White noise of density D sampled at 1/dt has sigma D / sqrt(dt).
  s.specific_force = f + accel_bias_ + gaussian3(rng, config_.accel_noise_density / sq);
  s.angular_velocity = truth.angular_velocity + gyro_bias_ + gaussian3(rng, config_.gyro_noise_density / sq);
  if (config_.vibration_accel > 0 || config_.vibration_gyro > 0) {
    // A sinusoid of RMS A has amplitude sqrt(2) A; each axis has its own phase.
    const double w = 2 * M_PI * config_.vibration_hz * truth.t;
    const Vec3 wave((vibration_phase_.array() + w).sin());
    s.specific_force += std::sqrt(2.0) * config_.vibration_accel * wave;
    s.angular_velocity += std::sqrt(2.0) * config_.vibration_gyro * wave;
  }
  if (config_.attitude_source == AttitudeSource::Filter) {
    // The flight controller levels itself on the ground before it arms, then runs its filter.
    if (first) filter_.reset(q);
    else filter_.update(s.angular_velocity, s.specific_force, dt);
    s.orientation = filter_.attitude();
  } else {
    const double ang = attitude_error_.norm();
    const Quat err = ang > 0 ? Quat(Eigen::AngleAxisd(ang, attitude_error_ / ang)) : Quat::Identity();
    s.orientation = (Quat(Eigen::AngleAxisd(yaw_drift_, Vec3::UnitZ())) * q * err).normalized();
  }
  s.orientation_std = config_.attitude_noise;  // what a flight controller reports of its own estimate
  return s;
}

}  // namespace kestrel::sim
