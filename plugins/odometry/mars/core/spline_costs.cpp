#include "spline_costs.hpp"

#include "spline_jacobian.hpp"

namespace kestrel::mars {

namespace {

/// The 4 control points of a cost's parameter blocks.
struct BlockPoints {
  Eigen::Quaterniond q[4];
  Eigen::Vector3d p[4];
  const Eigen::Quaterniond* qp[4];
  const Eigen::Vector3d* pp[4];

  explicit BlockPoints(double const* const* parameters) {
    for (int k = 0; k < 4; ++k) {
      q[k] = Eigen::Map<const Eigen::Quaterniond>(parameters[2 * k]);
      p[k] = Eigen::Map<const Eigen::Vector3d>(parameters[2 * k + 1]);
      qp[k] = &q[k];
      pp[k] = &p[k];
    }
  }
};

/// Writes d r / d (control point k) for every requested block, given the
/// residual's Jacobians with respect to the pose's left rotation increment
/// (dr_drot) and to its position (dr_dpos, may be empty: no position term).
template <int Rows>
void write_jacobians(const BlockPoints& b, const SegmentPoseJacobian& J, const Eigen::Matrix<double, Rows, 3>& dr_drot,
                     const Eigen::Matrix<double, Rows, 3>* dr_dpos, double** jacobians) {
  for (int k = 0; k < 4; ++k) {
    if (jacobians[2 * k]) {
      Eigen::Map<Eigen::Matrix<double, Rows, 4, Eigen::RowMajor>> Jq(jacobians[2 * k]);
      Jq.noalias() = (dr_drot * J.d_rot[k]) * quaternion_lift(b.q[k]);
    }
    if (jacobians[2 * k + 1]) {
      Eigen::Map<Eigen::Matrix<double, Rows, 3, Eigen::RowMajor>> Jp(jacobians[2 * k + 1]);
      if (dr_dpos)
        Jp = *dr_dpos * J.d_pos[k];
      else
        Jp.setZero();
    }
  }
}

}  // namespace

bool SegmentCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const BlockPoints b(parameters);
  const SegmentPoseJacobian J = segment_pose_jacobian(b.qp, b.pp, r_.u);
  Vec6d x;
  x.segment<3>(0) = so3_log<double>(J.q * r_.at.q.conjugate());
  x.segment<3>(3) = J.p - r_.at.p;
  Eigen::Map<Vec6d> r(residuals);
  r = r_.U * x + r_.y;
  if (!jacobians) return true;
  // x_rot = log(R(u) R_at^T) moves by J_l^-1(x_rot) eta when R(u) <- exp(eta) R(u).
  const Eigen::Matrix<double, 6, 3> dr_drot = r_.U.leftCols<3>() * so3_left_jacobian_inverse(x.segment<3>(0));
  const Eigen::Matrix<double, 6, 3> dr_dpos = r_.U.rightCols<3>();
  write_jacobians<6>(b, J, dr_drot, &dr_dpos, jacobians);
  return true;
}

bool TiltPriorAnalyticCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const BlockPoints b(parameters);
  const SegmentPoseJacobian J = segment_pose_jacobian(b.qp, b.pp, c_.u);
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  Eigen::Map<Eigen::Vector3d> r(residuals);
  r = (J.q.conjugate() * ez - c_.up_lidar) * c_.inv_std;
  if (!jacobians) return true;
  // R(u)^T e_z with R(u) <- exp(eta) R(u): R^T exp(-eta) e_z ~ R^T (e_z + hat(e_z) eta).
  const Eigen::Matrix3d dr_drot = c_.inv_std * J.R.transpose() * hat<double>(ez);
  write_jacobians<3>(b, J, dr_drot, nullptr, jacobians);
  return true;
}

}  // namespace kestrel::mars
