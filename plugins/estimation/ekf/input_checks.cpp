#include "input_checks.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace kestrel::ekf {

bool is_covariance(const Mat6& C) {
  if (!C.allFinite()) return false;
  const double scale = std::max(1.0, C.cwiseAbs().maxCoeff());
  if ((C - C.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  Eigen::LLT<Mat6> llt(C);
  return llt.info() == Eigen::Success;
}

std::string check_imu(const ImuSample& imu) {
  if (!std::isfinite(imu.t)) return "IMU time stamp is not finite";
  if (!imu.specific_force.allFinite()) return "IMU specific force is not finite";
  if (!imu.angular_velocity.allFinite()) return "IMU angular velocity is not finite";
  if (!imu.has_orientation)
    return "IMU sample without an orientation: this filter takes the flight controller's fused attitude as "
           "its orientation and cannot run on a bare IMU";
  if (!all_finite(imu.orientation)) return "IMU orientation is not finite or has zero norm";
  return {};
}

std::string check_odometry(const OdometryEstimate& odom) {
  if (!std::isfinite(odom.t)) return "odometry time stamp is not finite";
  if (!odom.pose.position.allFinite()) return "odometry position is not finite";
  if (!all_finite(odom.pose.orientation)) return "odometry orientation is not finite or has zero norm";
  if (!odom.covariance.allFinite()) return "odometry covariance is not finite";
  if (!is_covariance(odom.covariance)) return "odometry covariance is not symmetric positive definite";
  return {};
}

}  // namespace kestrel::ekf
