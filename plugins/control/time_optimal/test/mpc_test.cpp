// The MPC: sign conventions, bad input, and closed loops on a triple
// integrator and on a lagged (simulator-like) attitude model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <random>
#include <limits>

#include "mpc.hpp"

namespace kestrel::time_optimal {
namespace {

MpcInput at_rest(const Eigen::Vector3d& goal, double yaw = 0.0) {
  MpcInput in;
  in.position.setZero();
  in.velocity.setZero();
  in.acceleration.setZero();
  in.yaw = yaw;
  in.goal = goal;
  in.goal_yaw = yaw;
  return in;
}

TEST(Mpc, PositivePitchAcceleratesForwardAlongTheHeading) {
  TimeOptimalMpc mpc{MpcConfig{}};
  const MpcOutput o = mpc.step(at_rest({3, 0, 0}));
  EXPECT_GT(o.pitch, 0.0);
  EXPECT_NEAR(o.roll, 0.0, 1e-12);
  EXPECT_NEAR(o.pitch, std::atan2(o.accel_cmd.x(), 9.81), 1e-12);
  // Facing +y (yaw 90 deg), a goal at +y is straight ahead.
  TimeOptimalMpc mpc2{MpcConfig{}};
  const MpcOutput o2 = mpc2.step(at_rest({0, 3, 0}, M_PI / 2));
  EXPECT_GT(o2.pitch, 0.0);
  EXPECT_NEAR(o2.roll, 0.0, 1e-9);
}

TEST(Mpc, PositiveRollAcceleratesLeft) {
  TimeOptimalMpc mpc{MpcConfig{}};
  const MpcOutput o = mpc.step(at_rest({0, 3, 0}));  // +y is left of a vehicle facing +x (FLU)
  EXPECT_GT(o.roll, 0.0);
  EXPECT_NEAR(o.pitch, 0.0, 1e-12);
  // Facing +y, the goal at +x is to the right.
  TimeOptimalMpc mpc2{MpcConfig{}};
  EXPECT_LT(mpc2.step(at_rest({3, 0, 0}, M_PI / 2)).roll, 0.0);
  MpcConfig flipped;
  flipped.roll_positive_left = false;
  TimeOptimalMpc mpc3{flipped};
  EXPECT_LT(mpc3.step(at_rest({0, 3, 0})).roll, 0.0);
}

TEST(Mpc, ClimbRateIsTheVelocityAfterOnePeriod) {
  MpcConfig c;
  c.climb_lag = 0.0;  // no lead: the plain first step
  TimeOptimalMpc mpc{c};
  const MpcOutput o = mpc.step(at_rest({0, 0, 2}));
  // From rest the vertical jerk limit rules the first period: v = j dt^2 / 2.
  EXPECT_NEAR(o.climb_rate, 0.5 * c.vertical.j_max * c.control_period * c.control_period, 1e-12);
  EXPECT_LT(TimeOptimalMpc{c}.step(at_rest({0, 0, -2})).climb_rate, 0.0);
}

TEST(Mpc, NonFiniteInputGivesLevelHover) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TimeOptimalMpc mpc{MpcConfig{}};
  for (int k = 0; k < 4; ++k) {
    MpcInput in = at_rest({1, 2, 3});
    if (k == 0) in.position.x() = nan;
    if (k == 1) in.velocity.z() = INFINITY;
    if (k == 2) in.goal.y() = nan;
    if (k == 3) in.goal_yaw = nan;
    const MpcOutput o = mpc.step(in);
    EXPECT_TRUE(o.hover);
    EXPECT_EQ(o.roll, 0.0);
    EXPECT_EQ(o.pitch, 0.0);
    EXPECT_EQ(o.climb_rate, 0.0);
    EXPECT_EQ(o.yaw_rate, 0.0);
  }
  EXPECT_EQ(mpc.hover_count(), 4);
}

TEST(Mpc, InvalidConfigIsAClearError) {
  MpcConfig c;
  c.vertical.a_min = 0.3;
  EXPECT_THROW(TimeOptimalMpc{c}, std::invalid_argument);
  c = MpcConfig{};
  c.control_period = 0.0;
  EXPECT_THROW(TimeOptimalMpc{c}, std::invalid_argument);
}

/// A closed loop: attitude (and climb rate) follow the command with a
/// first-order lag (tau = 0 is an ideal triple integrator: the commanded
/// acceleration is reached by a constant jerk over the period).
struct LoopResult {
  double final_error = 0.0;     ///< m, at the end
  double overshoot = 0.0;       ///< m, beyond the goal along the move direction
  double settle_time = 0.0;     ///< s, after which the error stays < 1 cm
  int sign_changes_near = 0;    ///< pitch command sign flips within 5 cm of the goal
  double max_speed = 0.0;       ///< m/s, horizontal
  double yaw_error = 0.0;       ///< rad, at the end
};

/// `latency`: the controller sees the state that many seconds late (the
/// pipeline's odometry and estimation delay).
LoopResult fly(const MpcConfig& c, const Eigen::Vector3d& goal, double goal_yaw, double tau, double seconds,
               double latency = 0.0) {
  TimeOptimalMpc mpc{c};
  struct Seen {
    Eigen::Vector3d p, v, a;
  };
  std::deque<Seen> seen;
  const double g = c.gravity, dt = c.control_period, h = dt / 20;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  double pitch = 0, roll = 0, vz = 0, yaw = 0;
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  LoopResult r;
  const Eigen::Vector3d dir = goal.normalized();
  double last_pitch = 0.0;
  for (double t = 0; t < seconds; t += dt) {
    seen.push_back({p, v, a});
    while (seen.size() > static_cast<size_t>(std::lround(latency / dt)) + 1) seen.pop_front();
    MpcInput in;
    in.position = seen.front().p;
    in.velocity = seen.front().v;
    in.acceleration = seen.front().a;
    in.yaw = yaw;
    in.goal = goal;
    in.goal_yaw = goal_yaw;
    const MpcOutput o = mpc.step(in);
    EXPECT_FALSE(o.hover);
    // Chattering: the tilt command flipping sign near the goal by more than
    // 1 mrad (about 1 cm/s^2, far below what a gust asks for).
    const double tilt = std::abs(o.pitch) > std::abs(o.roll) ? o.pitch : o.roll;
    if ((goal - p).norm() < 0.05 && tilt * last_pitch < 0.0 && std::abs(tilt) > 1e-3) ++r.sign_changes_near;
    if (std::abs(tilt) > 1e-3) last_pitch = tilt;
    for (int k = 0; k < 20; ++k) {  // the plant, integrated finer than the control period
      if (tau > 0.0) {
        pitch += (o.pitch - pitch) * h / tau;
        roll += (o.roll - roll) * h / tau;
        vz += (o.climb_rate - vz) * h / (1.5 * tau);  // 0.3 s for tau = 0.2, as the simulator
      } else {
        pitch += (o.pitch - pitch) / (20 - k);  // linear ramp of the angle over the period
        roll += (o.roll - roll) / (20 - k);
        vz += (o.climb_rate - vz) / (20 - k);
      }
      yaw += o.yaw_rate * h;
      const double af = g * std::tan(pitch), al = g * std::tan(roll);
      const Eigen::Vector3d a_new(std::cos(yaw) * af - std::sin(yaw) * al, std::sin(yaw) * af + std::cos(yaw) * al,
                                  (vz - v.z()) / h);
      v.head<2>() += 0.5 * (a.head<2>() + a_new.head<2>()) * h;
      p.head<2>() += v.head<2>() * h;
      p.z() += 0.5 * (v.z() + vz) * h;
      v.z() = vz;
      a = a_new;
    }
    if (std::getenv("MPC_TRACE"))
      std::printf("t %.2f p %.3f %.3f %.3f v %.3f %.3f %.3f a %.3f %.3f cmd pitch %.4f roll %.4f climb %.3f yawrate %.3f yaw %.3f T %.2f\n", t,
                  p.x(), p.y(), p.z(), v.x(), v.y(), v.z(), a.x(), a.y(), o.pitch, o.roll, o.climb_rate, o.yaw_rate, yaw, o.duration);
    r.max_speed = std::max(r.max_speed, v.head<2>().norm());
    r.overshoot = std::max(r.overshoot, (p - goal).dot(dir));
    if ((p - goal).norm() >= 0.01) r.settle_time = t + dt;
  }
  r.final_error = (p - goal).norm();
  r.yaw_error = std::abs(wrap_angle(goal_yaw - yaw));
  return r;
}

TEST(Mpc, LeadLooksAheadAlongTheTrajectory) {
  // With a lag to lead, the first command from rest is the acceleration the
  // trajectory has half a lag later: larger than the plain first step.
  MpcConfig plain;
  plain.attitude_lag = 0.0;
  const double a0 = TimeOptimalMpc{plain}.step(at_rest({3, 0, 0})).accel_cmd.x();
  const double a1 = TimeOptimalMpc{MpcConfig{}}.step(at_rest({3, 0, 0})).accel_cmd.x();
  EXPECT_NEAR(a0, plain.horizontal.j_max * plain.control_period, 1e-12);
  // From rest nothing was sent yet, so nothing is predicted: the lead is half the lag.
  EXPECT_NEAR(a1, plain.horizontal.j_max * (plain.control_period + 0.5 * MpcConfig{}.attitude_lag), 1e-12);
}

TEST(MpcClosedLoop, TripleIntegratorReachesTheGoalWithoutOvershoot) {
  MpcConfig c;
  c.attitude_lag = c.climb_lag = 0.0;  // nothing to compensate
  const LoopResult r = fly(c, {4.0, -3.0, 1.5}, 1.0, 0.0, 20.0);
  std::printf("ideal: error %.2g m, overshoot %.2g m, settle %.2f s, flips %d, speed %.2f\n", r.final_error,
              r.overshoot, r.settle_time, r.sign_changes_near, r.max_speed);
  EXPECT_LT(r.final_error, 1e-3);
  EXPECT_LT(r.overshoot, 1e-3);
  EXPECT_LE(r.sign_changes_near, 2);
  EXPECT_LT(r.settle_time, 6.0);
  EXPECT_LE(r.max_speed, std::sqrt(2.0) * c.horizontal.v_max + 1e-6);
  EXPECT_LT(r.yaw_error, 1e-3);
}

TEST(MpcClosedLoop, LaggedAttitudeReachesTheGoalWithoutOvershoot) {
  MpcConfig c;
  // Defaults: the lead for a 0.2 s attitude and 0.3 s climb lag, as the plant.
  const LoopResult r = fly(c, {4.0, 3.0, -1.0}, -2.0, 0.2, 25.0);
  std::printf("lag 0.2 s: error %.2g m, overshoot %.2g m, settle %.2f s, flips %d, speed %.2f\n", r.final_error,
              r.overshoot, r.settle_time, r.sign_changes_near, r.max_speed);
  EXPECT_LT(r.final_error, 0.005);
  EXPECT_LT(r.overshoot, 0.02);
  // Measured 3 flips over 19 s at the goal (950 steps); leading by the whole
  // lag instead of predicting half of it gave 56, continuous small chatter.
  EXPECT_LE(r.sign_changes_near, 10);
  EXPECT_LT(r.settle_time, 8.0);
}

TEST(MpcClosedLoop, LatencyIsPredictedAwayWithoutChatterOrOvershoot) {
  // The state arrives 0.2 s late (the pipeline's odometry and estimation):
  // fed the stale state, the time-optimal feedback overshoots and cycles;
  // predicted forward over the latency with the commands sent since, the
  // flight is the one without latency.
  MpcConfig c;
  c.latency = 0.2;
  const LoopResult r = fly(c, {4.0, 3.0, -1.0}, -2.0, 0.2, 25.0, 0.2);
  std::printf("latency 0.2 s, predicted: error %.2g m, overshoot %.2g m, settle %.2f s, flips %d\n", r.final_error,
              r.overshoot, r.settle_time, r.sign_changes_near);
  EXPECT_LT(r.final_error, 0.005);
  EXPECT_LT(r.overshoot, 0.02);
  // Measured 16 sporadic flips in 950 steps at the goal (the prediction is
  // exact only to the plant's sub-steps); chatter would be hundreds.
  EXPECT_LE(r.sign_changes_near, 30);
  EXPECT_LT(r.settle_time, 8.0);

  MpcConfig blind;  // the same latency, not predicted
  const LoopResult b = fly(blind, {4.0, 3.0, -1.0}, -2.0, 0.2, 25.0, 0.2);
  std::printf("latency 0.2 s, not predicted: error %.2g m, overshoot %.2g m, flips %d\n", b.final_error, b.overshoot,
              b.sign_changes_near);
  EXPECT_GT(b.overshoot + b.final_error, 10.0 * (r.overshoot + r.final_error));
}

TEST(MpcClosedLoop, SmoothingRemovesChatterFromANoisyEstimate) {
  // Estimate noise (1 cm, 2 cm/s) through the unbounded gain at the target
  // makes the tilt jump by about a degree per period; smoothed (and the
  // smoothing's lag led), the jumps shrink several times, without overshoot.
  auto jumps = [](double smoothing) {
    MpcConfig c;
    c.smoothing = smoothing;
    TimeOptimalMpc mpc{c};
    std::mt19937_64 rng(3);
    std::normal_distribution<double> N(0.0, 1.0);
    const double dt = c.control_period, tau = 0.2, g = c.gravity;
    Eigen::Vector2d p(0, 0), v(0, 0), tilt(0, 0);
    const Eigen::Vector2d goal(2.0, 1.0);
    double jump = 0.0, last = 0.0, overshoot = 0.0;
    int n = 0;
    for (double t = 0.0; t < 20.0; t += dt) {
      MpcInput in;
      in.position = Eigen::Vector3d(p.x() + 0.01 * N(rng), p.y() + 0.01 * N(rng), 0.0);
      in.velocity = Eigen::Vector3d(v.x() + 0.02 * N(rng), v.y() + 0.02 * N(rng), 0.0);
      in.acceleration = Eigen::Vector3d(g * std::tan(tilt.x()), g * std::tan(tilt.y()), 0.0);
      in.goal = Eigen::Vector3d(goal.x(), goal.y(), 0.0);
      const MpcOutput o = mpc.step(in);
      if (t > 8.0) {  // holding
        jump += std::abs(o.pitch - last);
        ++n;
      }
      last = o.pitch;
      tilt += (Eigen::Vector2d(o.pitch, o.roll) - tilt) * (1.0 - std::exp(-dt / tau));
      const Eigen::Vector2d a(g * std::tan(tilt.x()), g * std::tan(tilt.y()));
      p += v * dt + 0.5 * a * dt * dt;
      v += a * dt;
      overshoot = std::max(overshoot, (p - goal).dot(goal.normalized()));
    }
    std::printf("smoothing %.2f s: mean tilt jump %.4f rad, overshoot %.3f m\n", smoothing, jump / n, overshoot);
    EXPECT_LT(overshoot, 0.1);
    return jump / n;
  };
  const double raw = jumps(0.0), smooth = jumps(0.1);
  EXPECT_LT(smooth, 0.4 * raw);
  EXPECT_LT(smooth, 0.005);  // 0.3 deg per period
}

}  // namespace
}  // namespace kestrel::time_optimal
