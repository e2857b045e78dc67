#include "kestrel/sim/dynamics.hpp"
#include "kestrel/portable_random.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kestrel::sim {
namespace {

// Integrated state: position, velocity, roll, pitch, yaw, yaw rate.
using X = Eigen::Matrix<double, 10, 1>;

struct Input : LimitedCommand {  // already clipped to the limits
  Vec3 wind;
};

Mat3 rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

/// Acceleration in map and the state derivative.
X derivative(const MavConfig& c, const X& x, const Input& u, Vec3* acc) {
  const Vec3 v = x.segment<3>(3);
  const double roll = x[6], pitch = x[7], yaw = x[8], yaw_rate = x[9];
  const Vec3 air = v - u.wind;
  const Vec3 drag = air_drag(c, air);
  // The flight controller's climb-rate loop: thrust for a first-order
  // approach to the commanded climb rate, compensating tilt and drag.
  const double tilt_cos = std::cos(roll) * std::cos(pitch);
  const double az_wanted = (u.climb - v.z()) / c.climb_tau;
  double thrust = (az_wanted + kGravity - drag.z()) / std::max(tilt_cos, 0.2);
  thrust = u.armed ? std::clamp(thrust, 0.0, c.max_thrust) : 0.0;
  const Vec3 a = rotation(roll, pitch, yaw) * Vec3(0, 0, thrust) + drag - Vec3(0, 0, kGravity);
  X d;
  d.segment<3>(0) = v;
  d.segment<3>(3) = a;
  d[6] = (u.roll - roll) / c.attitude_tau;
  d[7] = (u.pitch - pitch) / c.attitude_tau;
  d[8] = yaw_rate;
  d[9] = (u.yaw_rate - yaw_rate) / c.yaw_rate_tau;
  if (acc) *acc = a;
  return d;
}

}  // namespace

void MavConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("MAV config: " + what); };
  if (!(attitude_tau > 0) || !(yaw_rate_tau > 0) || !(climb_tau > 0)) fail("time constants must be > 0");
  if (!(max_tilt > 0 && max_tilt < 1.4)) fail("max_tilt must be in (0, 80 deg)");
  if (!(max_yaw_rate > 0) || !(max_climb > 0) || !(max_descent > 0)) fail("rate limits must be > 0");
  if (!(max_thrust > kGravity)) fail("max_thrust must exceed gravity (9.81 m/s^2) or the vehicle cannot fly");
  if (!(drag_linear >= 0) || !(drag_quadratic >= 0)) fail("drag coefficients must be >= 0");
  if (!(gear_height >= 0)) fail("gear_height must be >= 0");
}

void WindConfig::validate() const {
  if (!mean.allFinite()) throw std::invalid_argument("wind config: mean must be finite");
  if (!(gust_sigma >= 0) || !(gust_tau > 0)) throw std::invalid_argument("wind config: need gust_sigma >= 0 and gust_tau > 0");
}

Vec3 WindModel::step(double dt, std::mt19937_64& rng) {
  if (config_.gust_sigma > 0) {
    const double phi = std::exp(-dt / config_.gust_tau);
    const double k = config_.gust_sigma * std::sqrt(1.0 - phi * phi);
    PortableNormal n(0.0, 1.0);
    const double gx = n(rng), gy = n(rng), gz = n(rng);
    gust_ = phi * gust_ + k * Vec3(gx, gy, 0.5 * gz);
  }
  return current();
}

Quat MavState::orientation() const { return Quat(rotation(roll, pitch, yaw)); }

MavDynamics::MavDynamics(const MavConfig& config) : config_(config) { config_.validate(); }

void MavDynamics::reset(const Pose& ground_pose) {
  state_ = MavState{};
  const Mat3 R = ground_pose.orientation.normalized().toRotationMatrix();
  state_.yaw = std::atan2(R(1, 0), R(0, 0));
  state_.position = ground_pose.position + Vec3(0, 0, config_.gear_height);
  state_.on_ground = true;
}

