#pragma once
// The IMU biases as the IMU-response check sees them (imu_response.hpp).
//
// Over a window the check integrates the accelerometer in the map with an
// attitude the gyro carries forward. A bias b_a of the accelerometer and
// b_g of the gyro (both body frame, slowly varying) add to the integral
//   e = A b_a + G b_g,   A = rows x, y of  integral R dt,
//                        G = rows x, y of -integral R [f]x D dt,
// where D maps b_g to the attitude error it has built up since the window
// began. This Kalman filter learns theta = (b_a, b_g) from windows that
// agree with the estimate, a random walk in between, so that the check can
// judge only what the biases do not explain. Where the flight does not tell
// two of them apart (a constant heading leaves b_a and the tilt b_g causes
// in one combination) the filter keeps the combination and the prediction
// is still right; a turn separates them.
#include <Eigen/Dense>

namespace kestrel {

class ImuBiasFilter {
 public:
  using Regressor = Eigen::Matrix<double, 2, 6>;

  ImuBiasFilter();
  /// The biases' share of a window's integral (m/s, map x, y).
  Eigen::Vector2d predict(const Regressor& H) const { return H * theta_; }
  /// 1-sigma of that prediction, its larger axis (m/s): the check's margin
  /// while the biases are still uncertain.
  double predict_sigma(const Regressor& H) const;
  /// A window's integral e at time t, with its regressor. Learnt only when it
  /// is consistent with what the filter knows (a chi-square gate), so a loose
  /// estimate is not taken for a bias. Returns whether it was learnt.
  bool update(double t, const Eigen::Vector2d& e, const Regressor& H);
  const Eigen::Matrix<double, 6, 1>& biases() const { return theta_; }

 private:
  Eigen::Matrix<double, 6, 1> theta_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> P_;
  double last_t_ = -1.0;
};

}  // namespace kestrel
