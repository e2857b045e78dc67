#include "input_checks.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kestrel::estimation {

bool is_covariance(const Mat6& C) {
  if (!C.allFinite()) return false;
  const double scale = std::max(1.0, C.cwiseAbs().maxCoeff());
  if ((C - C.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  Eigen::LLT<Mat6> llt(C);
  return llt.info() == Eigen::Success;
}

std::string check_imu(const ImuSample& imu, bool needs_orientation) {
  if (!std::isfinite(imu.t)) return "IMU time stamp is not finite";
  if (!imu.specific_force.allFinite()) return "IMU specific force is not finite";
  if (!imu.angular_velocity.allFinite()) return "IMU angular velocity is not finite";
  if (!imu.has_orientation && needs_orientation)
    return "IMU sample without an orientation: this filter takes the flight controller's fused attitude as "
           "its orientation and cannot run on a bare IMU (the eskf estimator can)";
  if (imu.has_orientation && !all_finite(imu.orientation)) return "IMU orientation is not finite or has zero norm";
  if (imu.has_orientation && !(std::isfinite(imu.orientation_std) && imu.orientation_std >= 0.0))
    return "IMU orientation_std (the attitude accuracy its source reports) must be finite and >= 0";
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

std::string check_stamp(double t, double newest, double now, double history_length, double max_future) {
  char buf[200];
  if (t < newest - history_length) {
    std::snprintf(buf, sizeof buf, "time stamp %.3f s is older than the history (newest input %.3f s, history %.2f s)",
                  t, newest, history_length);
    return buf;
  }
  if (std::isfinite(now) && t > now + max_future) {
    std::snprintf(buf, sizeof buf, "time stamp %.3f s is in the future (now %.3f s, max_future %.2f s)", t, now,
                  max_future);
    return buf;
  }
  return {};
}

Mat3 covariance_floor(const Mat3& C, double sigma) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(C);
  if (eig.eigenvalues().minCoeff() >= sigma * sigma) return C;  // honest already: exactly as given
  const Vec3 var = eig.eigenvalues().cwiseMax(sigma * sigma);
  return eig.eigenvectors() * var.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace kestrel::estimation
