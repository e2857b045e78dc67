// Bad inputs, stale and late stamps, health, configuration errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <stdexcept>

#include "ekf.hpp"

namespace kestrel::ekf {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ImuSample hover_imu(double t) {
  ImuSample s;
  s.t = t;
  s.specific_force = Vec3(0, 0, 9.81);
  return s;
}

OdometryEstimate odom_at(double t, const Vec3& p = Vec3(1, 2, 3)) {
  OdometryEstimate o;
  o.t = t;
  o.pose.position = p;
  o.covariance = Mat6::Identity() * 1e-4;
  return o;
}

/// A hovering filter fed for `seconds` at 50 Hz IMU / 10 Hz odometry, on time.
Ekf hovering(double seconds, EkfConfig c = {}) {
  Ekf ekf(c);
  for (int k = 0; k <= static_cast<int>(seconds * 50); ++k) {
    const double t = k * 0.02;
    ekf.add_imu(hover_imu(t), t);
    if (k % 5 == 0) ekf.add_odometry(odom_at(t), t);
  }
  return ekf;
}

bool same_state(const VehicleState& a, const VehicleState& b) {
  return a.valid == b.valid && a.position == b.position && a.velocity == b.velocity &&
         a.acceleration == b.acceleration;
}

TEST(EkfInput, StateIsInvalidBeforeTheFirstOdometry) {
  Ekf ekf;
  ekf.add_imu(hover_imu(0.0), 0.0);
  EXPECT_FALSE(ekf.state(0.0).valid);
  ekf.add_odometry(odom_at(0.01), 0.01);
  ekf.add_imu(hover_imu(0.02), 0.02);
  const auto s = ekf.state(0.02);
  EXPECT_TRUE(s.valid);
  EXPECT_TRUE(s.position.isApprox(Vec3(1, 2, 3), 1e-6));
}

TEST(EkfInput, HoverStaysPutAt50Hz) {
  Ekf ekf = hovering(5.0);
  const auto s = ekf.state(5.0);
  EXPECT_LT((s.position - Vec3(1, 2, 3)).norm(), 1e-3);
  EXPECT_LT(s.velocity.norm(), 1e-3);
  EXPECT_LT(s.acceleration.norm(), 1e-3);
}

TEST(EkfInput, NonFiniteImuIsRejectedAndCounted) {
  Ekf ekf = hovering(1.0);
  const auto before = ekf.state(1.0);
  ImuSample bad = hover_imu(1.01);
  bad.specific_force.x() = kNaN;
  auto r = ekf.add_imu(bad, 1.01);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("specific force"), std::string::npos) << r.reason;
  bad = hover_imu(1.01);
  bad.orientation = Quat(0, 0, 0, 0);
  EXPECT_NE(ekf.add_imu(bad, 1.01).reason.find("orientation"), std::string::npos);
  bad = hover_imu(1.01);
  bad.angular_velocity.z() = std::numeric_limits<double>::infinity();
  EXPECT_NE(ekf.add_imu(bad, 1.01).reason.find("angular velocity"), std::string::npos);
  EXPECT_NE(ekf.add_imu(hover_imu(kNaN), 1.01).reason.find("time stamp"), std::string::npos);
  EXPECT_EQ(ekf.health(1.01).rejected, 4);
  EXPECT_EQ(ekf.counters().imu_rejected, 4);
  EXPECT_TRUE(same_state(ekf.state(1.0), before));  // rejected inputs leave no trace
}

TEST(EkfInput, NonFiniteOdometryIsRejected) {
  Ekf ekf = hovering(1.0);
  OdometryEstimate bad = odom_at(1.0);
  bad.pose.position.y() = kNaN;
  EXPECT_NE(ekf.add_odometry(bad, 1.0).reason.find("position"), std::string::npos);
  bad = odom_at(1.0);
  bad.pose.orientation.coeffs() << kNaN, 0, 0, 1;
  EXPECT_NE(ekf.add_odometry(bad, 1.0).reason.find("orientation"), std::string::npos);
  bad = odom_at(1.0);
  bad.covariance(2, 2) = kNaN;
  EXPECT_NE(ekf.add_odometry(bad, 1.0).reason.find("not finite"), std::string::npos);
  EXPECT_EQ(ekf.health(1.0).rejected, 3);
  EXPECT_EQ(ekf.counters().odometry_rejected, 3);
}

TEST(EkfInput, NonPositiveDefiniteCovarianceIsRejected) {
  Ekf ekf = hovering(1.0);
  const auto before = ekf.state(1.0);
  OdometryEstimate bad = odom_at(1.0, Vec3(5, 5, 5));
  bad.covariance(0, 0) = -1e-4;  // negative variance
  auto r = ekf.add_odometry(bad, 1.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("positive definite"), std::string::npos) << r.reason;
  bad.covariance = Mat6::Identity() * 1e-4;
  bad.covariance(4, 4) = 0.0;  // singular
  EXPECT_FALSE(ekf.add_odometry(bad, 1.0).accepted);
  bad.covariance = Mat6::Identity() * 1e-4;
  bad.covariance(0, 1) = 5e-5;  // not symmetric
  EXPECT_FALSE(ekf.add_odometry(bad, 1.0).accepted);
  EXPECT_EQ(ekf.health(1.0).rejected, 3);
  EXPECT_TRUE(same_state(ekf.state(1.0), before));
}

