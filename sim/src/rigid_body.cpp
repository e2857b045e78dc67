#include "kestrel/sim/rigid_body.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kestrel::sim {
namespace {

// Integrated state: position, velocity (map), attitude quaternion (w, x, y,
// z; body to map), body rates, the four rotor speeds.
using X = Eigen::Matrix<double, 17, 1>;

struct Plant {
  const MavConfig& limits;
  const RigidBodyConfig& body;
  const QuadMixer& mixer;
};

/// The state derivative with the rotors driven towards `command`; the
/// map-frame acceleration in *acc.
X derivative(const Plant& P, const X& x, const RotorSpeeds& command, const Vec3& wind, Vec3* acc) {
  const Quat q(x[6], x[7], x[8], x[9]);
  const Vec3 v = x.segment<3>(3), w = x.segment<3>(10);
  RotorSpeeds speed;
  for (int i = 0; i < 4; ++i) speed[i] = std::max(x[13 + i], 0.0);
  const Wrench f = P.mixer.wrench(speed);
  const Vec3 a = q.normalized() * Vec3(0, 0, f.thrust / P.body.mass) + air_drag(P.limits, v - wind) -
                 Vec3(0, 0, kGravity);
  const Vec3& J = P.body.inertia;
  X d;
  d.segment<3>(0) = v;
  d.segment<3>(3) = a;
  // q' = q (0, w) / 2, body rates on the right.
  d[6] = -0.5 * q.vec().dot(w);
  d.segment<3>(7) = 0.5 * (q.w() * w + q.vec().cross(w));
  // Euler's equations: J w' = torque - w x J w.
  d.segment<3>(10) = (f.torque - w.cross(J.cwiseProduct(w))).cwiseQuotient(J);
  for (int i = 0; i < 4; ++i) d[13 + i] = (command[i] - x[13 + i]) / P.body.motor_tau;
  if (acc) *acc = a;
  return d;
}

Quat level(double yaw) { return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())); }

double heading(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace

void RigidBodyConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("rigid-body config: " + what); };
  auto positive = [](const Vec3& v) { return v.allFinite() && v.minCoeff() > 0; };
  auto non_negative = [](const Vec3& v) { return v.allFinite() && v.minCoeff() >= 0; };
  if (!(mass > 0)) fail("rigid_mass must be > 0");
  if (!positive(inertia)) fail("rigid_inertia must be three values > 0");
  if (!(arm_length > 0)) fail("rigid_arm_length must be > 0");
  if (!(motor_tau > 0)) fail("rigid_motor_tau must be > 0");
  if (!(torque_ratio > 0)) fail("rigid_torque_ratio must be > 0");
  if (!(rotor_max_speed > 0) || !(rotor_idle_speed >= 0) || !(rotor_idle_speed < rotor_max_speed))
    fail("need 0 <= rigid_rotor_idle_speed < rigid_rotor_max_speed");
  const double weight = mass * kGravity;
  if (!(4 * rotor_max_thrust >= 1.2 * weight))
    fail("rigid_rotor_max_thrust: four rotors give " + std::to_string(4 * rotor_max_thrust) + " N, the vehicle weighs " +
         std::to_string(weight) + " N (rigid_mass); at least 20 % more is needed to fly and steer");
  if (!(4 * k_f() * rotor_idle_speed * rotor_idle_speed < 0.8 * weight))
    fail("rigid_rotor_idle_speed: idling rotors would lift most of the weight");
  if (!(fc_rate >= 50)) fail("rigid_fc_rate must be >= 50 Hz");
  if (!non_negative(attitude_p) || !non_negative(rate_p) || !non_negative(rate_i) || !non_negative(rate_d))
    fail("rigid_attitude_p, rigid_rate_p, rigid_rate_i, rigid_rate_d must be three values >= 0");
  if (!positive(max_rate)) fail("rigid_max_rate must be three values > 0");
  if (!(climb_p > 0) || !(climb_i >= 0)) fail("need rigid_climb_p > 0 and rigid_climb_i >= 0");
  if (!(hover_thrust_error > -0.5 && hover_thrust_error < 0.5)) fail("rigid_hover_thrust_error must be in (-0.5, 0.5)");
}

RigidBodyDynamics::RigidBodyDynamics(const MavConfig& limits, const RigidBodyConfig& body)
    : limits_((limits.validate(), limits)), body_((body.validate(), body)), mixer_(body_), fc_(body_) {}

