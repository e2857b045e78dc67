#pragma once
// Continuous-time trajectory: a cumulative uniform cubic B-spline on
// SO(3) x R^3 (Sommer et al., "Efficient derivative computation for
// cumulative B-splines on Lie groups", CVPR 2020). Rotation and translation
// are splined separately:
//   R(t) = R_i * prod_{j=1..3} exp(B~_j(u) * log(R_{i+j-1}^T R_{i+j}))
//   p(t) = p_i + sum_{j=1..3} B~_j(u) * (p_{i+j} - p_{i+j-1})
// with u in [0,1) inside segment i and B~ the cumulative cubic basis.
// The angular velocity follows Sommer's recursion, so no finite differences.
#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

#include "so3.hpp"

namespace kestrel::mars {

/// Cumulative basis B~_j(u), j = 1..3 (B~_0 = 1), and its derivative d/du.
template <typename T>
inline void cumulative_basis(const T& u, T b[3], T db[3]) {
  const T u2 = u * u, u3 = u2 * u;
  b[0] = (T(5.0) + T(3.0) * u - T(3.0) * u2 + u3) / T(6.0);
  b[1] = (T(1.0) + T(3.0) * u + T(3.0) * u2 - T(2.0) * u3) / T(6.0);
  b[2] = u3 / T(6.0);
  db[0] = (T(3.0) - T(6.0) * u + T(3.0) * u2) / T(6.0);
  db[1] = (T(3.0) + T(6.0) * u - T(6.0) * u2) / T(6.0);
  db[2] = u2 / T(2.0);
}

/// Pose and first derivatives of the spline at one instant (sensor in map).
template <typename T>
struct SplineSample {
  QuatT<T> q;      ///< orientation
  Vec3T<T> p;      ///< position
  Vec3T<T> omega;  ///< angular velocity, map frame
  Vec3T<T> v;      ///< linear velocity, map frame
};

/// Evaluates one segment from its 4 control points at normalised time u.
/// q[k], p[k] are control point i+k; dt is the knot spacing.
template <typename T>
SplineSample<T> eval_segment(const QuatT<T>* const q[4], const Vec3T<T>* const p[4], const T& u,
                             double dt) {
  T b[3], db[3];
  cumulative_basis(u, b, db);
  SplineSample<T> s;
  QuatT<T> R = *q[0];
  Vec3T<T> omega_body = Vec3T<T>::Zero();  // accumulated in the frame of the running product
  s.p = *p[0];
  s.v.setZero();
  for (int j = 0; j < 3; ++j) {
    const Vec3T<T> d = so3_log<T>(q[j]->conjugate() * (*q[j + 1]));
    const QuatT<T> A = so3_exp<T>(Vec3T<T>(d * b[j]));
    // omega_j = A_j^T omega_{j-1} + dB~_j d_j  (body frame of the product so far)
    omega_body = A.conjugate() * omega_body + d * (db[j] / T(dt));
    R = R * A;
    const Vec3T<T> dp = *p[j + 1] - *p[j];
    s.p += dp * b[j];
    s.v += dp * (db[j] / T(dt));
  }
  s.q = R;
  s.omega = R * omega_body;
  return s;
}

/// eval_segment on the raw parameter blocks of a Ceres cost (quaternion
/// coefficients x y z w, then position, for each of the 4 control points).
template <typename T>
SplineSample<T> eval_segment_blocks(const T* q0, const T* p0, const T* q1, const T* p1, const T* q2, const T* p2,
                                    const T* q3, const T* p3, const T& u, double dt) {
  const QuatT<T> qs[4] = {Eigen::Map<const QuatT<T>>(q0), Eigen::Map<const QuatT<T>>(q1),
                          Eigen::Map<const QuatT<T>>(q2), Eigen::Map<const QuatT<T>>(q3)};
  const Vec3T<T> ps[4] = {Eigen::Map<const Vec3T<T>>(p0), Eigen::Map<const Vec3T<T>>(p1),
                          Eigen::Map<const Vec3T<T>>(p2), Eigen::Map<const Vec3T<T>>(p3)};
  const QuatT<T>* qp[4] = {&qs[0], &qs[1], &qs[2], &qs[3]};
  const Vec3T<T>* pp[4] = {&ps[0], &ps[1], &ps[2], &ps[3]};
  return eval_segment<T>(qp, pp, u, dt);
}

/// A pose control point (double).
struct ControlPoint {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

/// The spline over a sliding time range: control points c_first..c_{first+n-1},
/// knot k at t0 + k*dt; segment i covers [t0 + i dt, t0 + (i+1) dt) and uses
/// c_i .. c_{i+3}. Old control points may be dropped from the front.
class UniformSpline {
 public:
  UniformSpline() = default;
  UniformSpline(double t0, double dt) : t0_(t0), dt_(dt) {
    if (!(dt > 0.0)) throw std::invalid_argument("UniformSpline: knot spacing must be > 0");
  }

