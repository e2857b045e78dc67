// The MPC against a plant it does not model (issue 23, item 4): the
// simulator's rigid body, whose attitude and climb rate answer through a
// flight controller's cascade and motor lags, not the first-order lags
// (0.2 s, 0.3 s) the MPC's default config leads. The same flights against
// the simulator's lagged model, the MPC's own assumption, are the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "kestrel/sim/rigid_body.hpp"
#include "mpc.hpp"

namespace kestrel::time_optimal {
namespace {

using sim::MavConfig;
using sim::MavDynamics;
using sim::RigidBodyConfig;
using sim::RigidBodyDynamics;
using sim::VehicleDynamics;

constexpr double kPhysicsDt = 1.0 / 400;  // the simulator's default rate

struct Flight {
  double final_error = 0.0;  ///< m
  double overshoot = 0.0;    ///< m, beyond the goal along the move
  double settle_time = 0.0;  ///< s, after which the error stays < 2 cm
  int sign_flips_near = 0;   ///< tilt (or climb) command sign flips within 5 cm of the goal
  double max_speed = 0.0;    ///< m/s
  double yaw_error = 0.0;    ///< rad, at the end
  double yaw_swing = 0.0;    ///< rad, the largest yaw error over the flight's second half
  double tilt_swing = 0.0;   ///< rad, the largest tilt over the flight's second half
  double max_tilt = 0.0;     ///< rad, of the vehicle
};

void step_for(VehicleDynamics& m, const AttitudeCommand& c, double seconds) {
  for (int i = 0; i < int(std::round(seconds / kPhysicsDt)); ++i) m.step(c, kPhysicsDt, Vec3::Zero(), 0.0);
}

/// Takes off to about 2 m and hovers, then flies the MPC (default config) to
/// `offset` from the hover point and `goal_yaw`.
Flight fly(VehicleDynamics& m, const Eigen::Vector3d& offset, double goal_yaw, double seconds) {
  AttitudeCommand climb;
  climb.climb_rate = 1.0;
  step_for(m, climb, 1.7);
  climb.climb_rate = 0.0;
  step_for(m, climb, 8.0);
  const Eigen::Vector3d start = m.state().position, goal = start + offset, dir = offset.normalized();
  MpcConfig c;  // its lags: 0.2 s attitude, 0.3 s climb
  TimeOptimalMpc mpc{c};
  const int per_period = int(std::lround(c.control_period / kPhysicsDt));
  Flight f;
  double last = 0.0;
  for (double t = 0; t < seconds; t += c.control_period) {
    const sim::MavState& s = m.state();
    MpcInput in;
    in.position = s.position;
    in.velocity = s.velocity;
    in.acceleration = s.acceleration;
    in.yaw = s.yaw;
    in.goal = goal;
    in.goal_yaw = goal_yaw;
    const MpcOutput o = mpc.step(in);
    EXPECT_FALSE(o.hover);
    // Chatter: the dominant command flipping sign near the goal by more than
    // 1 mrad (or 1 mm/s of climb rate).
    const double u = std::abs(dir.z()) > 0.9 ? o.climb_rate : (std::abs(o.pitch) > std::abs(o.roll) ? o.pitch : o.roll);
    if ((goal - s.position).norm() < 0.05 && u * last < 0.0 && std::abs(u) > 1e-3) ++f.sign_flips_near;
    if (std::abs(u) > 1e-3) last = u;
    AttitudeCommand cmd;
    cmd.roll = o.roll;
    cmd.pitch = o.pitch;
    cmd.climb_rate = o.climb_rate;
    cmd.yaw_rate = o.yaw_rate;
    for (int k = 0; k < per_period; ++k) m.step(cmd, kPhysicsDt, Vec3::Zero(), 0.0);
    const sim::MavState& n = m.state();
    if (std::getenv("MPC_TRACE"))
      std::printf("t %.2f p %.3f %.3f %.3f v %.3f %.3f %.3f cmd pitch %.4f roll %.4f climb %.3f | pitch %.4f roll %.4f\n",
                  t, n.position.x() - start.x(), n.position.y() - start.y(), n.position.z() - start.z(), n.velocity.x(),
                  n.velocity.y(), n.velocity.z(), o.pitch, o.roll, o.climb_rate, n.pitch, n.roll);
    f.max_speed = std::max(f.max_speed, n.velocity.norm());
    f.max_tilt = std::max(f.max_tilt, std::hypot(n.roll, n.pitch));
    f.overshoot = std::max(f.overshoot, (n.position - goal).dot(dir));
    if ((n.position - goal).norm() >= 0.02) f.settle_time = t + c.control_period;
    if (t > 0.5 * seconds) {
      f.yaw_swing = std::max(f.yaw_swing, std::abs(wrap_angle(goal_yaw - n.yaw)));
      f.tilt_swing = std::max(f.tilt_swing, std::hypot(n.roll, n.pitch));
    }
  }
  f.final_error = (m.state().position - goal).norm();
  f.yaw_error = std::abs(wrap_angle(goal_yaw - m.state().yaw));
  return f;
}

void print(const char* what, const Flight& f) {
  std::printf("%s: error %.3g m, overshoot %.3g m, settle %.2f s, flips %d, speed %.2f m/s, tilt %.3f rad; "
              "second half: tilt up to %.4f rad, yaw error up to %.4f rad\n",
              what, f.final_error, f.overshoot, f.settle_time, f.sign_flips_near, f.max_speed, f.max_tilt, f.tilt_swing,
              f.yaw_swing);
}

Flight fly_rigid(const Eigen::Vector3d& offset, double goal_yaw, double seconds, const RigidBodyConfig& body = {}) {
  RigidBodyDynamics m(MavConfig{}, body);
  m.reset(Pose{});
  return fly(m, offset, goal_yaw, seconds);
}

Flight fly_lagged(const Eigen::Vector3d& offset, double goal_yaw, double seconds) {
  MavDynamics m{MavConfig{}};
  m.reset(Pose{});
  return fly(m, offset, goal_yaw, seconds);
}

/// The flight on both plants, printed; the rigid body's returned.
Flight compare(const std::string& what, const Eigen::Vector3d& offset, double goal_yaw, double seconds) {
  print(("lagged plant, " + what).c_str(), fly_lagged(offset, goal_yaw, seconds));
  const Flight f = fly_rigid(offset, goal_yaw, seconds);
  print(("rigid body, " + what).c_str(), f);
  return f;
}

/// At the goal, without overshoot or chatter. Measured: errors of 0.2-1.2 mm,
/// overshoots of 3.6-9.5 mm, settled in 5.3 s, at most 8 flips.
void expect_clean(const Flight& f) {
  EXPECT_LT(f.final_error, 0.005);
  EXPECT_LT(f.overshoot, 0.02);
  EXPECT_LE(f.sign_flips_near, 10);
  EXPECT_LT(f.settle_time, 8.0);
}

}  // namespace

TEST(MpcRigidBody, FourMetreStepWithoutOvershootOrChatter) {
  expect_clean(compare("4 m step", {4, 0, 0}, 0.0, 20.0));
}

TEST(MpcRigidBody, DiagonalMoveWithTurnAndDescent) {
  const Flight f = compare("diagonal", {4, 3, -1}, -2.0, 25.0);
  expect_clean(f);
  // The yaw does not settle: the MPC's yaw is a time-optimal feedback that
  // takes its own last command for the yaw rate, and the flight controller's
  // yaw loop answers in about 0.2 s (the lagged model's 0.1 s lag it
  // tolerates). Measured: a limit cycle of +-0.0185 rad, period about 2 s;
  // +-0.085 rad with PX4's default yaw-rate gain (6 1/s). Bounded here so
  // that a worse one shows; issue 23 keeps it open.
  EXPECT_LT(f.yaw_swing, 0.03);
}

TEST(MpcRigidBody, ClimbWithoutOvershootOrChatter) { expect_clean(compare("3 m climb", {0, 0, 3}, 0.0, 15.0)); }

TEST(MpcRigidBody, ASlowerRateLoopMakesASmallBoundedLimitCycle) {
  // The MPC's margin against the attitude loop's inner dynamics: with the
  // rate loop at PX4's default gain carried over to this airframe (18 1/s,
  // rate_i 24) and 0.04 s motors it flies the step as well but then cycles
  // at the goal (measured: 63 command flips, the vehicle's tilt up to
  // 0.007 rad in the second half, the command's swing growing to +-0.014 rad
  // at about 1.2 Hz and staying there over 80 s, the position within 1 mm,
  // the speed within 5 mm/s); with 0.03 s motors, or a 22 1/s rate
  // loop, it holds still. Documented, and bounded so that a worse one shows.
  RigidBodyConfig slow;
  slow.rate_p = Vec3(18, 18, 12);
  slow.rate_i = Vec3(24, 24, 6);
  const Flight f = fly_rigid({4, 0, 0}, 0.0, 20.0, slow);
  print("rigid body, PX4-default rate loop, 4 m step", f);
  EXPECT_LT(f.final_error, 0.005);
  EXPECT_LT(f.overshoot, 0.05);
  EXPECT_LT(f.tilt_swing, 0.02);
}

}  // namespace kestrel::time_optimal
