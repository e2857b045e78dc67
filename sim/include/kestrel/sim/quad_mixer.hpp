#pragma once
// The four rotors of an X quadrotor: the wrench their speeds produce, and
// the speeds a flight controller's mixer asks for to produce a wrench, with
// saturation resolved the way PX4's mixer does in spirit (roll and pitch
// first, then collective thrust, yaw last).
#include <array>

#include "kestrel/sim/rigid_body_config.hpp"

namespace kestrel::sim {

/// Collective thrust along body +z and torques about the body FLU axes.
struct Wrench {
  double thrust = 0.0;           ///< N
  Vec3 torque = Vec3::Zero();    ///< N m
};

using RotorSpeeds = std::array<double, 4>;  ///< rad/s

class QuadMixer {
 public:
  /// Rotors (PX4's quad X order): 0 front-right and 1 back-left turning
  /// counter-clockwise seen from above, 2 front-left and 3 back-right clockwise.
  explicit QuadMixer(const RigidBodyConfig& c);

  /// What the rotors at speeds `w` exert on the body.
  Wrench wrench(const RotorSpeeds& w) const;
  /// Rotor speeds for `want`, each within [idle, max]. When they cannot all
  /// fit, the roll/pitch torque is kept whole if it fits at all (else scaled
  /// down), the collective thrust moves to make room, and the yaw torque gets
  /// what is left: attitude before altitude, tilt before heading.
  RotorSpeeds speeds(const Wrench& want) const;
  /// Rotor position in the body frame (m), and +1 for counter-clockwise.
  Vec3 position(int i) const { return position_[i]; }
  double spin(int i) const { return spin_[i]; }

 private:
  double k_f_, torque_ratio_, f_min_, f_max_;
  std::array<Vec3, 4> position_;
  std::array<double, 4> spin_;
  Eigen::Matrix4d allocation_;  ///< rotor thrusts from (thrust, torque x, y, z)
};

}  // namespace kestrel::sim
