#pragma once
// The Ceres costs that act through the exact spline pose at one instant,
// with analytic Jacobians (spline_jacobian.hpp): the compressed surfel
// residuals of one intra-scan segment and the IMU's roll/pitch prior.
// Parameter blocks, as the spline stores them: for each of the segment's 4
// control points its quaternion (x y z w, EigenQuaternionManifold), then its
// position. SegmentResidual is the same residual as a template, the
// reference the analytic Jacobians are tested against (autodiff).
#include <ceres/sized_cost_function.h>

#include "spline.hpp"
#include "tilt_prior.hpp"

namespace kestrel::mars {

using Mat6d = Eigen::Matrix<double, 6, 6>;
using Vec6d = Eigen::Matrix<double, 6, 1>;

/// The linearised surfel residuals of one segment, compressed to 6 rows
/// (r = U x + y with H = U^T U, U^T y = g), where x = [log(R(u) R_at^T),
/// p(u) - p_at] is the pose change from the linearisation point `at`.
struct SegmentResidual {
  double u, dt;
  Mat6d U;
  Vec6d y;
  SplineSample<double> at;

  template <typename T>
  bool operator()(const T* q0, const T* p0, const T* q1, const T* p1, const T* q2, const T* p2, const T* q3,
                  const T* p3, T* res) const {
    const SplineSample<T> s = eval_segment_blocks<T>(q0, p0, q1, p1, q2, p2, q3, p3, T(u), dt);
    Eigen::Matrix<T, 6, 1> x;
    x.template segment<3>(0) = so3_log<T>(s.q * at.q.cast<T>().conjugate());
    x.template segment<3>(3) = s.p - at.p.cast<T>();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(res);
    r = U.cast<T>() * x + y.cast<T>();
    return true;
  }
};

/// SegmentResidual with analytic Jacobians.
class SegmentCost final : public ceres::SizedCostFunction<6, 4, 3, 4, 3, 4, 3, 4, 3> {
 public:
  explicit SegmentCost(const SegmentResidual& r) : r_(r) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  SegmentResidual r_;
};

/// TiltPriorCost (tilt_prior.hpp) with analytic Jacobians; it does not
/// depend on the positions (their Jacobians are zero).
class TiltPriorAnalyticCost final : public ceres::SizedCostFunction<3, 4, 3, 4, 3, 4, 3, 4, 3> {
 public:
  explicit TiltPriorAnalyticCost(const TiltPriorCost& c) : c_(c) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  TiltPriorCost c_;
};

}  // namespace kestrel::mars
