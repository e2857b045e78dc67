#pragma once
// Does the estimate follow the commands? (issue 23, item 7)
//
// A multirotor accelerates horizontally by tilting: g tan(pitch) forward,
// g tan(roll) to the left. Integrated over a few seconds, what the controller
// commanded must show in the estimated velocity, up to drag, wind and the
// attitude's lag. When it does not, the estimate has come loose from the
// vehicle: a LiDAR odometry held still by a tunnel's featureless walls
// while the vehicle flies on, a frozen estimator. Nothing else in the loop
// sees it: the estimate is valid, fresh and self-consistent. Estimators on
// autopilots check the same thing as innovation tests of their IMU against
// their aiding sensors; this one needs no access to the estimator's insides.
#include <deque>

#include "kestrel/types.hpp"

namespace kestrel {

class CommandResponseMonitor {
 public:
  /// window: s over which the commanded and estimated velocity changes are
  /// compared; 0 disables the monitor.
  explicit CommandResponseMonitor(double window) : window_(window) {}

  /// One control step at t: the command sent and the estimate it was made
  /// from. Off the ground only (`airborne`); landing resets the window.
  void add(double t, const AttitudeCommand& cmd, const VehicleState& estimate, bool airborne);
  /// |integral of the commanded horizontal acceleration - change of the
  /// estimated horizontal velocity| over the last window, m/s; 0 until a
  /// whole window is in.
  double discrepancy() const { return discrepancy_; }
  /// The signed difference behind discrepancy(), map frame (x, y): how much
  /// faster the vehicle moves than estimated, if it followed the commands.
  const Eigen::Vector2d& velocity_error() const { return error_; }
  double window() const { return window_; }

 private:
  struct Sample {
    double t;
    Eigen::Vector2d integral;  ///< of the commanded acceleration since the window began
    Eigen::Vector2d velocity;  ///< estimated
  };
  double window_;
  std::deque<Sample> samples_;
  Eigen::Vector2d integral_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d last_accel_ = Eigen::Vector2d::Zero();  ///< commanded at the newest sample
  double discrepancy_ = 0.0;
  Eigen::Vector2d error_ = Eigen::Vector2d::Zero();
};

}  // namespace kestrel
