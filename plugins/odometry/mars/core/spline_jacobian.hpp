#pragma once
// Analytic derivatives of one spline segment's pose with respect to its 4
// control points (Sommer et al., CVPR 2020, Sec. 4), so that the costs on the
// spline need no 28-dimensional Jets. With A_j = exp(B~_j d_j),
// d_j = log(R_j^T R_{j+1}) and the prefix products P_j = R_0 A_0 ... A_j,
// a left perturbation R_k <- exp(e) R_k moves the pose R(u) = P_2 by
//   eta = [k=0] e + [k>=1] B~_{k-1} P_{k-1} J_r(B~_{k-1} d_{k-1}) J_r^-1(d_{k-1}) R_k^T e
//                 - [k<=2] B~_k     P_k     J_r(B~_k d_k)         J_l^-1(d_k)     R_k^T e
// (R(u) <- exp(eta) R(u)), and p(u) is linear in the control positions.
#include <Eigen/Core>

#include "spline.hpp"

namespace kestrel::mars {

/// Pose of a segment at u and its derivatives.
struct SegmentPoseJacobian {
  Eigen::Quaterniond q;          ///< orientation at u, the same product as eval_segment
  Eigen::Matrix3d R;             ///< q as a matrix
  Eigen::Vector3d p;             ///< position at u
  Eigen::Matrix3d d_rot[4];      ///< d eta / d e_k: left rotation increments, map frame
  double d_pos[4];               ///< d p(u) / d p_k (a multiple of the identity)
};

/// q[k], p[k]: control point i+k (unit quaternions).
inline SegmentPoseJacobian segment_pose_jacobian(const Eigen::Quaterniond* const q[4],
                                                 const Eigen::Vector3d* const p[4], double u) {
  double b[3], db[3];
  cumulative_basis(u, b, db);
  SegmentPoseJacobian J;
  Eigen::Matrix3d Rk[4];
  for (int k = 0; k < 4; ++k) Rk[k] = q[k]->toRotationMatrix();
  Eigen::Quaterniond Q = *q[0];
  Eigen::Matrix3d P = Rk[0];
  // Per increment j: the sensitivity of R(u) to d_j, P_j J_r(B~_j d_j) B~_j.
  Eigen::Matrix3d S[3];
  Eigen::Vector3d d[3];
  J.p = *p[0];
  for (int j = 0; j < 3; ++j) {
    d[j] = so3_log<double>(q[j]->conjugate() * (*q[j + 1]));
    const Eigen::Vector3d bd = b[j] * d[j];
    Q = Q * so3_exp<double>(bd);
    P = Q.toRotationMatrix();
    S[j] = b[j] * P * so3_right_jacobian(bd);
    J.p += b[j] * (*p[j + 1] - *p[j]);
  }
  J.q = Q;
  J.R = P;
  for (int k = 0; k < 4; ++k) {
    J.d_rot[k].setZero();
    if (k == 0) J.d_rot[k].setIdentity();
    if (k >= 1) J.d_rot[k] += S[k - 1] * so3_right_jacobian_inverse(d[k - 1]) * Rk[k].transpose();
    if (k <= 2) J.d_rot[k] -= S[k] * so3_left_jacobian_inverse(d[k]) * Rk[k].transpose();
  }
  J.d_pos[0] = 1.0 - b[0];
  J.d_pos[1] = b[0] - b[1];
  J.d_pos[2] = b[1] - b[2];
  J.d_pos[3] = b[2];
  return J;
}

/// Maps a Jacobian with respect to the left rotation increment e of a unit
/// quaternion q to one with respect to q's 4 coefficients (Eigen order x y z w)
/// that Ceres' EigenQuaternionManifold turns back into the tangent one: its
/// Plus is q <- [cos|d|, sin|d| d/|d|] q, a rotation by e = 2 d, whose
/// Jacobian at 0 has orthonormal columns, so M = 2 PlusJacobian^T.
inline Eigen::Matrix<double, 3, 4> quaternion_lift(const Eigen::Quaterniond& q) {
  Eigen::Matrix<double, 3, 4> M;
  M.leftCols<3>() = 2.0 * (q.w() * Eigen::Matrix3d::Identity() + hat<double>(q.vec()));
  M.col(3) = -2.0 * q.vec();
  return M;
}

}  // namespace kestrel::mars
