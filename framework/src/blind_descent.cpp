#include "blind_descent.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {
namespace {
constexpr double kGravity = 9.81;
constexpr double kBrakeTime = 1.0;   // s: the velocity's time constant while braking
constexpr double kMaxBrake = 2.0;    // m/s^2, a tilt of 11 deg
}  // namespace

AttitudeCommand BlindDescent::step(double t, double dt, double land_speed) {
  Eigen::Vector2d a = -v_ / kBrakeTime;
  if (a.norm() > kMaxBrake) a *= kMaxBrake / a.norm();
  v_ += a * dt;  // what the tilt does to the vehicle, as far as the model knows
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  const Eigen::Vector2d a_heading(c * a.x() + s * a.y(), -s * a.x() + c * a.y());
  AttitudeCommand cmd;
  cmd.t = t;
  cmd.armed = true;
  // The project's convention (types.hpp): pitch forward, roll to the left.
  cmd.pitch = std::atan(a_heading.x() / kGravity);
  cmd.roll = std::atan(a_heading.y() / kGravity);
  cmd.yaw_rate = 0.0;
  cmd.climb_rate = -land_speed;
  return cmd;
}

}  // namespace kestrel
