#pragma once
// Roll/pitch prior from the IMU's attitude (paper 3.E: the IMU's orientation
// is accurate, so the EKF fuses it instead of the LiDAR's). Gravity is
// observable by the IMU at every instant, while the surfel registration only
// observes the tilt relative to the map: a small rotation error at one
// keyframe is inherited by every later one and becomes height error
// proportional to the distance flown. The prior ties the spline's "up"
// direction to the IMU's; yaw is left to the LiDAR (the IMU's fused yaw
// wanders).
#include "spline.hpp"

namespace kestrel::mars {

/// The IMU's "up" (map +z) in the LiDAR frame at one instant of a scan.
struct TiltObservation {
  double time = 0.0;                                    ///< absolute, inside the scan
  Eigen::Vector3d up_lidar = Eigen::Vector3d::UnitZ();  ///< unit vector
  /// 1/sqrt(n) for n observations of one sweep: the IMU's attitude error is
  /// correlated over far longer than a sweep, so n samples are worth one.
  double weight = 1.0;
  /// 1 / the attitude's roll/pitch std: as the source reports it
  /// (ImuSample::orientation_std), else MarsConfig::imu_tilt_std.
  double inv_std = 100.0;
};

/// Residual (R(t)^T e_z - up_lidar) / std through the exact spline rotation
/// at the observation's time: two effective rows, the third is second order.
struct TiltPriorCost {
  double u, dt, inv_std;
  Eigen::Vector3d up_lidar;

  template <typename T>
  bool operator()(const T* q0, const T* p0, const T* q1, const T* p1, const T* q2, const T* p2, const T* q3,
                  const T* p3, T* res) const {
    const SplineSample<T> s = eval_segment_blocks<T>(q0, p0, q1, p1, q2, p2, q3, p3, T(u), dt);
    const Vec3T<T> up = s.q.conjugate() * Vec3T<T>(T(0), T(0), T(1));
    Eigen::Map<Vec3T<T>> r(res);
    r = (up - up_lidar.cast<T>()) * T(inv_std);
    return true;
  }
};

}  // namespace kestrel::mars
