// The process model, the yaw-offset filter and the covariance check.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "input_checks.hpp"
#include "motion_model.hpp"
#include "yaw_offset.hpp"

namespace kestrel::ekf {
namespace {

TEST(MotionModel, ConstantAccelerationIsPropagatedExactly) {
  StateVec x = StateVec::Zero();
  x.segment<3>(kPos) << 1, 2, 3;
  x.segment<3>(kVel) << 0.5, -1, 0;
  x.segment<3>(kAcc) << 0.2, 0, -0.4;
  const StateVec y = predict_mean(x, 2.0);
  EXPECT_TRUE(y.segment<3>(kPos).isApprox(Vec3(1 + 1 + 0.4, 2 - 2, 3 - 0.8)));
  EXPECT_TRUE(y.segment<3>(kVel).isApprox(Vec3(0.9, -1, -0.8)));
  EXPECT_TRUE(y.segment<3>(kAcc).isApprox(x.segment<3>(kAcc)));
}

TEST(MotionModel, ProcessNoiseMatchesNumericalIntegrationOfWhiteJerk) {
  // Independent reference: Q = int_0^dt F(s) G q G^T F(s)^T ds by Simpson's rule.
  const double dt = 0.02, q = 3.0, walk = 0.01;
  StateCov ref = StateCov::Zero();
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    const double s = dt * i / n;
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const StateCov F = transition(s);
    Eigen::Matrix<double, kStateDim, 6> G = Eigen::Matrix<double, kStateDim, 6>::Zero();
    G.block<3, 3>(kAcc, 0) = Mat3::Identity() * q;
    G.block<3, 3>(kBias, 3) = Mat3::Identity() * walk;
    ref += w * (F * G) * (F * G).transpose();
  }
  ref *= dt / (3.0 * n);
  const StateCov Q = process_noise(dt, q, walk);
  EXPECT_LT((Q - ref).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, ref.cwiseAbs().maxCoeff()) + 1e-15);
  EXPECT_TRUE(Q.isApprox(Q.transpose()));
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<StateCov>(Q).eigenvalues().minCoeff(), -1e-18);
}

TEST(MotionModel, PredictWithZeroDtChangesNothing) {
  StateVec x = StateVec::Random();
  StateCov P = StateCov::Identity();
  const StateVec x0 = x;
  predict(x, P, 0.0, 3.0, 0.01);
  EXPECT_EQ(x, x0);
  EXPECT_EQ(P, StateCov::Identity());
}

TEST(YawOffset, AnglesWrap) {
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(2 * M_PI + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(yaw_of(Quat(Eigen::AngleAxisd(2.5, Vec3::UnitZ()))), 2.5, 1e-12);
}

TEST(YawOffset, AveragesAcrossPlusMinusPi) {
  YawOffset y;
  y.update(M_PI - 0.01, 1e-4, 0.0, 0.0);
  y.update(-M_PI + 0.01, 1e-4, 0.1, 0.0);
  EXPECT_NEAR(std::abs(y.value), M_PI, 1e-9);  // not 0: the mean of the two directions
}

TEST(YawOffset, FollowsADriftingReference) {
  YawOffset y;
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.1 * k;
    y.update(0.3 + 0.001 * t, 1e-4, t, 0.002);
  }
  EXPECT_NEAR(y.value, 0.3 + 0.06, 0.005);
  EXPECT_GT(y.variance, 0.0);
}

TEST(InputChecks, CovarianceMustBeSymmetricPositiveDefinite) {
  EXPECT_TRUE(estimation::is_covariance(Mat6::Identity() * 1e-6));
  Mat6 C = Mat6::Identity();
  C(3, 3) = 0.0;
  EXPECT_FALSE(estimation::is_covariance(C));
  C = Mat6::Identity();
  C(0, 5) = C(5, 0) = 2.0;  // symmetric but indefinite
  EXPECT_FALSE(estimation::is_covariance(C));
  C = Mat6::Identity();
  C(1, 2) = 0.5;
  EXPECT_FALSE(estimation::is_covariance(C));
}

}  // namespace
}  // namespace kestrel::ekf