LimitedCommand limit_command(const MavConfig& c, const AttitudeCommand& cmd) {
  const double finite_or_zero[4] = {std::isfinite(cmd.roll) ? cmd.roll : 0.0, std::isfinite(cmd.pitch) ? cmd.pitch : 0.0,
                                    std::isfinite(cmd.climb_rate) ? cmd.climb_rate : 0.0,
                                    std::isfinite(cmd.yaw_rate) ? cmd.yaw_rate : 0.0};
  LimitedCommand u;
  // The DJI controller clips commands to its limits; a tilt limit applies to
  // the combined tilt, so roll and pitch are scaled together.
  double roll = finite_or_zero[0], pitch = finite_or_zero[1];
  const double tilt = std::hypot(roll, pitch);
  if (tilt > c.max_tilt) {
    roll *= c.max_tilt / tilt;
    pitch *= c.max_tilt / tilt;
  }
  // The project's command convention (AttitudeCommand, the controllers, the
  // framework's testbed): positive roll accelerates to the left, +y of FLU.
  // About +x by the right-hand rule that is a negative roll angle.
  u.roll = -roll;
  u.pitch = pitch;
  u.climb = std::clamp(finite_or_zero[2], -c.max_descent, c.max_climb);
  u.yaw_rate = std::clamp(finite_or_zero[3], -c.max_yaw_rate, c.max_yaw_rate);
  u.armed = cmd.armed;
  return u;
}

void MavDynamics::step(const AttitudeCommand& cmd, double dt, const Vec3& wind, double ground_z) {
  if (!(dt > 0)) throw std::invalid_argument("MavDynamics::step: dt must be > 0");
  Input u{limit_command(config_, cmd), wind};

  MavState& s = state_;
  if (s.on_ground) {
    // Landed: the gear holds the attitude level until thrust lifts it off.
    u.roll = u.pitch = 0.0;
    u.yaw_rate = 0.0;
  }
  X x;
  x << s.position, s.velocity, s.roll, s.pitch, s.yaw, s.yaw_rate;
  const X k1 = derivative(config_, x, u, nullptr);
  const X k2 = derivative(config_, x + 0.5 * dt * k1, u, nullptr);
  const X k3 = derivative(config_, x + 0.5 * dt * k2, u, nullptr);
  const X k4 = derivative(config_, x + dt * k3, u, nullptr);
  x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);

  Vec3 acc;
  const X xd = derivative(config_, x, u, &acc);
  s.position = x.segment<3>(0);
  s.velocity = x.segment<3>(3);
  s.roll = x[6];
  s.pitch = x[7];
  s.yaw = std::remainder(x[8], 2 * M_PI);
  s.yaw_rate = x[9];
  s.acceleration = acc;

  const double floor = ground_z + config_.gear_height;
  if (s.position.z() <= floor) {
    s.position.z() = floor;
    if (acc.z() <= 0.0) {
      // Resting on the gear: ground reaction cancels weight, friction holds it.
      s.on_ground = true;
      s.velocity.setZero();
      s.acceleration.setZero();
      s.roll = s.pitch = 0.0;
      s.yaw_rate = 0.0;
    } else {
      s.velocity.z() = std::max(s.velocity.z(), 0.0);
      s.on_ground = false;
    }
  } else {
    s.on_ground = false;
  }
  // Body rates from the Euler-angle rates (ZYX convention).
  const double sr = std::sin(s.roll), cr = std::cos(s.roll), sp = std::sin(s.pitch), cp = std::cos(s.pitch);
  const double dr = s.on_ground ? 0.0 : xd[6], dp = s.on_ground ? 0.0 : xd[7], dy = s.on_ground ? 0.0 : xd[8];
  s.angular_velocity = Vec3(dr - sp * dy, cr * dp + sr * cp * dy, -sr * dp + cr * cp * dy);
}

}  // namespace kestrel::sim
