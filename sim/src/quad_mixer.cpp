#include "kestrel/sim/quad_mixer.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::sim {

QuadMixer::QuadMixer(const RigidBodyConfig& c)
    : k_f_(c.k_f()),
      torque_ratio_(c.torque_ratio),
      f_min_(c.k_f() * c.rotor_idle_speed * c.rotor_idle_speed),
      f_max_(c.rotor_max_thrust) {
  const double d = c.arm_length / std::sqrt(2.0);
  position_ = {Vec3(d, -d, 0), Vec3(-d, d, 0), Vec3(d, d, 0), Vec3(-d, -d, 0)};
  spin_ = {1.0, 1.0, -1.0, -1.0};
  // Rows: thrust, torque about x (y * f), about y (-x * f), about z: a rotor
  // turning counter-clockwise is driven that way by its motor, so the air's
  // drag on it turns the body clockwise (-z).
  Eigen::Matrix4d effect;
  for (int i = 0; i < 4; ++i)
    effect.col(i) << 1.0, position_[i].y(), -position_[i].x(), -spin_[i] * torque_ratio_;
  allocation_ = effect.inverse();
}

Wrench QuadMixer::wrench(const RotorSpeeds& w) const {
  Wrench out;
  for (int i = 0; i < 4; ++i) {
    const double f = k_f_ * w[i] * w[i];
    out.thrust += f;
    out.torque += Vec3(position_[i].y() * f, -position_[i].x() * f, -spin_[i] * torque_ratio_ * f);
  }
  return out;
}

RotorSpeeds QuadMixer::speeds(const Wrench& want) const {
  const Eigen::Vector4d tilt = allocation_.col(1) * want.torque.x() + allocation_.col(2) * want.torque.y();
  const Eigen::Vector4d yaw = allocation_.col(3) * want.torque.z();
  const double room = f_max_ - f_min_;
  // Roll and pitch: scaled down only if their spread alone exceeds the range.
  const double spread = tilt.maxCoeff() - tilt.minCoeff();
  const Eigen::Vector4d rp = spread > room ? Eigen::Vector4d(tilt * (room / spread)) : tilt;
  // Collective: each rotor's share (the X layout splits it evenly), moved
  // just as far as the roll/pitch torque needs.
  const double share = std::clamp(0.25 * want.thrust, f_min_ - rp.minCoeff(), std::max(f_min_ - rp.minCoeff(), f_max_ - rp.maxCoeff()));
  // Yaw: the largest fraction that fits every rotor.
  double k = 1.0;
  for (int i = 0; i < 4; ++i) {
    const double base = share + rp[i];
    if (yaw[i] > 0) k = std::min(k, (f_max_ - base) / yaw[i]);
    if (yaw[i] < 0) k = std::min(k, (f_min_ - base) / yaw[i]);
  }
  k = std::max(k, 0.0);
  RotorSpeeds w;
  for (int i = 0; i < 4; ++i) {
    const double f = std::clamp(share + rp[i] + k * yaw[i], f_min_, f_max_);
    w[i] = std::sqrt(f / k_f_);
  }
  return w;
}

}  // namespace kestrel::sim
