#pragma once
// The estimator's position as a prior along the translation directions the
// last sweep left unlocalizable (MarsConfig::degenerate_prior). Along a
// tunnel's axis nothing in the scans says where the sensor is, and the
// window's motion prior alone carries the last velocity on, whatever the
// vehicle does; the estimator carries the axis on the IMU. Solution
// remapping (Zhang, Kaess and Singh, ICRA 2016) moves the solution there
// after the solve; in a sliding window that leaves a kink between the fixed
// control points and the moved ones, which the next solve's motion prior
// turns into metres of slide (tunnel seed 2: one sweep 7 m off). As a term of
// the solve the prior, the data and the motion prior agree in one optimum.
#include <vector>

#include "spline.hpp"

namespace kestrel::mars {

/// Where the estimator puts the sensor at the newest sweep's end, and the
/// directions (map frame, unit) along which it is the prior.
struct AxisPrior {
  std::vector<Eigen::Vector3d> axes;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< LiDAR origin in map at `time`
  double time = 0.0;
  double inv_std = 0.0;  ///< 1 / the prior's standard deviation (m)
  bool active() const { return !axes.empty() && inv_std > 0.0; }
};

/// Residual d . (p(t) - position) / std for each axis d (at most 3 rows;
/// unused rows stay zero), through the exact spline position at `time`.
struct AxisPriorCost {
  double u, dt, inv_std;
  Eigen::Matrix3d rows;  ///< the axes as rows, zero rows for the unused
  Eigen::Vector3d position;

  template <typename T>
  bool operator()(const T* q0, const T* p0, const T* q1, const T* p1, const T* q2, const T* p2, const T* q3,
                  const T* p3, T* res) const {
    const SplineSample<T> s = eval_segment_blocks<T>(q0, p0, q1, p1, q2, p2, q3, p3, T(u), dt);
    Eigen::Map<Vec3T<T>> r(res);
    r = rows.cast<T>() * (s.p - position.cast<T>()) * T(inv_std);
    return true;
  }
};

}  // namespace kestrel::mars
