#pragma once
// A DJI Matrice 210 v2-class multirotor as its low-level controller presents
// it (paper 3.H): roll, pitch, climb rate and yaw rate in; attitude follows
// with a first-order lag under a tilt limit, thrust holds the commanded climb
// rate, acceleration comes from the tilted thrust, drag against the air and
// wind with gusts; the vehicle rests on its gear on the ground.
// Command signs (the project's convention, as the framework's testbed and the
// controllers use it): positive pitch accelerates forward (+x of the heading
// frame), positive roll accelerates to the left (+y). MavState's roll is the
// physical Euler angle about +x (right-hand rule), so it is minus the
// commanded roll once settled.
#include <random>

#include "kestrel/types.hpp"

namespace kestrel::sim {

constexpr double kGravity = 9.81;

struct MavConfig {
  double attitude_tau = 0.2;       ///< s, roll/pitch first-order lag
  double yaw_rate_tau = 0.1;       ///< s, yaw-rate lag
  double climb_tau = 0.3;          ///< s, climb-rate lag
  double max_tilt = 30.0 * M_PI / 180;   ///< rad, commanded roll/pitch are clipped
  double max_yaw_rate = 150.0 * M_PI / 180;  ///< rad/s
  double max_climb = 5.0;          ///< m/s up
  double max_descent = 3.0;        ///< m/s down
  double max_thrust = 2.0 * kGravity;  ///< m/s^2, mass-normalised
  double drag_linear = 0.05;       ///< 1/s, rotor drag on air-relative velocity
  double drag_quadratic = 0.009;   ///< 1/m, body drag on air-relative velocity
  double gear_height = 0.3;        ///< m, base_link above the ground when landed
  void validate() const;
};

struct WindConfig {
  Vec3 mean = Vec3::Zero();  ///< m/s, map frame
  double gust_sigma = 0.0;   ///< m/s, 1-sigma per horizontal axis (half that vertically)
  double gust_tau = 2.0;     ///< s, gust correlation time
  void validate() const;
};

/// Wind as a mean plus first-order Gauss-Markov gusts.
class WindModel {
 public:
  explicit WindModel(const WindConfig& config) : config_(config) {}
  /// Advances the gusts by dt and returns the wind velocity.
  Vec3 step(double dt, std::mt19937_64& rng);
  Vec3 current() const { return config_.mean + gust_; }

 private:
  WindConfig config_;
  Vec3 gust_ = Vec3::Zero();
};

struct MavState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();  ///< map frame, from the last step
  double roll = 0.0, pitch = 0.0, yaw = 0.0;  ///< rad, R = Rz(yaw) Ry(pitch) Rx(roll)
  double yaw_rate = 0.0;
  Vec3 angular_velocity = Vec3::Zero();  ///< body frame, from the Euler rates
  bool on_ground = true;

  Quat orientation() const;
};

/// The command as the low-level controller takes it: non-finite fields read
/// as zero, roll and pitch scaled together to the tilt limit, the rates
/// clamped. `roll` here is the physical angle about +x (minus the command's).
struct LimitedCommand {
  double roll = 0.0, pitch = 0.0, climb = 0.0, yaw_rate = 0.0;
  bool armed = true;
};
LimitedCommand limit_command(const MavConfig& c, const AttitudeCommand& cmd);

/// Air drag per unit mass on the air-relative velocity: rotor (linear) and body (quadratic).
inline Vec3 air_drag(const MavConfig& c, const Vec3& air) {
  return -c.drag_linear * air - c.drag_quadratic * air.norm() * air;
}

/// What the Simulator flies: the lagged model below (the vehicle as its
/// low-level controller presents it) or a rigid body with rotors and an
/// onboard attitude controller (rigid_body.hpp). Both take the same command
/// and report the same state.
class VehicleDynamics {
 public:
  virtual ~VehicleDynamics() = default;
  /// Puts the vehicle at rest on its gear at `ground_pose` (z = ground height).
  virtual void reset(const Pose& ground_pose) = 0;
  /// Integrates one step of dt under `cmd`, air moving at `wind`, the ground
  /// at height ground_z. Disarmed: no thrust.
  virtual void step(const AttitudeCommand& cmd, double dt, const Vec3& wind, double ground_z) = 0;
  virtual const MavState& state() const = 0;
};

class MavDynamics : public VehicleDynamics {
 public:
  explicit MavDynamics(const MavConfig& config);
  const MavConfig& config() const { return config_; }

  void reset(const Pose& ground_pose) override;
  /// One RK4 step of dt.
  void step(const AttitudeCommand& cmd, double dt, const Vec3& wind, double ground_z) override;
  const MavState& state() const override { return state_; }

 private:
  MavConfig config_;
  MavState state_;
};

}  // namespace kestrel::sim
