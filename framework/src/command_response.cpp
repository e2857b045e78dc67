#include "kestrel/command_response.hpp"

#include <cmath>

namespace kestrel {
namespace {
constexpr double kGravity = 9.81;
}

void CommandResponseMonitor::add(double t, const AttitudeCommand& cmd, const VehicleState& est, bool airborne) {
  if (!(window_ > 0)) return;
  if (!airborne || !cmd.armed || !est.valid || !std::isfinite(cmd.roll) || !std::isfinite(cmd.pitch) ||
      !est.velocity.allFinite()) {
    samples_.clear();
    integral_.setZero();
    discrepancy_ = 0.0;
    error_.setZero();
    return;
  }
  // The project's convention (types.hpp): positive pitch accelerates along
  // the heading, positive roll to its left.
  const double yaw = est.yaw(), c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d a_heading(kGravity * std::tan(cmd.pitch), kGravity * std::tan(cmd.roll));
  const Eigen::Vector2d a_map(c * a_heading.x() - s * a_heading.y(), s * a_heading.x() + c * a_heading.y());
  // The previous command acted over the interval since it was sent.
  if (!samples_.empty()) integral_ += last_accel_ * (t - samples_.back().t);
  last_accel_ = a_map;
  samples_.push_back({t, integral_, est.velocity.head<2>()});
  while (samples_.size() > 2 && samples_[1].t <= t - window_) samples_.pop_front();
  const Sample& first = samples_.front();
  if (t - first.t < window_ - 1e-9) {
    discrepancy_ = 0.0;
    error_.setZero();
    return;
  }
  error_ = (integral_ - first.integral) - (est.velocity.head<2>() - first.velocity);
  discrepancy_ = error_.norm();
}

}  // namespace kestrel
