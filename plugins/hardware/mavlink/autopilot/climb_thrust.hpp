#pragma once
// Kestrel's controller commands a climb rate (the paper's DJI takes one);
// an attitude setpoint to PX4 or ArduPilot carries a collective thrust
// (0..1). This closes the climb rate on the vertical speed the hardware
// measures and scales the result by a hover thrust that it estimates in
// flight, as PX4's own hover thrust estimator does: with the body's specific
// force f (IMU, FLU, rotated to z up), thrust T and hover thrust T_h,
// f_z = g * (T / T_h) * cos(tilt), so every airborne IMU sample measures
// T_h = g * T * cos(tilt) / f_z, low-passed over `adapt_time` seconds.
// The climb-rate loop is a PI loop: its proportional gain sets the time
// constant (1 / climb_gain) that Kestrel's controller expects of the
// low-level climb-rate loop (time_optimal's climb_lag, 0.3 s); its integral
// takes out what the hover thrust does not explain (drag, a payload's pull).
#include <algorithm>
#include <cmath>

namespace kestrel::mavlink {

struct ClimbThrustParams {
  double hover_thrust = 0.5;   ///< initial estimate, 0..1
  double climb_gain = 3.3;     ///< 1/s: vertical acceleration per m/s of climb-rate error
  double climb_integral = 1.0; ///< 1/s^2: its integral gain
  double max_integral = 2.0;   ///< m/s^2 the integral may add, either way
  double max_vertical_accel = 4.0;  ///< m/s^2, either way
  double min_thrust = 0.05, max_thrust = 0.9;
  double adapt_time = 1.0;     ///< s, time constant of the hover-thrust estimate (0: fixed)
};

class ClimbThrust {
 public:
  static constexpr double kG = 9.80665;
  explicit ClimbThrust(const ClimbThrustParams& p) : p_(p), hover_(p.hover_thrust) {}

  /// The thrust for a commanded climb rate at the measured vertical speed and
  /// tilt cosine; `dt` > 0 steps the integral (0: a look, nothing changes).
  double thrust(double climb_cmd, double vz, double cos_tilt, double dt = 0) {
    const double e = climb_cmd - vz;
    if (dt > 0) integral_ = std::clamp(integral_ + p_.climb_integral * e * dt, -p_.max_integral, p_.max_integral);
    const double a = std::clamp(p_.climb_gain * e + integral_, -p_.max_vertical_accel, p_.max_vertical_accel);
    const double c = std::max(cos_tilt, 0.5);  // beyond 60 degrees more thrust only slides the vehicle sideways
    return std::clamp(hover_ * (1.0 + a / kG) / c, p_.min_thrust, p_.max_thrust);
  }
  /// One IMU sample in flight: the vertical specific force (m/s^2, z up),
  /// the thrust applied and the tilt cosine then, over dt seconds.
  void adapt(double f_z, double thrust_applied, double cos_tilt, double dt) {
    if (p_.adapt_time <= 0 || f_z < 0.3 * kG || thrust_applied <= p_.min_thrust) return;  // free fall, idle: no measure
    const double measured = std::clamp(kG * thrust_applied * cos_tilt / f_z, 0.05, 0.95);
    const double k = std::min(1.0, dt / p_.adapt_time);
    hover_ += k * (measured - hover_);
  }
  double hover_thrust() const { return hover_; }
  /// On the ground (or handed back): the integral starts from zero next time.
  void reset() { integral_ = 0; }

 private:
  ClimbThrustParams p_;
  double hover_;
  double integral_ = 0;
};

}  // namespace kestrel::mavlink
