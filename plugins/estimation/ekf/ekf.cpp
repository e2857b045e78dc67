#include "ekf.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "input_checks.hpp"

using kestrel::estimation::check_imu;
using kestrel::estimation::check_odometry;

namespace kestrel::ekf {
namespace {


void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("ekf: ") + what);
}

bool nonneg(double x) { return std::isfinite(x) && x >= 0.0; }
bool positive(double x) { return std::isfinite(x) && x > 0.0; }

/// The attitude dt later, turning at the body rate w (short extrapolation only).
Quat propagate(const Quat& q, const Vec3& w, double dt) {
  dt = std::clamp(dt, 0.0, 0.1);
  const double angle = w.norm() * dt;
  if (angle < 1e-12) return q;
  return (q * Quat(Eigen::AngleAxisd(angle, w.normalized()))).normalized();
}


/// Kalman update of (x, P) with innovation y = z - H x, in Joseph form so
/// that P stays symmetric positive definite over long flights.
template <int M>
bool kalman_update(StateVec& x, StateCov& P, const Eigen::Matrix<double, M, 1>& y,
                   const Eigen::Matrix<double, M, kStateDim>& H, const Eigen::Matrix<double, M, M>& R) {
  const Eigen::Matrix<double, M, M> S = H * P * H.transpose() + R;
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  const Eigen::Matrix<double, kStateDim, M> K = ldlt.solve(H * P).transpose();
  x += K * y;
  const StateCov I_KH = StateCov::Identity() - K * H;
  P = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose());
  return true;
}

}  // namespace

void EkfConfig::validate() const {
  require(positive(jerk_noise), "jerk_noise must be > 0");
  require(nonneg(accel_bias_walk), "accel_bias_walk must be >= 0");
  require(positive(accel_noise), "accel_noise must be > 0");
  require(nonneg(tilt_noise), "tilt_noise must be >= 0");
  require(positive(odom_position_noise), "odom_position_noise must be > 0");
  require(nonneg(odom_position_floor), "odom_position_floor must be >= 0");
  require(nonneg(init_position_sigma), "init_position_sigma must be >= 0");
  require(positive(init_velocity_sigma), "init_velocity_sigma must be > 0");
  require(positive(init_accel_sigma), "init_accel_sigma must be > 0");
  require(nonneg(init_bias_sigma), "init_bias_sigma must be >= 0");
  require(positive(history_length), "history_length must be > 0 s");
  require(positive(odom_timeout), "odom_timeout must be > 0 s");
  require(positive(imu_timeout), "imu_timeout must be > 0 s");
  require(nonneg(max_future), "max_future must be >= 0 s");
  require(positive(gravity), "gravity must be > 0");
  require(std::isfinite(yaw_offset), "yaw_offset must be finite");
  require(nonneg(yaw_offset_walk), "yaw_offset_walk must be >= 0");
  require(positive(imu_yaw_noise), "imu_yaw_noise must be > 0");
}

Ekf::Ekf(const EkfConfig& config) : config_(config) {
  config_.validate();
  base_.yaw.value = wrap_angle(config_.yaw_offset);
}

InputResult Ekf::reject(const std::string& reason, bool imu) {
  ++times_.rejected;
  ++(imu ? counters_.imu_rejected : counters_.odometry_rejected);
  last_rejection_ = reason;
  return {false, reason};
}

std::string Ekf::check_time(double t, double now) const {
  return estimation::check_stamp(t, newest_t_, now, config_.history_length, config_.max_future);
}

InputResult Ekf::add_imu(const ImuSample& imu, double now) {
  std::string why = check_imu(imu, /*needs_orientation=*/true);
  if (why.empty()) why = check_time(imu.t, now);
  if (!why.empty()) return reject(why, true);
  Entry e;
  e.t = imu.t;
  e.is_imu = true;
  e.imu = imu;
  e.imu.orientation.normalize();
  insert(std::move(e));
  times_.last_imu_t = std::max(times_.last_imu_t, imu.t);
  ++counters_.imu_accepted;
  return {};
}

