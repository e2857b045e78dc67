#include "kestrel/sim/flight_controller.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::sim {
namespace {

// Limits of the integrators, as a flight controller bounds them against windup.
constexpr double kRateIntegralLimit = 6.0;   // rad/s^2 (about 0.6 N m on the M210's roll axis)
constexpr double kClimbIntegralLimit = 3.0;  // m/s^2: a hover-thrust estimate 30 % off
// The yaw setpoint runs at most this far ahead of the heading (PX4 holds the
// setpoint near the vehicle so that a blocked yaw does not wind up).
constexpr double kYawLead = 0.5;             // rad
constexpr double kDerivativeCutoff = 30.0;   // Hz, the D term's low-pass (PX4 IMU_DGYRO_CUTOFF)
constexpr double kMinTiltCos = 0.5;          // the thrust's tilt compensation stops at 60 deg

}  // namespace

FlightController::FlightController(const RigidBodyConfig& c) : c_(c) {}

void FlightController::reset(double yaw) {
  yaw_sp_ = yaw;
  rate_integral_.setZero();
  climb_integral_ = 0.0;
  rate_derivative_.setZero();
  started_ = false;
}

Wrench FlightController::update(const LimitedCommand& sp, const Quat& q, const Vec3& w, double vz, double h) {
  const Mat3 R = q.toRotationMatrix();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  yaw_sp_ = yaw + std::clamp(std::remainder(yaw_sp_ + sp.yaw_rate * h - yaw, 2 * M_PI), -kYawLead, kYawLead);

  // Attitude: the setpoint as the lagged model reads the command,
  // R = Rz(yaw) Ry(pitch) Rx(roll); the error as a body-frame rotation vector.
  const Quat q_sp = Eigen::AngleAxisd(yaw_sp_, Vec3::UnitZ()) * Eigen::AngleAxisd(sp.pitch, Vec3::UnitY()) *
                    Eigen::AngleAxisd(sp.roll, Vec3::UnitX());
  Quat e = q.conjugate() * q_sp;
  if (e.w() < 0) e.coeffs() = -e.coeffs();
  const Vec3 yaw_feed_forward = R.transpose() * Vec3(0, 0, sp.yaw_rate);
  const Vec3 rate_sp = (c_.attitude_p.cwiseProduct(2.0 * e.vec()) + yaw_feed_forward)
                           .cwiseMax(-c_.max_rate)
                           .cwiseMin(c_.max_rate);

  // Rates: PID, the derivative on the measurement (no kick on setpoint steps).
  if (started_) {
    const double a = 1.0 - std::exp(-2 * M_PI * kDerivativeCutoff * h);
    rate_derivative_ += a * ((w - last_rate_) / h - rate_derivative_);
  }
  last_rate_ = w;
  started_ = true;
  const Vec3 rate_error = rate_sp - w;
  rate_integral_ = (rate_integral_ + c_.rate_i.cwiseProduct(rate_error) * h)
                       .cwiseMax(Vec3::Constant(-kRateIntegralLimit))
                       .cwiseMin(Vec3::Constant(kRateIntegralLimit));
  const Vec3 angular_accel = c_.rate_p.cwiseProduct(rate_error) + rate_integral_ - c_.rate_d.cwiseProduct(rate_derivative_);

  // Climb rate: PI about the hover thrust, as the controller believes it,
  // divided by the tilt so that the vertical part holds.
  const double climb_error = sp.climb - vz;
  climb_integral_ = std::clamp(climb_integral_ + c_.climb_i * climb_error * h, -kClimbIntegralLimit, kClimbIntegralLimit);
  const double az = c_.climb_p * climb_error + climb_integral_;
  const double hover_thrust = (1.0 + c_.hover_thrust_error) * c_.mass * kGravity;
  Wrench out;
  out.thrust = std::clamp(hover_thrust * (1.0 + az / kGravity) / std::max(R(2, 2), kMinTiltCos), 0.0,
                          4.0 * c_.rotor_max_thrust);
  out.torque = c_.inertia.cwiseProduct(angular_accel);
  return out;
}

}  // namespace kestrel::sim
