#include "error_state.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace kestrel::eskf {

Quat exp_rotation(const Vec3& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Quat(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  return Quat(Eigen::AngleAxisd(angle, w / angle));
}

Vec3 log_rotation(const Quat& q_in) {
  Quat q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the short way round
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  return 2.0 * std::atan2(s, q.w()) / s * q.vec();
}

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Vec3 acceleration(const NominalState& x, const ImuInput& u, double gravity) {
  return x.q * (u.specific_force - x.accel_bias) - Vec3(0.0, 0.0, gravity);
}

NominalState propagate_mean(const NominalState& x, const ImuInput& u, double dt, double gravity) {
  if (!(dt > 0.0)) return x;
  NominalState y = x;
  const Vec3 a = acceleration(x, u, gravity);
  y.p = x.p + x.v * dt + 0.5 * a * dt * dt;
  y.v = x.v + a * dt;
  y.q = (x.q * exp_rotation((u.angular_velocity - x.gyro_bias) * dt)).normalized();
  return y;
}

void propagate(NominalState& x, ErrorCov& P, const ImuInput& u, double dt, double gravity, const ProcessNoise& q) {
  if (!(dt > 0.0)) return;
  const Mat3 R = x.q.toRotationMatrix();
  const Vec3 f = u.specific_force - x.accel_bias;
  const Vec3 w = u.angular_velocity - x.gyro_bias;

  // Error-state transition (Sola eq. 269, local attitude error), first order in dt.
  ErrorCov F = ErrorCov::Identity();
  F.block<3, 3>(kPos, kVel) = Mat3::Identity() * dt;
  F.block<3, 3>(kVel, kAtt) = -R * skew(f) * dt;
  F.block<3, 3>(kVel, kAccBias) = -R * dt;
  F.block<3, 3>(kAtt, kAtt) = exp_rotation(w * dt).toRotationMatrix().transpose();
  F.block<3, 3>(kAtt, kGyroBias) = -Mat3::Identity() * dt;

  // Noise impulses integrated over the step (Sola eq. 271): densities squared times dt.
  ErrorVec Qd = ErrorVec::Zero();
  Qd.segment<3>(kVel).setConstant(q.accel * q.accel * dt);
  Qd.segment<3>(kAtt).setConstant(q.gyro * q.gyro * dt);
  Qd.segment<3>(kAccBias).setConstant(q.accel_bias_walk * q.accel_bias_walk * dt);
  Qd.segment<3>(kGyroBias).setConstant(q.gyro_bias_walk * q.gyro_bias_walk * dt);

  x = propagate_mean(x, u, dt, gravity);
  P = F * P * F.transpose();
  P.diagonal() += Qd;
  P = 0.5 * (P + P.transpose());  // symmetric over thousands of steps
}

void inject(NominalState& x, ErrorCov& P, const ErrorVec& dx) {
  const Vec3 dtheta = dx.segment<3>(kAtt);
  x.p += dx.segment<3>(kPos);
  x.v += dx.segment<3>(kVel);
  x.q = (x.q * exp_rotation(dtheta)).normalized();
  x.accel_bias += dx.segment<3>(kAccBias);
  x.gyro_bias += dx.segment<3>(kGyroBias);
  // The reset's Jacobian: identity except the attitude block, I - [dtheta/2]x.
  ErrorCov G = ErrorCov::Identity();
  G.block<3, 3>(kAtt, kAtt) -= skew(0.5 * dtheta);
  P = G * P * G.transpose();
  P = 0.5 * (P + P.transpose());
}

}  // namespace kestrel::eskf
