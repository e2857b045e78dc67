#pragma once
// The multirotor as a 6-DoF rigid body (issue 23): four rotors with motor
// lags and speed limits, mixed and flown by an onboard flight controller
// (flight_controller.hpp) from the same command the lagged model takes.
// Its attitude answers the command as a cascade of loops and lags does, not
// as the first-order lag the MPC assumes: the mismatched plant the MPC must
// also fly. Air drag, wind, the gear and the command limits (tilt, rates)
// are the lagged model's (MavConfig); MavConfig's lags and max_thrust are
// not used here (the rotors set the thrust).
#include "kestrel/sim/dynamics.hpp"
#include "kestrel/sim/flight_controller.hpp"
#include "kestrel/sim/quad_mixer.hpp"
#include "kestrel/sim/rigid_body_config.hpp"

namespace kestrel::sim {

class RigidBodyDynamics : public VehicleDynamics {
 public:
  RigidBodyDynamics(const MavConfig& limits, const RigidBodyConfig& body);
  const MavConfig& limits() const { return limits_; }
  const RigidBodyConfig& config() const { return body_; }

  void reset(const Pose& ground_pose) override;
  /// dt in sub-steps of at most 1/fc_rate: the controller's update, then RK4.
  void step(const AttitudeCommand& cmd, double dt, const Vec3& wind, double ground_z) override;
  const MavState& state() const override { return state_; }

  const Quat& attitude() const { return attitude_; }
  const RotorSpeeds& rotor_speeds() const { return rotor_speeds_; }
  /// The wrench of the rotors as they turn now.
  Wrench wrench() const { return mixer_.wrench(rotor_speeds_); }

 private:
  void substep(const LimitedCommand& sp, double h, const Vec3& wind);
  void touch_ground(double ground_z);
  void publish();

  MavConfig limits_;
  RigidBodyConfig body_;
  QuadMixer mixer_;
  FlightController fc_;
  MavState state_;  ///< position, velocity, acceleration kept here; angles derived
  Quat attitude_ = Quat::Identity();
  Vec3 body_rate_ = Vec3::Zero();
  RotorSpeeds rotor_speeds_{};
};

}  // namespace kestrel::sim