InputResult Ekf::add_odometry(const OdometryEstimate& odom, double now) {
  std::string why = check_odometry(odom);
  if (why.empty()) why = check_time(odom.t, now);
  if (!why.empty()) return reject(why, false);
  Entry e;
  e.t = odom.t;
  e.is_imu = false;
  e.odom.position = odom.pose.position;
  e.odom.orientation = odom.pose.orientation.normalized();
  e.odom.position_cov = config_.use_odometry_covariance
                            ? estimation::covariance_floor(Mat3(odom.covariance.topLeftCorner<3, 3>()), config_.odom_position_floor)
                            : Mat3(Mat3::Identity() * config_.odom_position_noise * config_.odom_position_noise);
  e.odom.yaw_var = odom.covariance(5, 5);
  insert(std::move(e));
  times_.last_odometry_t = std::max(times_.last_odometry_t, odom.t);
  times_.have_odometry = true;
  ++counters_.odometry_accepted;
  return {};
}

void Ekf::insert(Entry e) {
  const auto it = std::upper_bound(history_.begin(), history_.end(), e.t,
                                   [](double t, const Entry& x) { return t < x.t; });
  const size_t k = static_cast<size_t>(it - history_.begin());
  if (k < history_.size()) {
    ++counters_.late_inputs;
    counters_.reapplied += static_cast<long>(history_.size() - k);
  }
  history_.insert(it, std::move(e));
  newest_t_ = std::max(newest_t_, history_.back().t);

  // Restore the filter just before the new entry, then re-apply everything from it on.
  Filter f = k == 0 ? base_ : history_[k - 1].after;
  const ImuSample* last_imu = have_base_imu_ ? &base_imu_ : nullptr;
  for (size_t i = k; i-- > 0;) {
    if (history_[i].is_imu) {
      last_imu = &history_[i].imu;
      break;
    }
  }
  for (size_t i = k; i < history_.size(); ++i) {
    apply(history_[i], f, last_imu);
    history_[i].after = f;
    if (history_[i].is_imu) last_imu = &history_[i].imu;
  }
  prune();
}

void Ekf::apply(const Entry& e, Filter& f, const ImuSample* last_imu) const {
  if (e.is_imu) {
    if (!f.initialized) return;  // nothing to correct before the first position
    predict(f.x, f.P, e.t - f.t, config_.jerk_noise, config_.accel_bias_walk);
    f.t = std::max(f.t, e.t);
    update_acceleration(f, e.imu);
    return;
  }
  // The yaw offset first: the accelerations after this odometry use it.
  if (config_.yaw_offset_mode == YawOffsetMode::Estimate && last_imu != nullptr) {
    const Quat q_imu = propagate(last_imu->orientation, last_imu->angular_velocity, e.t - last_imu->t);
    const double measured = wrap_angle(yaw_of(e.odom.orientation) - yaw_of(q_imu));
    const double r = std::max(e.odom.yaw_var, 0.0) + config_.imu_yaw_noise * config_.imu_yaw_noise;
    f.yaw.update(measured, r, e.t, config_.yaw_offset_walk);
  }
  if (!f.initialized) {
    initialize(f, e.odom);
    f.t = e.t;
    return;
  }
  predict(f.x, f.P, e.t - f.t, config_.jerk_noise, config_.accel_bias_walk);
  f.t = std::max(f.t, e.t);
  update_position(f, e.odom);
}

void Ekf::initialize(Filter& f, const Odometry& o) const {
  f.initialized = true;
  f.x.setZero();
  f.x.segment<3>(kPos) = o.position;
  f.P.setZero();
  f.P.block<3, 3>(kPos, kPos) = o.position_cov + Mat3::Identity() * std::pow(config_.init_position_sigma, 2);
  f.P.block<3, 3>(kVel, kVel) = Mat3::Identity() * std::pow(config_.init_velocity_sigma, 2);
  f.P.block<3, 3>(kAcc, kAcc) = Mat3::Identity() * std::pow(config_.init_accel_sigma, 2);
  f.P.block<3, 3>(kBias, kBias) = Mat3::Identity() * std::pow(config_.init_bias_sigma, 2);
}

