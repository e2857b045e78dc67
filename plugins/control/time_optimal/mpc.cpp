#include "mpc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kestrel::time_optimal {

void MpcConfig::validate() const {
  horizontal.validate("horizontal limits");
  vertical.validate("vertical limits");
  yaw.validate();
  if (!(control_period > 0.0) || !std::isfinite(control_period))
    throw std::invalid_argument("control_period must be finite and > 0, got " + std::to_string(control_period));
  if (!(attitude_lag >= 0.0) || !std::isfinite(attitude_lag) || !(climb_lag >= 0.0) || !std::isfinite(climb_lag))
    throw std::invalid_argument("attitude_lag and climb_lag must be finite and >= 0");
  if (!(latency >= 0.0) || !(latency <= kMaxLatencyPeriods * control_period))
    throw std::invalid_argument("latency must be in [0, " + std::to_string(kMaxLatencyPeriods) +
                                " control periods], got " + std::to_string(latency));
  if (!(smoothing >= 0.0) || !std::isfinite(smoothing))
    throw std::invalid_argument("smoothing must be finite and >= 0, got " + std::to_string(smoothing));
  if (!(hold_tolerance >= 0.0) || !std::isfinite(hold_tolerance))
    throw std::invalid_argument("hold_tolerance must be finite and >= 0, got " + std::to_string(hold_tolerance));
  if (!(gravity > 0.0) || !std::isfinite(gravity))
    throw std::invalid_argument("gravity must be finite and > 0, got " + std::to_string(gravity));
}

TimeOptimalMpc::TimeOptimalMpc(const MpcConfig& config) : config_(config) { config_.validate(); }

void TimeOptimalMpc::reset() {
  last_accel_.setZero();
  last_yaw_rate_ = 0.0;
  sent_count_ = sent_head_ = 0;
  smoothed_.setZero();
}

void TimeOptimalMpc::remember(const Eigen::Vector3d& accel_cmd, double climb_rate) {
  sent_[sent_head_] = {accel_cmd.x(), accel_cmd.y(), climb_rate};
  sent_head_ = (sent_head_ + 1) % kMaxHistory;
  sent_count_ = std::min(sent_count_ + 1, kMaxHistory);
}

namespace {
/// dt seconds of an axis whose acceleration follows the held command u with
/// a first-order lag tau (exact: a = u + (a0 - u) e^(-t/tau), integrated twice).
void lagged_acceleration_step(AxisState& s, double u, double tau, double dt) {
  if (tau <= 0.0) {
    s = integrate({s.p, s.v, u}, 0.0, dt);
    return;
  }
  const double decay = std::exp(-dt / tau), d = s.a - u;
  s.p += s.v * dt + 0.5 * u * dt * dt + d * tau * (dt - tau * (1.0 - decay));
  s.v += u * dt + d * tau * (1.0 - decay);
  s.a = u + d * decay;
}

/// The same for an axis whose velocity follows the held climb-rate command c.
void lagged_velocity_step(AxisState& s, double c, double tau, double dt) {
  if (tau <= 0.0) {
    s.p += c * dt;
    s.v = c;
    return;
  }
  const double decay = std::exp(-dt / tau);
  s.p += c * dt + (s.v - c) * tau * (1.0 - decay);
  s.v = c + (s.v - c) * decay;
}
}  // namespace

void TimeOptimalMpc::predict(std::array<AxisState, 3>& s) const {
  const double dt = config_.control_period;
  int steps = static_cast<int>(std::lround(config_.latency / dt));
  steps = std::min(steps, sent_count_);  // after a reset only what was sent since
  for (int k = steps; k > 0; --k) {  // oldest command first
    const Sent& c = sent_[(sent_head_ - k + kMaxHistory) % kMaxHistory];
    lagged_acceleration_step(s[0], c.ax, config_.attitude_lag, dt);
    lagged_acceleration_step(s[1], c.ay, config_.attitude_lag, dt);
    lagged_velocity_step(s[2], c.climb, config_.climb_lag, dt);
  }
  // Half the lag (attitude and smoothing) is predicted too: over it the vehicle still obeys
  // the last command, whatever this step sends. The other half is led
  // (see step). Leading by the whole lag overshoots the short moves that
  // hold a waypoint; predicting the whole lag ignores that the new command
  // starts acting at once: either limit-cycles at the target (the closed-loop test).
  if (sent_count_ > 0) {
    const Sent& c = sent_[(sent_head_ - 1 + kMaxHistory) % kMaxHistory];
    const int n = static_cast<int>(std::lround(0.5 * effective_lag() / dt));
    for (int k = 0; k < n; ++k) {
      lagged_acceleration_step(s[0], c.ax, config_.attitude_lag, dt);
      lagged_acceleration_step(s[1], c.ay, config_.attitude_lag, dt);
    }
  }
}