  /// A spline standing still at one pose from t0 to t_end (a trajectory's start).
  static UniformSpline held_at(double t0, double dt, const Eigen::Quaterniond& q, const Eigen::Vector3d& p,
                               double t_end) {
    UniformSpline s(t0, dt);
    ControlPoint c;
    c.q = q;
    c.p = p;
    for (int k = 0; k < 4; ++k) s.push_back(c);
    s.extend_to(t_end);
    return s;
  }

  double t0() const { return t0_; }
  double dt() const { return dt_; }
  long first_index() const { return first_; }
  long end_index() const { return first_ + static_cast<long>(cps_.size()); }
  size_t size() const { return cps_.size(); }

  ControlPoint& at(long index) { return cps_.at(static_cast<size_t>(index - first_)); }
  const ControlPoint& at(long index) const { return cps_.at(static_cast<size_t>(index - first_)); }
  void push_back(const ControlPoint& c) { cps_.push_back(c); }

  /// Segment index and normalised time of t (not range-checked).
  long segment_of(double t, double* u) const {
    const double x = (t - t0_) / dt_;
    long i = static_cast<long>(std::floor(x));
    *u = x - static_cast<double>(i);
    return i;
  }

  /// Valid time range: every segment whose 4 control points are present.
  double t_min() const { return t0_ + dt_ * static_cast<double>(first_); }
  double t_max() const { return t0_ + dt_ * static_cast<double>(end_index() - 3); }

  /// Segment and normalised time of t, clamped into the valid range (u in [0,1]).
  long locate(double t, double* u) const {
    if (cps_.size() < 4) throw std::logic_error("UniformSpline: fewer than 4 control points");
    long i = segment_of(t, u);
    if (i < first_) { i = first_; *u = 0.0; }
    if (i > end_index() - 4) { *u += static_cast<double>(i - (end_index() - 4)); i = end_index() - 4; }
    *u = std::min(std::max(*u, 0.0), 1.0);
    return i;
  }

  /// Sample at t; t is clamped into the valid range.
  SplineSample<double> sample(double t) const {
    double u;
    const long i = locate(t, &u);
    const Eigen::Quaterniond* q[4];
    const Eigen::Vector3d* p[4];
    for (int k = 0; k < 4; ++k) {
      q[k] = &at(i + k).q;
      p[k] = &at(i + k).p;
    }
    return eval_segment<double>(q, p, u, dt_);
  }

  /// Makes t the end of the valid range: control points no segment up to t
  /// uses are removed (they would only carry stale, unconstrained values),
  /// and missing ones are appended by constant-velocity extrapolation (the
  /// pose increment of the last two is repeated). A t on a knot ends the
  /// segment before it (u = 1), so every control point meets the data.
  void extend_to(double t) {
    if (cps_.empty()) throw std::logic_error("UniformSpline: extend_to on an empty spline");
    const long last_segment = static_cast<long>(std::floor((t - t0_) / dt_ - 1e-6));
    const long needed_end = std::max(last_segment + 4, first_ + 4);
    while (end_index() > needed_end && cps_.size() > 4) cps_.pop_back();
    while (end_index() < needed_end) {
      ControlPoint next = cps_.back();
      if (cps_.size() >= 2) {
        const ControlPoint& a = cps_[cps_.size() - 2];
        const ControlPoint& b = cps_.back();
        const Eigen::Quaterniond dq = a.q.conjugate() * b.q;
        next.q = (b.q * dq).normalized();
        next.p = b.p + b.q * (a.q.conjugate() * (b.p - a.p));
      }
      cps_.push_back(next);
    }
  }

  /// Drops control points that no segment at or after t uses.
  void drop_before(double t) {
    double u;
    const long i = segment_of(t, &u);
    while (first_ < i && cps_.size() > 4) {
      cps_.pop_front();
      ++first_;
    }
  }

 private:
  double t0_ = 0.0, dt_ = 0.1;
  long first_ = 0;
  std::deque<ControlPoint> cps_;
};

}  // namespace kestrel::mars
