#pragma once
// The landing when the estimate has come loose (Fault::EstimateUnresponsive).
// A controller holding position on such an estimate flies the vehicle
// anywhere: in the smoke-filled hall it accelerated to 3.5 m/s while the
// stuck estimate said it stood. Instead the vehicle's true velocity is taken
// as the estimate's plus what the commands say it missed
// (CommandResponseMonitor::velocity_error), braked to rest open loop by
// tilting against it, then held level while it descends at land_speed.
#include "kestrel/types.hpp"

namespace kestrel {

class BlindDescent {
 public:
  /// `velocity`: the best guess of the true horizontal velocity, map frame;
  /// `yaw`: the heading the commands are given in (held: no yaw rate).
  BlindDescent(const Eigen::Vector2d& velocity, double yaw) : v_(velocity), yaw_(yaw) {}
  /// The command for the step from t on, at most `dt` long.
  AttitudeCommand step(double t, double dt, double land_speed);
  const Eigen::Vector2d& velocity() const { return v_; }

 private:
  Eigen::Vector2d v_;
  double yaw_;
};

}  // namespace kestrel
