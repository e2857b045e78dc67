#include "kestrel/imu_response.hpp"

#include <cmath>

namespace kestrel {
namespace {

Quat exp_rotation(const Vec3& phi) {
  const double a = phi.norm();
  if (a < 1e-12) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(a, phi / a));
}

}  // namespace

void ImuResponseMonitor::reset() {
  estimates_.clear();
  imu_.clear();
  discrepancy_ = margin_ = 0.0;
  error_.setZero();
  complete_ = false;
  pending_.reset();
  drift_.reset();
}

void ImuResponseMonitor::imu(const ImuSample& s) {
  if (!(window_ > 0) || !std::isfinite(s.t)) return;
  if (!imu_.empty() && s.t <= imu_.back().t) return;  // out of order or repeated: adds nothing
  imu_.push_back({s.t, s.specific_force, s.angular_velocity});
  while (imu_.size() > 1 && imu_[1].t < s.t - window_ - 1.0) imu_.pop_front();  // without estimates (tests)
}

void ImuResponseMonitor::estimate(double t, const VehicleState& est, bool airborne) {
  if (!(window_ > 0)) return;
  const bool usable = est.valid && est.velocity.allFinite() && est.orientation.coeffs().allFinite() &&
                      est.orientation.norm() > 0.5;
  if (!usable) return reset();
  // An estimate made without a current IMU is an extrapolation, no anchor:
  // a hardware link that failed for a second delivered its IMU afterwards,
  // stamped in order, and the estimate made meanwhile looked loose.
  discrepancy_ = margin_ = 0.0;
  error_.setZero();
  complete_ = false;
  if (imu_.empty() || imu_.back().t < t - kMaxGap) {
    estimates_.clear();
    return;
  }
  estimates_.push_back({t, est.orientation.normalized(), est.velocity.head<2>()});
  // Keep the newest estimate at or before t - window: the window's anchor.
  while (estimates_.size() > 2 && estimates_[1].t <= t - window_) estimates_.pop_front();
  const Estimate& first = estimates_.front();
  while (imu_.size() > 1 && imu_[1].t <= first.t) imu_.pop_front();  // keep the sample in force at the anchor
  if (t - first.t < window_ - 1e-9) return;
  if (imu_.front().t > first.t + kMaxGap) return;  // the samples start after the anchor (just after a reset)
  // From the anchor's attitude the gyro carries the attitude forward; each
  // sample's acceleration and rate act until the next sample (or t). Beside
  // the integral, its regressors on the biases (imu_bias_filter.hpp).
  Mat3 R = first.attitude.toRotationMatrix();
  Mat3 D = Mat3::Zero();  // attitude error (body) per unit gyro bias, since the anchor
  Vec3 dv = Vec3::Zero();
  Eigen::Matrix<double, 3, 6> H3 = Eigen::Matrix<double, 3, 6>::Zero();
  double from = first.t;
  for (size_t i = 0; i < imu_.size(); ++i) {
    const Motion& m = imu_[i];
    const double until = i + 1 < imu_.size() ? std::min(imu_[i + 1].t, t) : t;
    // A sample holds until the next, but not across a gap: what the vehicle
    // did there was not measured (a dropout, a hardware error, NaN samples
    // refused). Judging across it took a stale sample for a landing's braking.
    const double next = i + 1 < imu_.size() ? imu_[i + 1].t : t;
    if (next - m.t > kMaxGap && next > first.t) return;
    const double start = std::max(from, m.t);
    if (until <= start) continue;
    const double dt = until - start;
    Mat3 f_cross;
    f_cross << 0, -m.specific_force.z(), m.specific_force.y(), m.specific_force.z(), 0, -m.specific_force.x(),
        -m.specific_force.y(), m.specific_force.x(), 0;
    dv += R * m.specific_force * dt;
    H3.leftCols<3>() += R * dt;
    H3.rightCols<3>() -= R * f_cross * D * dt;
    const Mat3 step = exp_rotation(m.angular_velocity * dt).toRotationMatrix();
    R = R * step;
    D = step.transpose() * D + Mat3::Identity() * dt;
    from = until;
  }
  if (from < t - kMaxGap) return;  // the samples stop short of t
  const Eigen::Vector2d raw = dv.head<2>() - (est.velocity.head<2>() - first.velocity);
  const ImuBiasFilter::Regressor H = H3.topRows<2>();
  const Eigen::Vector2d error = raw - biases_.predict(H);
  const double margin = 2.0 * biases_.predict_sigma(H);
  // The slow-slip statistic sums the windows the filter is offered, before
  // it learns from this one.
  if (first.t >= last_window_end_) drift_.add(first.t, t, raw, H, airborne, biases_);
  learn(t, first.t, raw, H, error.norm());
  if (!airborne) return;
  error_ = error;
  margin_ = margin;
  discrepancy_ = error_.norm();
  complete_ = true;
}

void ImuResponseMonitor::learn(double t, double start, const Eigen::Vector2d& raw,
                               const ImuBiasFilter::Regressor& H, double error) {
  // Windows learnt from do not overlap: overlapping ones would count the same
  // seconds many times over and make the filter sure too soon.
  if (start < last_window_end_) return;
  last_window_end_ = t;
  // A window as far off as the check's limit is never learnt: while the
  // biases are uncertain the margin lets it pass unjudged. And a window is
  // learnt only once the next one agrees too: the onset of a fault (an
  // estimate that has just begun to stop) is still under the limit, and
  // learning it took a tenth of it for a bias.
  if (error >= learn_below_) {
    pending_.reset();
    return;
  }
  if (pending_) biases_.update(pending_->t, pending_->raw, pending_->H);
  pending_ = Window{t, raw, H};
}

}  // namespace kestrel
