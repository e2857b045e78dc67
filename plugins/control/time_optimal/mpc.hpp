#pragma once
// The paper's MAV controller (3.H) as a plain class: the synchronised
// time-optimal trajectory from the estimated state to the waypoint is
// re-solved every control period and only its first step is flown (MPC).
// The acceleration the trajectory reaches after one period becomes pitch
// theta = atan2(a_forward, g) and roll phi = atan2(a_left, g) in the heading
// frame; the vertical axis becomes the climb rate it reaches after one period.
#include <array>

#include <Eigen/Core>

#include "synchronised.hpp"
#include "yaw_profile.hpp"

namespace kestrel::time_optimal {

struct MpcConfig {
  AxisLimits horizontal{-1.0, 1.0, -1.0, 1.0, -2.0, 2.0};  ///< x and y (map frame)
  AxisLimits vertical{-0.8, 1.0, -0.8, 1.0, -2.0, 2.0};    ///< z, up positive
  YawLimits yaw{0.8, 1.0};
  double control_period = 0.02;  ///< s, the MPC step (50 Hz)
  /// s, first-order time constant of the low-level attitude loop. Half of
  /// it is predicted (the last command keeps acting over it) and the
  /// command leads the trajectory by the other half, so the vehicle flies
  /// the trajectory instead of trailing it; 0 is the paper's plain first
  /// step. Without it a 0.2 s lag makes the loop unstable.
  double attitude_lag = 0.2;
  double climb_lag = 0.3;  ///< s, the same for the low-level climb-rate loop
  /// s, how old the state estimate is when its command takes effect
  /// (odometry and estimation delay). The state is first predicted forward
  /// over it with the commands already sent and the lags above (a Smith
  /// predictor), so the trajectory starts where the vehicle really is: a
  /// time-optimal feedback fed a stale state overshoots and limit-cycles.
  double latency = 0.0;
  /// s, time constant of a first-order smoothing of the horizontal command.
  /// The time-optimal feedback's gain is unbounded at the target, so the
  /// estimate's noise (a few cm/s) becomes a tilt that jumps by a degree
  /// from one period to the next: chatter. The predictor sees the smoothed
  /// commands (they are the ones sent), so the loop accounts for the delay.
  double smoothing = 0.0;
  static constexpr int kMaxLatencyPeriods = 60;  ///< the command history kept (1.2 s at 50 Hz)
  double gravity = 9.81;         ///< m/s^2
  /// Start every solve from the horizontal acceleration the previous solve
  /// planned instead of the estimate (robust to a noisy acceleration
  /// estimate). The vertical axis always continues from its own plan: it is
  /// commanded as a climb rate, so its acceleration is the controller's state.
  bool acceleration_from_command = false;
  /// m (and m/s for the velocity): an axis whose predicted state is this
  /// close to its waypoint and this slow is held (zero acceleration, zero
  /// climb rate). The time-optimal feedback's gain grows without bound at the
  /// target, so against any unpredicted lag it limit-cycles at sub-millimetre
  /// errors; the hold band removes that chatter.
  double hold_tolerance = 0.0005;
  bool synchronise = true;  ///< false: every axis time-optimal on its own (for A/B)
  /// Positive roll accelerates to the left (+y of FLU), the project's
  /// convention; false flips it for a low-level controller with the opposite sense.
  bool roll_positive_left = true;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct MpcInput {
  Eigen::Vector3d position, velocity, acceleration;  ///< map frame (ENU)
  double yaw = 0.0;                                  ///< rad
  Eigen::Vector3d goal;                              ///< waypoint position, map frame
  double goal_yaw = 0.0;
};

struct MpcOutput {
  double roll = 0.0, pitch = 0.0, climb_rate = 0.0, yaw_rate = 0.0;
  Eigen::Vector3d accel_cmd = Eigen::Vector3d::Zero();  ///< map frame, after one period
  double duration = 0.0;                                ///< predicted time to the waypoint
  bool hover = false;                                   ///< true: input rejected, level hover commanded
  int unsynchronised = 0;
};

class TimeOptimalMpc {
 public:
  explicit TimeOptimalMpc(const MpcConfig& config);
  const MpcConfig& config() const { return config_; }

  /// One control step. Never throws: non-finite input, or a trajectory that
  /// fails its check, yields a level hover command (hover = true).
  MpcOutput step(const MpcInput& in);

  /// Forgets the commanded rates/accelerations (after a pause in control).
  void reset();

  long hover_count() const { return hover_count_; }
  long check_failures() const { return check_failures_; }
  long unsynchronised_count() const { return unsynchronised_count_; }

 private:
  MpcOutput hover();
  /// The estimate carried forward over config_.latency with the commands sent since.
  void predict(std::array<AxisState, 3>& s) const;
  void remember(const Eigen::Vector3d& accel_cmd, double climb_rate);
  /// s: how late the vehicle's acceleration follows the trajectory's, the
  /// attitude loop's lag plus the command smoothing's.
  double effective_lag() const { return config_.attitude_lag + config_.smoothing; }

  MpcConfig config_;
  /// The last commands (horizontal acceleration, climb rate), newest last:
  /// a fixed ring, no allocation in the control loop.
  static constexpr int kMaxHistory = MpcConfig::kMaxLatencyPeriods + 1;
  struct Sent {
    double ax, ay, climb;
  };
  std::array<Sent, kMaxHistory> sent_{};
  int sent_count_ = 0, sent_head_ = 0;
  Eigen::Vector3d last_accel_ = Eigen::Vector3d::Zero();
  double last_yaw_rate_ = 0.0;
  Eigen::Vector2d smoothed_ = Eigen::Vector2d::Zero();  ///< the last horizontal command sent
  long hover_count_ = 0, check_failures_ = 0, unsynchronised_count_ = 0;
};

}  // namespace kestrel::time_optimal