void Ekf::update_acceleration(Filter& f, const ImuSample& imu) const {
  // Specific force f = R^T (a + g) + b  =>  R f - g = a + R b (+ noise).
  const Mat3 R = (f.yaw.rotation() * imu.orientation).toRotationMatrix();
  const Eigen::Vector3d z = R * imu.specific_force - Vec3(0.0, 0.0, config_.gravity);
  Eigen::Matrix<double, 3, kStateDim> H = Eigen::Matrix<double, 3, kStateDim>::Zero();
  H.block<3, 3>(0, kAcc) = Mat3::Identity();
  H.block<3, 3>(0, kBias) = R;
  // A tilt error of the attitude leaks gravity into the horizontal axes.
  const double leak = config_.gravity * config_.tilt_noise;
  Mat3 Rn = Mat3::Identity() * config_.accel_noise * config_.accel_noise;
  Rn(0, 0) += leak * leak;
  Rn(1, 1) += leak * leak;
  const Eigen::Vector3d y = z - H * f.x;
  kalman_update<3>(f.x, f.P, y, H, Rn);
}

void Ekf::update_position(Filter& f, const Odometry& o) const {
  Eigen::Matrix<double, 3, kStateDim> H = Eigen::Matrix<double, 3, kStateDim>::Zero();
  H.block<3, 3>(0, kPos) = Mat3::Identity();
  const Eigen::Vector3d y = o.position - f.x.segment<3>(kPos);
  kalman_update<3>(f.x, f.P, y, H, o.position_cov);
}

void Ekf::prune() {
  const double cutoff = newest_t_ - config_.history_length;
  while (!history_.empty() && history_.front().t < cutoff) {
    base_ = history_.front().after;
    if (history_.front().is_imu) {
      base_imu_ = history_.front().imu;
      have_base_imu_ = true;
    }
    history_.pop_front();
  }
}

const ImuSample* Ekf::imu_at_or_before(double t) const {
  auto it = std::upper_bound(history_.begin(), history_.end(), t, [](double s, const Entry& x) { return s < x.t; });
  while (it != history_.begin()) {
    --it;
    if (it->is_imu) return &it->imu;
  }
  return have_base_imu_ && base_imu_.t <= t ? &base_imu_ : nullptr;
}

VehicleState Ekf::state(double t) const {
  VehicleState s;
  s.t = t;
  if (!std::isfinite(t)) return s;
  const auto it = std::upper_bound(history_.begin(), history_.end(), t,
                                   [](double q, const Entry& x) { return q < x.t; });
  const Filter& f = it == history_.begin() ? base_ : std::prev(it)->after;
  if (!f.initialized || f.t > t) return s;
  const StateVec x = predict_mean(f.x, t - f.t);
  s.position = x.segment<3>(kPos);
  s.velocity = x.segment<3>(kVel);
  s.acceleration = x.segment<3>(kAcc);
  // The paper fuses only the IMU's attitude: it is the output orientation, in the map frame.
  const ImuSample* imu = imu_at_or_before(t);
  if (imu == nullptr) return s;
  s.orientation = (f.yaw.rotation() * propagate(imu->orientation, imu->angular_velocity, t - imu->t)).normalized();
  s.valid = x.allFinite() && all_finite(s.orientation);
  return s;
}

Vec3 Ekf::position_sigma() const { return newest().P.diagonal().segment<3>(kPos).cwiseSqrt(); }
Vec3 Ekf::velocity_sigma() const { return newest().P.diagonal().segment<3>(kVel).cwiseSqrt(); }
Vec3 Ekf::accel_bias() const { return newest().x.segment<3>(kBias); }
const YawOffset& Ekf::yaw_offset() const { return newest().yaw; }

EkfHealth Ekf::health(double now) const {
  return estimation::gap_health(times_, std::isfinite(now) ? now : newest_t_, config_.odom_timeout,
                                config_.imu_timeout);
}

}  // namespace kestrel::ekf
