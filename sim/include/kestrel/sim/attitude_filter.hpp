#pragma once
// A flight controller's attitude estimate (issue 23, item 3): a Mahony
// complementary filter (Mahony, Hamel, Pflimlin, "Nonlinear complementary
// filters on the special orthogonal group", IEEE TAC 2008) run on the
// simulated gyro and accelerometer. The gyro is integrated; the accelerometer
// is taken as the direction of gravity and pulls the estimate towards it
// with gain kp, and its integral (gain ki) learns the gyro bias.
//
// What that gives is the error a flight controller's fused attitude really
// has: during a sustained horizontal acceleration a the accelerometer's
// "gravity" leans by atan(a / g), and the estimate follows it with the time
// constant 1 / kp (1 m/s^2 for 2 s at kp = 0.3: about 2 degrees); vibration
// reaches it through both sensors; the yaw has no reference and drifts with
// the gyro's z bias.
#include "kestrel/types.hpp"

namespace kestrel::sim {

struct AttitudeFilterConfig {
  double kp = 0.3;   ///< 1/s: accelerometer correction gain (time constant 1/kp)
  double ki = 0.02;  ///< 1/s^2: integral gain of the gyro-bias estimate
  /// m/s^2: the correction is skipped while |specific force| differs from g by more than
  /// this (a flight controller's accelerometer gating in hard manoeuvres).
  double gate = 2.0;
  void validate() const;
};

class AttitudeFilter {
 public:
  explicit AttitudeFilter(const AttitudeFilterConfig& config = {});

  /// Starts at `initial` (a flight controller levels itself on the ground before arming).
  void reset(const Quat& initial);
  /// One step of dt seconds with the body-frame gyro (rad/s) and specific force (m/s^2).
  void update(const Vec3& gyro, const Vec3& specific_force, double dt);

  const Quat& attitude() const { return q_; }     ///< body -> its own level frame (yaw: its own reference)
  Vec3 gyro_bias() const { return -integral_; }  ///< its estimate of the gyro bias (body)

 private:
  AttitudeFilterConfig config_;
  Quat q_ = Quat::Identity();
  Vec3 integral_ = Vec3::Zero();  ///< ki times the integrated error
};

}  // namespace kestrel::sim
