// The analytic Jacobians of the spline costs against Ceres' automatic
// derivatives of the same residual, in the manifold's tangent space (what the
// solver uses), on random control points with realistic and large turns.
#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <random>

#include "spline_costs.hpp"

using namespace kestrel::mars;

namespace {

struct Points {
  Eigen::Quaterniond q[4];
  Eigen::Vector3d p[4];
  double* blocks[8];
};

void random_points(std::mt19937_64* rng, double step_angle, Points* c) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q = Eigen::Quaterniond::UnitRandom();
  for (int k = 0; k < 4; ++k) {
    c->q[k] = q;
    c->p[k] = Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
    const Eigen::Vector3d w = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)).normalized() * step_angle;
    q = (q * so3_exp<double>(w)).normalized();
  }
  for (int k = 0; k < 4; ++k) {
    c->blocks[2 * k] = c->q[k].coeffs().data();
    c->blocks[2 * k + 1] = c->p[k].data();
  }
}

/// Residuals and tangent-space Jacobians (rows x 3 per quaternion, rows x 3 per position).
template <int Rows>
Eigen::Matrix<double, Rows, 24> tangent_jacobian(const ceres::CostFunction& f, Points* c,
                                                 Eigen::Matrix<double, Rows, 1>* r) {
  Eigen::Matrix<double, Rows, 4, Eigen::RowMajor> Jq[4];
  Eigen::Matrix<double, Rows, 3, Eigen::RowMajor> Jp[4];
  double* jac[8];
  for (int k = 0; k < 4; ++k) {
    jac[2 * k] = Jq[k].data();
    jac[2 * k + 1] = Jp[k].data();
  }
  EXPECT_TRUE(f.Evaluate(c->blocks, r->data(), jac));
  ceres::EigenQuaternionManifold m;
  Eigen::Matrix<double, Rows, 24> out;
  for (int k = 0; k < 4; ++k) {
    Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
    m.PlusJacobian(c->q[k].coeffs().data(), plus.data());
    out.template block<Rows, 3>(0, 6 * k) = Jq[k] * plus;
    out.template block<Rows, 3>(0, 6 * k + 3) = Jp[k];
  }
  return out;
}

SegmentResidual random_segment(std::mt19937_64* rng, const Points& c, double u) {
  std::normal_distribution<double> n(0.0, 1.0);
  SegmentResidual s;
  s.u = u;
  s.dt = 0.1;
  Eigen::Matrix<double, 6, 6> A;
  for (int i = 0; i < 36; ++i) A.data()[i] = n(*rng);
  s.U = A.triangularView<Eigen::Upper>();
  for (int i = 0; i < 6; ++i) s.y(i) = n(*rng);
  // Linearised near the current pose, as registration does (a few mrad and mm off).
  const Eigen::Quaterniond* qp[4] = {&c.q[0], &c.q[1], &c.q[2], &c.q[3]};
  const Eigen::Vector3d* pp[4] = {&c.p[0], &c.p[1], &c.p[2], &c.p[3]};
  s.at = eval_segment<double>(qp, pp, u, s.dt);
  s.at.q = s.at.q * so3_exp<double>(Eigen::Vector3d(0.003, -0.002, 0.004));
  s.at.p += Eigen::Vector3d(0.004, 0.001, -0.003);
  return s;
}

}  // namespace

TEST(SplineCosts, SegmentCostJacobianMatchesAutodiff) {
  std::mt19937_64 rng(11);
  for (double step : {1e-7, 0.05, 0.4, 1.5}) {
    for (double u : {0.0, 0.3, 0.77, 1.0}) {
      Points c;
      random_points(&rng, step, &c);
      const SegmentResidual ref = random_segment(&rng, c, u);
      const SegmentCost analytic(ref);
      const ceres::AutoDiffCostFunction<SegmentResidual, 6, 4, 3, 4, 3, 4, 3, 4, 3> autodiff(
          new SegmentResidual(ref));
      Eigen::Matrix<double, 6, 1> ra, rb;
      const auto Ja = tangent_jacobian<6>(analytic, &c, &ra);
      const auto Jb = tangent_jacobian<6>(autodiff, &c, &rb);
      EXPECT_LT((ra - rb).norm(), 1e-12) << "step " << step << " u " << u;
      EXPECT_LT((Ja - Jb).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, Jb.cwiseAbs().maxCoeff()))
          << "step " << step << " u " << u << "\nanalytic\n" << Ja << "\nautodiff\n" << Jb;
    }
  }
}

TEST(SplineCosts, TiltPriorJacobianMatchesAutodiff) {
  std::mt19937_64 rng(12);
  for (double step : {1e-7, 0.05, 0.4, 1.5}) {
    for (double u : {0.0, 0.5, 1.0}) {
      Points c;
      random_points(&rng, step, &c);
      const TiltPriorCost ref{u, 0.1, 7.0, Eigen::Vector3d(0.1, -0.2, 0.97).normalized()};
      const TiltPriorAnalyticCost analytic(ref);
      const ceres::AutoDiffCostFunction<TiltPriorCost, 3, 4, 3, 4, 3, 4, 3, 4, 3> autodiff(new TiltPriorCost(ref));
      Eigen::Matrix<double, 3, 1> ra, rb;
      const auto Ja = tangent_jacobian<3>(analytic, &c, &ra);
      const auto Jb = tangent_jacobian<3>(autodiff, &c, &rb);
      EXPECT_LT((ra - rb).norm(), 1e-12);
      EXPECT_LT((Ja - Jb).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, Jb.cwiseAbs().maxCoeff()))
          << "step " << step << " u " << u << "\nanalytic\n" << Ja << "\nautodiff\n" << Jb;
    }
  }
}
