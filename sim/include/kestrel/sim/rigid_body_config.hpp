#pragma once
// The physical vehicle and its flight controller for the rigid-body model
// (rigid_body.hpp): a DJI Matrice 210 v2-class quadrotor in X configuration
// flown by a PX4-style cascaded attitude controller. The values are the
// vehicle's published figures where DJI gives them (take-off weight with two
// TB55 batteries 4.80 kg, 643 mm wheelbase, 17-inch propellers) and
// estimates of the same class elsewhere (inertia, rotor constants); the
// controller gains are PX4's defaults carried over to physical units. None of
// them is tuned to the MPC's first-order model: the point of this plant is
// that it is not the one the MPC assumes. Field names are the `sim` plugin's
// parameter names without their `rigid_` prefix.
#include "kestrel/types.hpp"

namespace kestrel::sim {

struct RigidBodyConfig {
  // The airframe.
  double mass = 4.8;                       ///< kg
  Vec3 inertia = Vec3(0.10, 0.12, 0.20);   ///< kg m^2, diagonal, body FLU axes
  double arm_length = 0.32;                ///< m, hub to rotor axis (half the wheelbase)
  // The rotors: thrust k_f w^2, reaction torque torque_ratio * thrust.
  double rotor_max_thrust = 23.5;          ///< N per rotor at rotor_max_speed (thrust-to-weight 2)
  double rotor_max_speed = 600.0;          ///< rad/s
  double rotor_idle_speed = 100.0;         ///< rad/s, the slowest an armed rotor turns
  double torque_ratio = 0.016;             ///< m, reaction torque per newton of thrust (k_m / k_f)
  double motor_tau = 0.04;                 ///< s, first-order lag of a rotor's speed (ESC, motor, prop inertia)
  // The flight controller.
  double fc_rate = 400.0;                  ///< Hz, control loop rate (the physics is sub-stepped to at least this)
  Vec3 attitude_p = Vec3(6.5, 6.5, 2.8);   ///< 1/s, attitude error to body-rate setpoint (PX4 MC_*_P)
  /// 1/s, rate error to angular acceleration. PX4's default (0.15 of full
  /// torque per rad/s) is about 16 on this airframe; 25 is a tuned heavy
  /// quad's rate loop, about 4 Hz. The MPC's margin depends on it: see
  /// docs/simulator.md, "Rigid-body dynamics".
  Vec3 rate_p = Vec3(25.0, 25.0, 12.0);
  Vec3 rate_i = Vec3(33.0, 33.0, 6.0);     ///< 1/s^2, PX4's I/P ratios (1.33, 0.5)
  Vec3 rate_d = Vec3(0.3, 0.3, 0.0);       ///< 1 (s * 1/s), on the measured angular acceleration
  Vec3 max_rate = Vec3(3.8, 3.8, 3.5);     ///< rad/s, body-rate setpoint limits (PX4: 220, 220, 200 deg/s)
  double climb_p = 4.0;                    ///< 1/s, climb-rate error to vertical acceleration (PX4 MPC_Z_VEL_P_ACC)
  double climb_i = 2.0;                    ///< 1/s^2 (PX4 MPC_Z_VEL_I_ACC)
  /// The controller's hover-thrust estimate is off by this fraction of the
  /// true one (payload, battery sag); the climb loop's integrator takes it out.
  double hover_thrust_error = 0.05;
  /// Throws std::invalid_argument naming the parameter (rigid_...).
  void validate() const;

  /// N s^2 / rad^2: rotor thrust per squared speed.
  double k_f() const { return rotor_max_thrust / (rotor_max_speed * rotor_max_speed); }
};

}  // namespace kestrel::sim
