#pragma once
// The onboard controller of the rigid-body model, a flight controller's
// cascade as PX4 runs it: the attitude error (quaternion) to body-rate
// setpoints through a P gain, a rate PID with a clamped integrator and the
// derivative on the measured rates, and a climb-rate PI with the hover
// thrust as feed-forward for the collective thrust. It sees the true state
// (the state estimation's error is the IMU model's business).
#include "kestrel/sim/dynamics.hpp"
#include "kestrel/sim/quad_mixer.hpp"
#include "kestrel/sim/rigid_body_config.hpp"

namespace kestrel::sim {

class FlightController {
 public:
  explicit FlightController(const RigidBodyConfig& c);

  /// Forgets the integrators and takes the current heading as the yaw setpoint.
  void reset(double yaw);
  /// One control period h: the wrench for setpoint `sp` (roll about +x,
  /// pitch, climb rate, yaw rate) at attitude q, body rates w, climb rate vz.
  Wrench update(const LimitedCommand& sp, const Quat& q, const Vec3& w, double vz, double h);
  double yaw_setpoint() const { return yaw_sp_; }

 private:
  RigidBodyConfig c_;
  double yaw_sp_ = 0.0;
  Vec3 rate_integral_ = Vec3::Zero();  ///< rad/s^2, the rate loop's integral term
  double climb_integral_ = 0.0;        ///< m/s^2
  Vec3 last_rate_ = Vec3::Zero();
  Vec3 rate_derivative_ = Vec3::Zero();  ///< low-passed angular acceleration
  bool started_ = false;
};

}  // namespace kestrel::sim
