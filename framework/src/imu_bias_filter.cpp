#include "kestrel/imu_bias_filter.hpp"

#include <cmath>

namespace kestrel {
namespace {
// Prior 1-sigma: beyond what a flight controller's calibrated IMU has
// (0.03-0.15 m/s^2, 0.002-0.01 rad/s in the simulator's attitude probe).
constexpr double kAccelBiasSigma = 0.3;  // m/s^2
constexpr double kGyroBiasSigma = 0.02;  // rad/s
// Random walk per second: faster than a MEMS bias drifts, so the filter keeps up.
constexpr double kAccelBiasWalk = 0.01;  // m/s^2 / sqrt(s)
constexpr double kGyroBiasWalk = 0.001;  // rad/s / sqrt(s)
// A window's integral beside what the biases explain: the estimate's
// velocity error at both ends and the accelerometer's noise.
constexpr double kWindowSigma = 0.1;  // m/s
constexpr double kGate = 13.8;        // chi-square, 2 dof, 99.9 %
}  // namespace

ImuBiasFilter::ImuBiasFilter() {
  P_.setZero();
  P_.diagonal() << Eigen::Vector3d::Constant(kAccelBiasSigma * kAccelBiasSigma),
      Eigen::Vector3d::Constant(kGyroBiasSigma * kGyroBiasSigma);
}

double ImuBiasFilter::predict_sigma(const Regressor& H) const {
  const Eigen::Matrix2d S = H * P_ * H.transpose();
  return std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues().maxCoeff()));
}

bool ImuBiasFilter::update(double t, const Eigen::Vector2d& e, const Regressor& H) {
  if (last_t_ >= 0 && t > last_t_) {
    const double dt = t - last_t_;
    P_.diagonal().head<3>().array() += kAccelBiasWalk * kAccelBiasWalk * dt;
    P_.diagonal().tail<3>().array() += kGyroBiasWalk * kGyroBiasWalk * dt;
    // Never more uncertain than the prior: a long flight without a turn must
    // not wind the unseen combinations up without bound.
    for (int i = 0; i < 6; ++i) {
      const double cap = i < 3 ? kAccelBiasSigma * kAccelBiasSigma : kGyroBiasSigma * kGyroBiasSigma;
      if (P_(i, i) > cap) {
        const double s = std::sqrt(cap / P_(i, i));
        P_.row(i) *= s;
        P_.col(i) *= s;
      }
    }
  }
  last_t_ = t;
  const Eigen::Matrix2d S = H * P_ * H.transpose() + Eigen::Matrix2d::Identity() * kWindowSigma * kWindowSigma;
  const Eigen::Vector2d nu = e - H * theta_;
  const Eigen::Matrix2d S_inv = S.inverse();
  if (!(nu.dot(S_inv * nu) < kGate)) return false;
  const Eigen::Matrix<double, 6, 2> K = P_ * H.transpose() * S_inv;
  theta_ += K * nu;
  // Joseph form: P stays symmetric and positive through many updates.
  const Eigen::Matrix<double, 6, 6> I_KH = Eigen::Matrix<double, 6, 6>::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * K.transpose() * kWindowSigma * kWindowSigma;
  return true;
}

}  // namespace kestrel
