#include "measurements.hpp"

#include <Eigen/Cholesky>

namespace kestrel::eskf {
namespace {

/// Kalman update of the error state (zero before it) with innovation y,
/// Jacobian H and noise Rn; injects the result into x. Returns the NIS.
template <int M>
double correct(NominalState& x, ErrorCov& P, const Eigen::Matrix<double, M, 1>& y,
               const Eigen::Matrix<double, M, kErrorDim>& H, const Eigen::Matrix<double, M, M>& Rn) {
  const Eigen::Matrix<double, kErrorDim, M> PHt = P * H.transpose();
  const Eigen::Matrix<double, M, M> S = H * PHt + Rn;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) return -1.0;
  const Eigen::Matrix<double, kErrorDim, M> K = llt.solve(PHt.transpose()).transpose();
  const ErrorVec dx = K * y;
  const ErrorCov I_KH = ErrorCov::Identity() - K * H;
  P = I_KH * P * I_KH.transpose() + K * Rn * K.transpose();
  inject(x, P, dx);
  return y.dot(llt.solve(y));
}

}  // namespace

double update_pose(NominalState& x, ErrorCov& P, const Vec3& position, const Quat& orientation, const Mat6& cov) {
  const Mat3 R = x.q.toRotationMatrix();
  Eigen::Matrix<double, 6, 1> y;
  y.head<3>() = position - x.p;
  // Local (body-frame) rotation residual: q_meas = q (x) Exp(r).
  y.tail<3>() = log_rotation(x.q.conjugate() * orientation);
  Eigen::Matrix<double, 6, kErrorDim> H = Eigen::Matrix<double, 6, kErrorDim>::Zero();
  H.block<3, 3>(0, kPos).setIdentity();
  H.block<3, 3>(3, kAtt).setIdentity();
  // A left perturbation Exp(e) R equals R Exp(R^T e): the rotation block into the body.
  Mat6 T = Mat6::Identity();
  T.block<3, 3>(3, 3) = R.transpose();
  const Mat6 Rn = T * cov * T.transpose();
  return correct<6>(x, P, y, H, 0.5 * (Rn + Rn.transpose()));
}

double update_tilt(NominalState& x, ErrorCov& P, const Quat& fc_attitude, double sigma) {
  // Gravity's direction in the body: predicted u = R^T e_z, measured z = R_fc^T e_z.
  // With R_true = R Exp(dtheta): R_true^T e_z ~ u + [u]x dtheta.
  const Vec3 u = x.q.conjugate() * Vec3::UnitZ();
  const Vec3 z = fc_attitude.conjugate() * Vec3::UnitZ();
  // Two directions orthogonal to u: the tilt's degrees of freedom.
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = u.unitOrthogonal();
  B.col(1) = u.cross(B.col(0));
  const Eigen::Vector2d y = B.transpose() * (z - u);
  Eigen::Matrix<double, 2, kErrorDim> H = Eigen::Matrix<double, 2, kErrorDim>::Zero();
  H.block<2, 3>(0, kAtt) = B.transpose() * skew(u);
  const Eigen::Matrix2d Rn = Eigen::Matrix2d::Identity() * sigma * sigma;
  return correct<2>(x, P, y, H, Rn);
}

}  // namespace kestrel::eskf