void RigidBodyDynamics::reset(const Pose& ground_pose) {
  state_ = MavState{};
  attitude_ = level(heading(ground_pose.orientation.normalized()));
  body_rate_.setZero();
  rotor_speeds_.fill(body_.rotor_idle_speed);  // armed but idle, as the Simulator starts
  state_.position = ground_pose.position + Vec3(0, 0, limits_.gear_height);
  state_.on_ground = true;
  fc_.reset(heading(attitude_));
  publish();
}

void RigidBodyDynamics::step(const AttitudeCommand& cmd, double dt, const Vec3& wind, double ground_z) {
  if (!(dt > 0)) throw std::invalid_argument("RigidBodyDynamics::step: dt must be > 0");
  const LimitedCommand sp = limit_command(limits_, cmd);
  const int n = std::max(1, int(std::ceil(dt * body_.fc_rate - 1e-9)));
  for (int i = 0; i < n; ++i) {
    substep(sp, dt / n, wind);
    touch_ground(ground_z);
  }
  publish();
}

void RigidBodyDynamics::substep(const LimitedCommand& sp, double h, const Vec3& wind) {
  RotorSpeeds command;
  if (!sp.armed) {
    command.fill(0.0);  // the motors stop; the rotors spin down with their lag
    fc_.reset(heading(attitude_));
  } else if (state_.on_ground && sp.climb <= 0.0) {
    // Landed and not asked to climb: the flight controller idles the motors
    // (a land detector's spool-down) and keeps its integrators at zero.
    command.fill(body_.rotor_idle_speed);
    fc_.reset(heading(attitude_));
  } else {
    LimitedCommand s = sp;
    if (state_.on_ground) s.roll = s.pitch = s.yaw_rate = 0.0;  // take off level
    command = mixer_.speeds(fc_.update(s, attitude_, body_rate_, state_.velocity.z(), h));
  }

  const Plant P{limits_, body_, mixer_};
  X x;
  x << state_.position, state_.velocity, attitude_.w(), attitude_.vec(), body_rate_, rotor_speeds_[0], rotor_speeds_[1],
      rotor_speeds_[2], rotor_speeds_[3];
  const X k1 = derivative(P, x, command, wind, nullptr);
  const X k2 = derivative(P, x + 0.5 * h * k1, command, wind, nullptr);
  const X k3 = derivative(P, x + 0.5 * h * k2, command, wind, nullptr);
  const X k4 = derivative(P, x + h * k3, command, wind, nullptr);
  x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);

  state_.position = x.segment<3>(0);
  state_.velocity = x.segment<3>(3);
  attitude_ = Quat(x[6], x[7], x[8], x[9]).normalized();
  x.segment<4>(6) << attitude_.w(), attitude_.vec();
  body_rate_ = x.segment<3>(10);
  for (int i = 0; i < 4; ++i) rotor_speeds_[i] = std::max(x[13 + i], 0.0);
  derivative(P, x, command, wind, &state_.acceleration);
}

void RigidBodyDynamics::touch_ground(double ground_z) {
  const double floor = ground_z + limits_.gear_height;
  MavState& s = state_;
  if (s.position.z() > floor) {
    s.on_ground = false;
    return;
  }
  s.position.z() = floor;
  if (s.acceleration.z() <= 0.0) {
    // Resting on the gear: the ground holds the weight and the attitude
    // level, friction the position; the heading stays.
    s.on_ground = true;
    s.velocity.setZero();
    s.acceleration.setZero();
    attitude_ = level(heading(attitude_));
    body_rate_.setZero();
  } else {
    s.velocity.z() = std::max(s.velocity.z(), 0.0);
    s.on_ground = false;
  }
}

void RigidBodyDynamics::publish() {
  const Mat3 R = attitude_.toRotationMatrix();
  MavState& s = state_;
  s.yaw = std::atan2(R(1, 0), R(0, 0));
  s.pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  s.roll = std::atan2(R(2, 1), R(2, 2));
  s.angular_velocity = body_rate_;
  // The Euler yaw rate (ZYX) from the body rates.
  s.yaw_rate = (std::sin(s.roll) * body_rate_.y() + std::cos(s.roll) * body_rate_.z()) / std::max(std::cos(s.pitch), 1e-6);
}

}  // namespace kestrel::sim
