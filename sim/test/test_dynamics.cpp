// MAV dynamics: lags, limits, tilt-to-acceleration, drag, wind, ground contact.
#include <gtest/gtest.h>

#include <cmath>

#include "flight_steps.hpp"
#include "kestrel/sim/dynamics.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

using test::climb;
using test::kDt;
using test::run;

MavDynamics hovering(const MavConfig& cfg = {}) {
  MavDynamics m(cfg);
  m.reset(Pose{});
  run(m, climb(1.0), 2.0);
  run(m, climb(0.0), 3.0);
  return m;
}

}  // namespace

TEST(Dynamics, RestsOnItsGearAndTakesOff) {
  MavDynamics m{MavConfig{}};
  test::expect_rests_on_the_gear(m, 0.3);
  test::expect_takes_off(m, 0.01, 2.5);
}

TEST(Dynamics, HoverHoldsAltitudeAndPosition) {
  MavDynamics m = hovering();
  const Vec3 p0 = m.state().position;
  run(m, climb(0.0), 10.0);
  EXPECT_NEAR((m.state().position - p0).norm(), 0.0, 0.01);
  EXPECT_NEAR(m.state().acceleration.norm(), 0.0, 1e-3);
}

TEST(Dynamics, PitchFollowsAFirstOrderLag) {
  MavDynamics m = hovering();
  AttitudeCommand c;
  c.pitch = 0.1;
  const double tau = m.config().attitude_tau;
  run(m, c, tau);
  EXPECT_NEAR(m.state().pitch, 0.1 * (1 - std::exp(-1.0)), 1e-4);
  run(m, c, 4 * tau);
  EXPECT_NEAR(m.state().pitch, 0.1 * (1 - std::exp(-5.0)), 1e-4);
}

TEST(Dynamics, PitchStepGivesTiltAccelerationAfterTheLag) {
  // With the altitude held, thrust T cos(pitch) = g, so the forward
  // acceleration is g tan(pitch) less drag at the current air speed.
  MavConfig cfg;
  MavDynamics m = hovering(cfg);
  AttitudeCommand c;
  c.pitch = 0.15;
  run(m, c, 1.0);  // five time constants
  const MavState& s = m.state();
  const double v = s.velocity.x();
  const double expect = kGravity * std::tan(s.pitch) - cfg.drag_linear * v - cfg.drag_quadratic * v * v;
  EXPECT_NEAR(s.acceleration.x(), expect, 0.03 * expect);
  EXPECT_GT(s.acceleration.x(), 0.9 * kGravity * std::tan(0.15) - 0.2);
  EXPECT_NEAR(s.acceleration.y(), 0.0, 1e-6);
  EXPECT_NEAR(s.velocity.z(), 0.0, 0.02);
}

TEST(Dynamics, PositiveRollAcceleratesToTheLeft) {
  // The project's convention (framework testbed, controllers): +roll -> +y.
  MavDynamics m = hovering();
  AttitudeCommand c;
  c.roll = 0.1;
  run(m, c, 1.0);
  EXPECT_GT(m.state().velocity.y(), 0.3);
  EXPECT_NEAR(m.state().roll, -0.1 * (1 - std::exp(-5.0)), 1e-4);  // physical Euler roll about +x
  // With the vehicle turned to face +y, the same command pushes it to -x.
  MavDynamics t = hovering();
  AttitudeCommand turn;
  turn.yaw_rate = M_PI / 2 / 2.0;
  run(t, turn, 2.0 + 0.5);  // the yaw-rate lag costs ~0.1 s of turning
  run(t, climb(0.0), 1.0);
  const double yaw = t.state().yaw;
  run(t, c, 1.0);
  const Vec3 v = t.state().velocity;
  EXPECT_GT(-std::sin(yaw) * v.x() + std::cos(yaw) * v.y(), 0.3);  // left of the heading
}