TEST(EkfInput, StampOlderThanTheHistoryIsRejected) {
  EkfConfig c;
  c.history_length = 0.5;
  Ekf ekf = hovering(2.0, c);
  auto r = ekf.add_odometry(odom_at(1.4), 2.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("older than the history"), std::string::npos) << r.reason;
  EXPECT_FALSE(ekf.add_imu(hover_imu(1.0), 2.0).accepted);
  EXPECT_EQ(ekf.health(2.0).rejected, 2);
  EXPECT_TRUE(ekf.add_odometry(odom_at(1.6), 2.0).accepted);  // within the history: applied late
  EXPECT_GE(ekf.counters().late_inputs, 1);
}

TEST(EkfInput, StampFromTheFutureIsRejected) {
  Ekf ekf = hovering(1.0);
  auto r = ekf.add_odometry(odom_at(5.0), 1.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("future"), std::string::npos);
  // Otherwise one bad stamp would make every later input look stale.
  EXPECT_TRUE(ekf.add_imu(hover_imu(1.02), 1.02).accepted);
}

TEST(EkfInput, LateOdometryIsAppliedAtItsOwnStamp) {
  // A jump in odometry position arriving late must move the state as if on time.
  Ekf on_time = hovering(1.0), late = hovering(1.0);
  on_time.add_odometry(odom_at(1.01, Vec3(1.05, 2, 3)), 1.01);
  for (double t : {1.02, 1.04, 1.06}) {
    on_time.add_imu(hover_imu(t), t);
    late.add_imu(hover_imu(t), t);
  }
  late.add_odometry(odom_at(1.01, Vec3(1.05, 2, 3)), 1.06);
  EXPECT_LT((late.state(1.06).position - on_time.state(1.06).position).norm(), 1e-12);
  EXPECT_LT((late.state(1.06).velocity - on_time.state(1.06).velocity).norm(), 1e-12);
  EXPECT_EQ(late.counters().reapplied, 3);
}

TEST(EkfInput, OutOfOrderImuWithinTheHistoryEqualsInOrder) {
  Ekf a = hovering(1.0), b = hovering(1.0);
  ImuSample s1 = hover_imu(1.02), s2 = hover_imu(1.04);
  s1.specific_force.x() = 0.3;
  s2.specific_force.y() = -0.2;
  a.add_imu(s1, 1.04);
  a.add_imu(s2, 1.04);
  b.add_imu(s2, 1.04);
  b.add_imu(s1, 1.04);
  EXPECT_TRUE(same_state(a.state(1.05), b.state(1.05)));
}

TEST(EkfInput, HealthReportsMissingOdometryAndGaps) {
  EkfConfig c;
  c.odom_timeout = 0.5;
  Ekf ekf(c);
  ekf.add_imu(hover_imu(0.0), 0.0);
  auto h = ekf.health(0.0);
  EXPECT_FALSE(h.ok);
  EXPECT_NE(h.reason.find("no odometry"), std::string::npos);
  EXPECT_EQ(h.last_odometry_t, -1.0);
  ekf.add_odometry(odom_at(0.0), 0.0);
  EXPECT_NE(ekf.health(0.4).reason.find("IMU gap"), std::string::npos);  // odometry fine, IMU silent for 0.4 s
  for (int k = 1; k <= 40; ++k) ekf.add_imu(hover_imu(0.02 * k), 0.02 * k);
  EXPECT_TRUE(ekf.health(0.45).ok) << ekf.health(0.45).reason;
  h = ekf.health(0.8);
  EXPECT_FALSE(h.ok);
  EXPECT_NE(h.reason.find("odometry gap"), std::string::npos) << h.reason;
  EXPECT_DOUBLE_EQ(h.last_odometry_t, 0.0);
  EXPECT_TRUE(ekf.state(0.8).valid);  // still predicting
  ekf.add_odometry(odom_at(0.79), 0.8);
  EXPECT_TRUE(ekf.health(0.8).ok) << ekf.health(0.8).reason;
}

TEST(EkfInput, HealthReportsAnImuGap) {
  Ekf ekf = hovering(1.0);
  ekf.add_odometry(odom_at(1.3), 1.3);
  const auto h = ekf.health(1.3);
  EXPECT_FALSE(h.ok);
  EXPECT_NE(h.reason.find("IMU gap"), std::string::npos) << h.reason;
}

TEST(EkfInput, NonFiniteQueryTimeIsInvalidNotACrash) {
  Ekf ekf = hovering(1.0);
  EXPECT_FALSE(ekf.state(kNaN).valid);
  EXPECT_FALSE(ekf.state(-100.0).valid);  // older than the history
  EXPECT_TRUE(ekf.state(1.0).valid);
}