MpcOutput TimeOptimalMpc::hover() {
  ++hover_count_;
  reset();
  MpcOutput out;
  out.hover = true;
  return out;
}

MpcOutput TimeOptimalMpc::step(const MpcInput& in) {
  if (!in.position.allFinite() || !in.velocity.allFinite() || !in.acceleration.allFinite() ||
      !std::isfinite(in.yaw) || !in.goal.allFinite() || !std::isfinite(in.goal_yaw))
    return hover();
  const double dt = config_.control_period;
  Eigen::Vector3d a0 = config_.acceleration_from_command ? last_accel_ : in.acceleration;
  // The vertical axis is flown as a climb rate: its acceleration is the
  // controller's own state (the low-level loop hides the real one), so the
  // trajectory continues from the acceleration it planned one period ago.
  a0.z() = last_accel_.z();
  const std::array<AxisLimits, 3> lim{config_.horizontal, config_.horizontal, config_.vertical};
  std::array<AxisState, 3> start;
  std::array<double, 3> target;
  for (int i = 0; i < 3; ++i) {
    start[i] = {in.position[i], in.velocity[i], a0[i]};
    target[i] = in.goal[i];
  }
  predict(start);
  MpcOutput out;
  Eigen::Vector3d planned_accel;
  try {
    SynchronisedSolution sol;
    if (config_.synchronise) {
      sol = solve_synchronised(start, target, lim);
    } else {
      for (int i = 0; i < 3; ++i) sol.axes[i] = solve_time_optimal(start[i], target[i], lim[i]);
    }
    if (!sol.ok()) {
      ++check_failures_;
      return hover();
    }
    // The state one period ahead is what the vehicle should have when the
    // next command arrives: flying its acceleration (and climb rate) makes
    // the commands as smooth as the trajectory, and a profile shorter than
    // one period ends at rest, so nothing chatters at the waypoint.
    Eigen::Vector3d v_next;
    for (int i = 0; i < 3; ++i) {
      const JerkProfile& prof = sol.axes[i].profile;
      // A first-order lag delays the command by about its time constant:
      // half of it was predicted (predict()), and the command is the
      // trajectory the other half further on, a phase lead that keeps the
      // commands as smooth as the trajectory (an exact lag inverse,
      // u = a + tau j, would step with every jerk switch and chatter at the
      // target). The climb lead is capped at a quarter of the trajectory,
      // where a short symmetric move peaks: further on it would see the
      // move's braking half and stall short of the waypoint.
      const double T = prof.duration();
      const double lead = i < 2 ? 0.5 * effective_lag() : std::min(config_.climb_lag, 0.25 * T);
      out.accel_cmd[i] = prof.at(dt + (i < 2 ? lead : 0.0)).a;
      v_next[i] = prof.at(dt + (i < 2 ? 0.0 : lead)).v;
      planned_accel[i] = prof.at(dt).a;
      out.duration = std::max(out.duration, prof.duration());
    }
    for (int i = 0; i < 3; ++i) {
      const double tol = config_.hold_tolerance;
      if (std::abs(target[i] - start[i].p) < tol && std::abs(start[i].v) < tol) {
        out.accel_cmd[i] = 0.0;
        v_next[i] = 0.0;
        planned_accel[i] = 0.0;
      }
    }
    if (config_.smoothing > 0.0 && sent_count_ > 0) {
      const double k = 1.0 - std::exp(-dt / config_.smoothing);
      out.accel_cmd.head<2>() = smoothed_ + k * (out.accel_cmd.head<2>() - smoothed_);
    }
    smoothed_ = out.accel_cmd.head<2>();
    out.unsynchronised = sol.unsynchronised;
    unsynchronised_count_ += sol.unsynchronised;
    const double g = config_.gravity;
    const double c = std::cos(in.yaw), s = std::sin(in.yaw);
    const double a_forward = c * out.accel_cmd.x() + s * out.accel_cmd.y();
    const double a_left = -s * out.accel_cmd.x() + c * out.accel_cmd.y();
    out.pitch = std::atan2(a_forward, g);
    out.roll = std::atan2(config_.roll_positive_left ? a_left : -a_left, g);
    out.climb_rate = v_next.z();
    out.yaw_rate = yaw_rate_after(in.yaw, last_yaw_rate_, in.goal_yaw, config_.yaw, dt);
  } catch (const std::exception&) {
    return hover();  // only reachable through a bug: the inputs were checked above
  }
  last_accel_ = planned_accel;
  last_yaw_rate_ = out.yaw_rate;
  remember(out.accel_cmd, out.climb_rate);
  return out;
}

}  // namespace kestrel::time_optimal
