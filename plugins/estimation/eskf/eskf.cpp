#include "eskf.hpp"

#include <algorithm>
#include <cmath>

#include "input_checks.hpp"
#include "measurements.hpp"

namespace kestrel::eskf {

Eskf::Eskf(const EskfConfig& config) : config_(config) {
  config_.validate();
  noise_ = {config_.accel_noise, config_.gyro_noise, config_.accel_bias_walk, config_.gyro_bias_walk};
}

InputResult Eskf::reject(const std::string& reason, bool imu) {
  ++times_.rejected;
  ++(imu ? counters_.imu_rejected : counters_.odometry_rejected);
  last_rejection_ = reason;
  return {false, reason};
}

std::string Eskf::check_time(double t, double now) const {
  return estimation::check_stamp(t, history_.newest_t(), now, config_.history_length, config_.max_future);
}

InputResult Eskf::add_imu(const ImuSample& imu, double now) {
  std::string why = estimation::check_imu(imu, /*needs_orientation=*/false);
  if (why.empty()) why = check_time(imu.t, now);
  if (!why.empty()) return reject(why, true);
  Input in;
  in.is_imu = true;
  in.imu = {imu.specific_force, imu.angular_velocity};
  in.has_attitude = imu.has_orientation && config_.use_attitude;
  in.attitude = imu.orientation.normalized();
  in.attitude_sigma = imu.orientation_std > 0.0 ? imu.orientation_std : config_.attitude_noise;
  insert(imu.t, std::move(in));
  times_.last_imu_t = std::max(times_.last_imu_t, imu.t);
  ++counters_.imu_accepted;
  return {};
}

InputResult Eskf::add_odometry(const OdometryEstimate& odom, double now) {
  std::string why = estimation::check_odometry(odom);
  if (why.empty()) why = check_time(odom.t, now);
  if (!why.empty()) return reject(why, false);
  Input in;
  in.is_imu = false;
  in.position = odom.pose.position;
  in.orientation = odom.pose.orientation.normalized();
  if (config_.use_odometry_covariance) {
    in.cov = odom.covariance;
    in.cov.topLeftCorner<3, 3>() = estimation::covariance_floor(Mat3(odom.covariance.topLeftCorner<3, 3>()), config_.odom_position_floor);
    in.cov.bottomRightCorner<3, 3>() =
        estimation::covariance_floor(Mat3(odom.covariance.bottomRightCorner<3, 3>()), config_.odom_rotation_floor);
  } else {
    in.cov.setZero();
    in.cov.diagonal() << Vec3::Constant(config_.odom_position_noise * config_.odom_position_noise),
        Vec3::Constant(config_.odom_rotation_noise * config_.odom_rotation_noise);
  }
  insert(odom.t, std::move(in));
  times_.last_odometry_t = std::max(times_.last_odometry_t, odom.t);
  times_.have_odometry = true;
  ++counters_.odometry_accepted;
  return {};
}

void Eskf::insert(double t, Input in) {
  const size_t later =
      history_.insert(t, std::move(in), [this](const Input& e, double te, Filter& f) { apply(e, te, f); });
  if (later > 0) {
    ++counters_.late_inputs;
    counters_.reapplied += static_cast<long>(later);
  }
  history_.prune(history_.newest_t() - config_.history_length, [this](const auto& entry) {
    // Final values only: an entry's innovation can change while late inputs still land before it.
    if (entry.after.odometry_nis >= 0.0) {
      ++counters_.odometry_nis.count;
      counters_.odometry_nis.sum += entry.after.odometry_nis;
    }
    if (entry.after.tilt_nis >= 0.0) {
      ++counters_.tilt_nis.count;
      counters_.tilt_nis.sum += entry.after.tilt_nis;
    }
  });
}

double Eskf::tilt_variance(const Input& in, double dt) const {
  // One sample per 2 tau carries the attitude's full information (see attitude_correlation);
  // a sample dt after the previous one carries the share dt / (2 tau).
  const double var = in.attitude_sigma * in.attitude_sigma;
  return var * std::max(1.0, 2.0 * config_.attitude_correlation / std::max(dt, 1e-4));
}

void Eskf::apply(const Input& in, double t, Filter& f) const {
  f.odometry_nis = f.tilt_nis = -1.0;
  if (in.is_imu) {
    if (f.initialized) {
      // The reading over the step: the mean of the held one and this one (trapezoidal).
      ImuInput u = in.imu;
      if (f.have_imu) {
        u.specific_force = 0.5 * (f.held.specific_force + in.imu.specific_force);
        u.angular_velocity = 0.5 * (f.held.angular_velocity + in.imu.angular_velocity);
      }
      propagate(f.x, f.P, u, t - f.t, config_.gravity, noise_);
      f.t = std::max(f.t, t);
    }
    const double dt_imu = f.have_imu ? t - f.held_t : 0.0;
    f.held = in.imu;
    f.held_t = t;
    if (f.initialized && f.have_imu && in.has_attitude)
      f.tilt_nis = update_tilt(f.x, f.P, in.attitude, std::sqrt(tilt_variance(in, dt_imu)));
    f.have_imu = true;
    return;
  }
  if (!f.initialized) {
    initialize(f, in, t);
    return;
  }
  if (f.have_imu) {
    propagate(f.x, f.P, f.held, t - f.t, config_.gravity, noise_);
  } else {
    // No IMU yet: constant velocity, the process noise of an unknown acceleration.
    ImuInput still{f.x.q.conjugate() * Vec3(0.0, 0.0, config_.gravity) + f.x.accel_bias, f.x.gyro_bias};
    propagate(f.x, f.P, still, t - f.t, config_.gravity, noise_);
  }
  f.t = std::max(f.t, t);
  f.odometry_nis = update_pose(f.x, f.P, in.position, in.orientation, in.cov);
}

void Eskf::initialize(Filter& f, const Input& odom, double t) const {
  // At the first pose, at rest: the map is gravity-aligned (the odometry levels its first sweep).
  f.initialized = true;
  f.t = t;
  f.x = NominalState{};
  f.x.p = odom.position;
  f.x.q = odom.orientation;
  f.P.setZero();
  f.P.block<3, 3>(kPos, kPos) = odom.cov.topLeftCorner<3, 3>();
  const Mat3 R = f.x.q.toRotationMatrix();
  f.P.block<3, 3>(kAtt, kAtt) = R.transpose() * odom.cov.bottomRightCorner<3, 3>() * R +
                                Mat3::Identity() * config_.init_attitude_sigma * config_.init_attitude_sigma;
  f.P.block<3, 3>(kVel, kVel) = Mat3::Identity() * config_.init_velocity_sigma * config_.init_velocity_sigma;
  f.P.block<3, 3>(kAccBias, kAccBias) =
      Mat3::Identity() * config_.init_accel_bias_sigma * config_.init_accel_bias_sigma;
  f.P.block<3, 3>(kGyroBias, kGyroBias) =
      Mat3::Identity() * config_.init_gyro_bias_sigma * config_.init_gyro_bias_sigma;
}

VehicleState Eskf::state(double t) const {
  VehicleState s;
  s.t = t;
  if (!std::isfinite(t)) return s;
  const Filter& f = history_.at_or_before(t);
  if (!f.initialized || f.t > t) return s;
  const ImuInput u = f.have_imu ? f.held
                                : ImuInput{f.x.q.conjugate() * Vec3(0.0, 0.0, config_.gravity) + f.x.accel_bias,
                                           f.x.gyro_bias};
  const NominalState x = propagate_mean(f.x, u, t - f.t, config_.gravity);
  s.position = x.p;
  s.velocity = x.v;
  s.acceleration = acceleration(x, u, config_.gravity);
  s.orientation = x.q;
  s.valid = s.position.allFinite() && s.velocity.allFinite() && s.acceleration.allFinite() &&
            all_finite(s.orientation);
  return s;
}

EskfHealth Eskf::health(double now) const {
  return estimation::gap_health(times_, std::isfinite(now) ? now : history_.newest_t(), config_.odom_timeout,
                                config_.imu_timeout);
}

}  // namespace kestrel::eskf