TEST(EkfInput, StateBetweenInputsIsPredicted) {
  Ekf ekf;
  // Constant 1 m/s along x, seen by odometry only.
  for (int k = 0; k <= 50; ++k) {
    const double t = 0.1 * k;
    ekf.add_imu(hover_imu(t), t);
    ekf.add_odometry(odom_at(t, Vec3(t, 0, 0)), t);
  }
  EXPECT_NEAR(ekf.state(5.0).velocity.x(), 1.0, 0.05);
  const auto s0 = ekf.state(5.0), s1 = ekf.state(5.05);
  EXPECT_NEAR(s1.position.x() - s0.position.x(), 0.05 * s0.velocity.x() + 0.5 * 0.05 * 0.05 * s0.acceleration.x(), 1e-12);
  EXPECT_NEAR(s1.velocity.x() - s0.velocity.x(), 0.05 * s0.acceleration.x(), 1e-12);
}

TEST(EkfInput, BadConfigurationNamesTheField) {
  auto message = [](EkfConfig c) {
    try {
      Ekf e(c);
    } catch (const std::invalid_argument& ex) {
      return std::string(ex.what());
    }
    return std::string();
  };
  EkfConfig c;
  c.history_length = 0.0;
  EXPECT_NE(message(c).find("history_length"), std::string::npos);
  c = {};
  c.accel_noise = kNaN;
  EXPECT_NE(message(c).find("accel_noise"), std::string::npos);
  c = {};
  c.odom_timeout = -1.0;
  EXPECT_NE(message(c).find("odom_timeout"), std::string::npos);
  c = {};
  c.yaw_offset = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(c).find("yaw_offset"), std::string::npos);
  c = {};
  c.odom_position_floor = -0.01;
  EXPECT_NE(message(c).find("odom_position_floor"), std::string::npos);
}

TEST(EkfInput, HistoryIsBoundedOverALongRun) {
  // 10 minutes at 50 Hz: memory and the cost per input stay constant, the state stays sane.
  EkfConfig c;
  c.history_length = 0.5;
  Ekf ekf = hovering(600.0, c);
  EXPECT_TRUE(ekf.state(600.0).valid);
  EXPECT_LT(ekf.position_sigma().maxCoeff(), 0.02);
  EXPECT_FALSE(ekf.add_odometry(odom_at(599.0), 600.0).accepted);
}

}  // namespace
}  // namespace kestrel::ekf

namespace kestrel::ekf {
namespace {

int cases(int fallback) {
  const char* env = std::getenv("KESTREL_RANDOM_CASES");
  return env ? std::max(1, std::atoi(env)) : fallback;
}

TEST(EkfInput, RandomMixOfGoodBadLateAndStaleInputsNeverCorruptsTheState) {
  // Fixed seed; raise the count with KESTREL_RANDOM_CASES. Invariants on every case:
  // the state stays finite, every rejection is counted, covariance stays positive.
  std::mt19937_64 rng(2021);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = cases(20);
  for (int c = 0; c < n; ++c) {
    Ekf ekf;
    long rejected = 0;
    double t = 0.0;
    for (int k = 0; k < 500; ++k) {
      t += 0.02;
      ImuSample imu = hover_imu(t + (u(rng) < 0.05 ? -0.5 * u(rng) : 0.0));  // some out of order
      imu.specific_force += Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      const double r = u(rng);
      if (r < 0.03) imu.specific_force.y() = kNaN;
      else if (r < 0.05) imu.t = t - 5.0;  // stale
      else if (r < 0.06) imu.orientation.coeffs().setZero();
      rejected += !ekf.add_imu(imu, t).accepted;
      if (k % 5 == 0) {
        OdometryEstimate o = odom_at(t - 0.1 * u(rng), Vec3(u(rng), u(rng), 1.0 + u(rng)) * 0.05);
        const double q = u(rng);
        if (q < 0.05) o.covariance(1, 1) = -1.0;
        else if (q < 0.1) o.pose.position.x() = std::numeric_limits<double>::infinity();
        else if (q < 0.15) o.t = t - 3.0;
        rejected += !ekf.add_odometry(o, t).accepted;
      }
      const auto s = ekf.state(t);
      if (s.valid) {
        ASSERT_TRUE(s.position.allFinite() && s.velocity.allFinite() && s.acceleration.allFinite()) << "case " << c;
        ASSERT_LT(s.position.norm(), 10.0) << "case " << c;
      }
    }
    EXPECT_EQ(ekf.health(t).rejected, rejected) << "case " << c;
    EXPECT_GT(rejected, 0);
    EXPECT_TRUE(ekf.position_sigma().allFinite());
    EXPECT_GT(ekf.position_sigma().minCoeff(), 0.0);
  }
}

}  // namespace
}  // namespace kestrel::ekf
