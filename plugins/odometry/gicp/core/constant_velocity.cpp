#include "constant_velocity.hpp"

#include <limits>

namespace kestrel::gicp {

namespace {
Mat3 so3_exp(const Vec3& w) {
  const double a = w.norm();
  return a > 1e-12 ? Mat3(Eigen::AngleAxisd(a, w / a)) : Mat3::Identity();
}
}  // namespace

ConstantVelocity ConstantVelocity::still(double t, const Iso3& T) {
  ConstantVelocity m;
  m.t_ref_ = t;
  m.T_ref_ = T;
  return m;
}

ConstantVelocity ConstantVelocity::through(double t0, const Iso3& T0, double t1, const Iso3& T1) {
  ConstantVelocity m = still(t1, T1);
  const double dt = t1 - t0;
  if (!(dt > 0)) return m;
  const Eigen::AngleAxisd turn(T0.rotation().transpose() * T1.rotation());
  m.w_ = turn.angle() * turn.axis() / dt;
  m.v_ = (T1.translation() - T0.translation()) / dt;
  return m;
}

Iso3 ConstantVelocity::at(double t) const {
  const double s = t - t_ref_;
  Iso3 T = Iso3::Identity();
  T.linear() = T_ref_.rotation() * so3_exp(w_ * s);
  T.translation() = T_ref_.translation() + v_ * s;
  return T;
}

std::vector<Vec3f> ConstantVelocity::deskew(const Scan& scan, double t_end) const {
  const Iso3 end_inv = at(t_end).inverse();
  std::vector<Vec3f> out(scan.points.size());
  // A spinning LiDAR fires a column of points at once: one pose per distinct time.
  float last_time = std::numeric_limits<float>::quiet_NaN();
  Eigen::Isometry3f T_end_t = Eigen::Isometry3f::Identity();
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    if (!(p.time == last_time)) {
      T_end_t = (end_inv * at(scan.stamp + p.time)).cast<float>();
      last_time = p.time;
    }
    out[i] = T_end_t * Vec3f(p.x, p.y, p.z);
  }
  return out;
}

}  // namespace kestrel::gicp