TEST(Dynamics, TiltIsLimited) {
  MavConfig cfg;
  MavDynamics m = hovering(cfg);
  AttitudeCommand c;
  c.pitch = 1.2;
  c.roll = 0.5;
  run(m, c, 2.0);
  EXPECT_NEAR(std::hypot(m.state().roll, m.state().pitch), cfg.max_tilt, 1e-3);
}

TEST(Dynamics, DragBoundsTheSpeed) {
  MavConfig cfg;
  MavDynamics m = hovering(cfg);
  AttitudeCommand c;
  c.pitch = 0.2;
  run(m, c, 60.0);
  const double v = m.state().velocity.x();
  // Terminal speed: c1 v + c2 v^2 = g tan(pitch).
  const double g = kGravity * std::tan(0.2);
  const double vt = (-cfg.drag_linear + std::sqrt(cfg.drag_linear * cfg.drag_linear + 4 * cfg.drag_quadratic * g)) /
                    (2 * cfg.drag_quadratic);
  EXPECT_NEAR(v, vt, 0.02 * vt);
}

TEST(Dynamics, WindCarriesALevelVehicleDownwind) {
  MavDynamics m = hovering();
  run(m, climb(0.0), 120.0, Vec3(3, 0, 0));
  EXPECT_NEAR(m.state().velocity.x(), 3.0, 0.05);
}

TEST(Dynamics, YawRateAndClimbRateAreLimited) {
  MavConfig cfg;
  MavDynamics m = hovering(cfg);
  AttitudeCommand c;
  c.yaw_rate = 10.0;
  c.climb_rate = 20.0;
  run(m, c, 2.0);
  EXPECT_NEAR(m.state().yaw_rate, cfg.max_yaw_rate, 1e-3);
  EXPECT_NEAR(m.state().velocity.z(), cfg.max_climb, 0.02);
  EXPECT_NEAR(m.state().angular_velocity.z(), cfg.max_yaw_rate, 1e-3);
  c.climb_rate = -20.0;
  run(m, c, 2.0);
  EXPECT_NEAR(m.state().velocity.z(), -cfg.max_descent, 0.05);
}

TEST(Dynamics, LandsAndStaysDown) {
  MavDynamics m = hovering();
  run(m, climb(-1.0), 6.0);
  EXPECT_TRUE(m.state().on_ground);
  EXPECT_NEAR(m.state().position.z(), m.config().gear_height, 1e-9);
  EXPECT_EQ(m.state().velocity.norm(), 0.0);
}

TEST(Dynamics, DisarmedItFalls) {
  MavDynamics m = hovering();
  AttitudeCommand c;
  c.armed = false;
  run(m, c, 0.3);
  EXPECT_NEAR(m.state().acceleration.z(), -kGravity, 0.5);
  run(m, c, 3.0);
  EXPECT_TRUE(m.state().on_ground);
}

TEST(Dynamics, ConfigIsChecked) {
  MavConfig c;
  c.max_thrust = 5.0;
  EXPECT_THROW(MavDynamics{c}, std::invalid_argument);
  c = {};
  c.attitude_tau = 0;
  EXPECT_THROW(MavDynamics{c}, std::invalid_argument);
  MavDynamics m{MavConfig{}};
  EXPECT_THROW(m.step(AttitudeCommand{}, 0.0, Vec3::Zero(), 0.0), std::invalid_argument);
}

TEST(Wind, GustsHaveTheConfiguredSigma) {
  WindConfig c;
  c.mean = Vec3(2, 0, 0);
  c.gust_sigma = 1.0;
  c.gust_tau = 1.0;
  WindModel w(c);
  std::mt19937_64 rng(3);
  double sum = 0, sum2 = 0;
  const int n = 400 * 2000;
  for (int i = 0; i < n; ++i) {
    const double x = w.step(kDt, rng).y();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.1);
  EXPECT_NEAR(std::sqrt(sum2 / n), 1.0, 0.1);
}
