#pragma once
// SO(3) exponential and logarithm on Eigen quaternions, templated so that the
// same code runs on doubles and on ceres::Jet (automatic derivatives).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace kestrel::mars {

template <typename T>
using Vec3T = Eigen::Matrix<T, 3, 1>;
template <typename T>
using QuatT = Eigen::Quaternion<T>;

/// exp: rotation vector -> unit quaternion. Below 1e-8 rad the Taylor series
/// is used so that Jets never see sqrt(0) (whose derivative is infinite).
template <typename T>
QuatT<T> so3_exp(const Vec3T<T>& w) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta2 = w.squaredNorm();
  if (theta2 < T(1e-16)) {
    const Vec3T<T> half = w * T(0.5);
    return QuatT<T>(T(1.0) - theta2 * T(0.125), half.x(), half.y(), half.z());
  }
  const T theta = sqrt(theta2);
  const T k = sin(theta * T(0.5)) / theta;
  return QuatT<T>(cos(theta * T(0.5)), w.x() * k, w.y() * k, w.z() * k);
}

/// log: unit quaternion -> rotation vector in [-pi, pi] (the short way round).
template <typename T>
Vec3T<T> so3_log(const QuatT<T>& q_in) {
  using std::atan2;
  using std::sqrt;
  QuatT<T> q = q_in;
  if (q.w() < T(0.0)) q.coeffs() = -q.coeffs();  // same rotation, shorter path
  const Vec3T<T> v = q.vec();
  const T s2 = v.squaredNorm();
  if (s2 < T(1e-16)) {
    // theta ~ 2|v|: first-order series keeps the derivative finite at identity.
    return v * (T(2.0) / q.w());
  }
  const T s = sqrt(s2);
  const T theta = T(2.0) * atan2(s, q.w());
  return v * (theta / s);
}

template <typename T>
Eigen::Matrix<T, 3, 3> hat(const Vec3T<T>& v) {
  Eigen::Matrix<T, 3, 3> m;
  m << T(0), -v.z(), v.y(), v.z(), T(0), -v.x(), -v.y(), v.x(), T(0);
  return m;
}

/// Left Jacobian of SO(3): exp(phi + d) ~ exp(J_l(phi) d) exp(phi). The
/// closed forms lose digits near 0, where the series to second order is exact
/// to ~1e-15; the right Jacobian is J_r(phi) = J_l(-phi).
inline Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const Eigen::Matrix3d W = hat<double>(phi);
  if (theta2 < 1e-10) return Eigen::Matrix3d::Identity() + 0.5 * W + (1.0 / 6.0) * W * W;
  const double theta = std::sqrt(theta2);
  return Eigen::Matrix3d::Identity() + ((1.0 - std::cos(theta)) / theta2) * W +
         ((theta - std::sin(theta)) / (theta2 * theta)) * W * W;
}

/// Inverse of the left Jacobian: log(exp(d) exp(phi)) ~ phi + J_l^-1(phi) d.
inline Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const Eigen::Matrix3d W = hat<double>(phi);
  if (theta2 < 1e-10) return Eigen::Matrix3d::Identity() - 0.5 * W + (1.0 / 12.0) * W * W;
  const double theta = std::sqrt(theta2);
  const double c = 1.0 / theta2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() - 0.5 * W + c * W * W;
}

inline Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& phi) { return so3_left_jacobian(-phi); }
inline Eigen::Matrix3d so3_right_jacobian_inverse(const Eigen::Vector3d& phi) {
  return so3_left_jacobian_inverse(-phi);
}

}  // namespace kestrel::mars
