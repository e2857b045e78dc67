// The rigid-body model: hover equilibrium, the attitude step response (and
// how it differs from the lagged model's), climb and yaw rate, the command
// signs, motor saturation, disarming, the configuration's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "flight_steps.hpp"
#include "kestrel/sim/rigid_body.hpp"
#include "kestrel/sim/simulator.hpp"
#include "kestrel/sim/world.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

using test::climb;
using test::kDt;
using test::run;

RigidBodyDynamics hovering(const RigidBodyConfig& body = {}) {
  RigidBodyDynamics m(MavConfig{}, body);
  m.reset(Pose{});
  run(m, climb(1.0), 2.0);
  run(m, climb(0.0), 6.0);  // the climb integrator takes out the hover-thrust error
  return m;
}

/// A step response's figures, from samples every kDt.
struct Step {
  double rise = 0.0;       ///< s, 10 % to 90 %
  double overshoot = 0.0;  ///< fraction of the step
  double settle = 0.0;     ///< s, after which it stays within 2 %
  double at_tau = 0.0;     ///< fraction reached after 0.2 s (the lagged model: 63 %)
};

Step measure(const std::vector<double>& y, double target) {
  Step s;
  double t10 = -1, t90 = -1;
  for (size_t i = 0; i < y.size(); ++i) {
    const double t = (i + 1) * kDt, f = y[i] / target;
    if (t10 < 0 && f >= 0.1) t10 = t;
    if (t90 < 0 && f >= 0.9) t90 = t;
    s.overshoot = std::max(s.overshoot, f - 1.0);
    if (std::abs(f - 1.0) > 0.02) s.settle = t;
    if (std::abs(t - 0.2) < 0.5 * kDt) s.at_tau = f;
  }
  s.rise = t90 - t10;
  return s;
}

/// The pitch response to a 0.1 rad step from hover, each model's.
std::vector<double> pitch_step(VehicleDynamics& m, double seconds) {
  AttitudeCommand c;
  c.pitch = 0.1;
  std::vector<double> y;
  for (int i = 0; i < int(std::round(seconds / kDt)); ++i) {
    m.step(c, kDt, Vec3::Zero(), 0.0);
    y.push_back(m.state().pitch);
  }
  return y;
}

}  // namespace

TEST(RigidBody, RestsOnItsGearAndTakesOff) {
  RigidBodyDynamics m(MavConfig{}, RigidBodyConfig{});
  test::expect_rests_on_the_gear(m, 0.3);
  for (double w : m.rotor_speeds()) EXPECT_EQ(w, m.config().rotor_idle_speed);
  // The climb loop's PI (PX4's gains) has a slow mode at about 0.6 rad/s
  // that also takes out the hover-thrust error: measured 1.067 m/s at 3 s.
  test::expect_takes_off(m, 0.1, 2.3);
}

TEST(RigidBody, HoverIsAnEquilibrium) {
  RigidBodyDynamics m = hovering();
  const Vec3 p0 = m.state().position;
  run(m, climb(0.0), 10.0);
  const MavState& s = m.state();
  std::printf("hover: drift %.2g m, roll %.2g pitch %.2g rad, acc %.2g m/s^2\n", (s.position - p0).norm(), s.roll,
              s.pitch, s.acceleration.norm());
  EXPECT_LT((s.position - p0).norm(), 0.01);
  EXPECT_LT(std::abs(s.roll) + std::abs(s.pitch), 1e-6);
  EXPECT_LT(s.acceleration.norm(), 1e-4);
  // Equal rotor speeds whose thrust carries the weight, no net torque.
  const RigidBodyConfig& c = m.config();
  const double w_hover = std::sqrt(c.mass * kGravity / 4 / c.k_f());
  for (double w : m.rotor_speeds()) EXPECT_NEAR(w, w_hover, 1e-3);
  EXPECT_NEAR(m.wrench().thrust, c.mass * kGravity, 1e-4 * c.mass * kGravity);
  EXPECT_LT(m.wrench().torque.norm(), 1e-6);
}

TEST(RigidBody, PitchStepSettlesAndIsNotTheLaggedModelsFirstOrderLag) {
  RigidBodyDynamics rigid = hovering();
  MavDynamics lagged{MavConfig{}};
  lagged.reset(Pose{});
  run(lagged, climb(1.0), 2.0);
  run(lagged, climb(0.0), 3.0);
  const std::vector<double> yr = pitch_step(rigid, 2.0), yl = pitch_step(lagged, 2.0);
  const Step r = measure(yr, 0.1), l = measure(yl, 0.1);
  double gap = 0.0;
  for (size_t i = 0; i < yr.size(); ++i) gap = std::max(gap, std::abs(yr[i] - yl[i]) / 0.1);
  std::printf("pitch step 0.1 rad: rigid rise %.3f s, overshoot %.1f %%, settle %.3f s, %.0f %% at 0.2 s; "
              "lagged rise %.3f s, overshoot %.1f %%, settle %.3f s, %.0f %% at 0.2 s; largest gap %.0f %% of the step\n",
              r.rise, 100 * r.overshoot, r.settle, 100 * r.at_tau, l.rise, 100 * l.overshoot, l.settle, 100 * l.at_tau,
              100 * gap);
  EXPECT_NEAR(yr.back(), 0.1, 1e-3);
  EXPECT_LT(r.overshoot, 0.05);
  EXPECT_LT(r.settle, 1.0);
  EXPECT_GT(r.rise, 0.05);
  // The mismatch the MPC meets: a first-order lag rises at once, the cascade
  // of loops and motor lags starts slowly, then catches up.
  EXPECT_GT(gap, 0.15);
  EXPECT_NEAR(l.at_tau, 1 - std::exp(-1.0), 0.01);
}

TEST(RigidBody, ClimbRateAndYawRateTrack) {
  // PI loops with PX4's integral-to-proportional ratio (0.5 1/s): within
  // 10 % after 2 s (measured 2.099 m/s, 0.934 rad/s), the slow tail gone
  // after 6 s.
  RigidBodyDynamics m = hovering();
  AttitudeCommand c;
  c.climb_rate = 2.0;
  run(m, c, 2.0);
  const double vz2 = m.state().velocity.z();
  run(m, c, 4.0);
  const double vz6 = m.state().velocity.z();
  c.climb_rate = 0.0;
  c.yaw_rate = 1.0;
  run(m, c, 2.0);
  const double r2 = m.state().yaw_rate;
  run(m, c, 4.0);
  const double r6 = m.state().yaw_rate;
  std::printf("climb 2 m/s: %.3f after 2 s, %.3f after 6 s; yaw rate 1 rad/s: %.3f, %.3f\n", vz2, vz6, r2, r6);
  EXPECT_NEAR(vz2, 2.0, 0.1);
  EXPECT_NEAR(vz6, 2.0, 0.02);
  EXPECT_NEAR(r2, 1.0, 0.1);
  EXPECT_NEAR(r6, 1.0, 0.01);
  EXPECT_NEAR(m.state().angular_velocity.z(), 1.0, 0.01);
  EXPECT_NEAR(m.state().velocity.z(), 0.0, 0.02);
  EXPECT_LT(std::hypot(m.state().roll, m.state().pitch), 1e-3);
  c.yaw_rate = 0.0;
  c.climb_rate = -1.5;
  run(m, c, 6.0);
  EXPECT_NEAR(m.state().velocity.z(), -1.5, 0.03);
}

TEST(RigidBody, PositivePitchAcceleratesForwardAndPositiveRollLeft) {
  // The project's convention, as the lagged model (test_dynamics.cpp).
  RigidBodyDynamics m = hovering();
  AttitudeCommand c;
  c.pitch = 0.1;
  run(m, c, 1.0);
  EXPECT_GT(m.state().velocity.x(), 0.3);
  EXPECT_NEAR(m.state().velocity.y(), 0.0, 1e-3);
  EXPECT_NEAR(m.state().pitch, 0.1, 2e-3);
  RigidBodyDynamics r = hovering();
  c = AttitudeCommand{};
  c.roll = 0.1;
  run(r, c, 1.0);
  EXPECT_GT(r.state().velocity.y(), 0.3);
  EXPECT_NEAR(r.state().velocity.x(), 0.0, 1e-3);
  EXPECT_NEAR(r.state().roll, -0.1, 2e-3);  // physical Euler roll about +x
  // Turned to face +y, the same roll pushes it to -x (left of the heading).
  RigidBodyDynamics t = hovering();
  AttitudeCommand turn;
  turn.yaw_rate = M_PI / 2 / 2.0;
  run(t, turn, 2.0);
  run(t, climb(0.0), 2.0);
  EXPECT_NEAR(t.state().yaw, M_PI / 2, 0.1);
  const double yaw = t.state().yaw;
  run(t, c, 1.0);
  const Vec3 v = t.state().velocity;
  EXPECT_GT(-std::sin(yaw) * v.x() + std::cos(yaw) * v.y(), 0.3);
}

TEST(RigidBody, SaturatedRotorsKeepTheAttitude) {
  // Everything at once beyond the limits: full climb, full tilt, full yaw
  // rate. The mixer gives up yaw and collective before roll and pitch.
  MavConfig limits;
  RigidBodyDynamics m = hovering();
  AttitudeCommand c;
  c.pitch = 1.2;
  c.roll = -0.8;
  c.climb_rate = 20.0;
  c.yaw_rate = 10.0;
  double worst_tilt = 0.0;
  bool saturated = false;
  for (int i = 0; i < 800; ++i) {
    m.step(c, kDt, Vec3::Zero(), 0.0);
    const MavState& s = m.state();
    ASSERT_TRUE(s.position.allFinite() && s.velocity.allFinite() && s.angular_velocity.allFinite());
    worst_tilt = std::max(worst_tilt, std::acos(std::clamp(m.attitude().toRotationMatrix()(2, 2), -1.0, 1.0)));
    for (double w : m.rotor_speeds()) {
      EXPECT_LE(w, m.config().rotor_max_speed + 1e-9);
      saturated |= w > m.config().rotor_max_speed - 1.0;
    }
  }
  std::printf("saturated: worst tilt %.3f rad (limit %.3f), climb %.2f m/s\n", worst_tilt, limits.max_tilt,
              m.state().velocity.z());
  EXPECT_TRUE(saturated);
  // A full-tilt step, under the body-rate limit and the saturated rotors,
  // overshoots a little (measured 0.551 rad against the 0.524 limit).
  EXPECT_LT(worst_tilt, limits.max_tilt + 0.1);
  // Back to level hover.
  run(m, climb(0.0), 6.0);
  EXPECT_LT(std::hypot(m.state().roll, m.state().pitch), 1e-3);
  EXPECT_NEAR(m.state().velocity.z(), 0.0, 0.05);
}

TEST(RigidBody, MixerKeepsTiltBeforeYawAndThrust) {
  const RigidBodyConfig c;
  const QuadMixer mixer(c);
  Wrench want;
  want.thrust = 4 * c.rotor_max_thrust;  // more than it can give with any torque
  want.torque = Vec3(3.0, -2.0, 5.0);
  const Wrench got = mixer.wrench(mixer.speeds(want));
  EXPECT_NEAR(got.torque.x(), 3.0, 1e-6);
  EXPECT_NEAR(got.torque.y(), -2.0, 1e-6);
  EXPECT_LT(got.thrust, want.thrust);
  EXPECT_LT(std::abs(got.torque.z()), 5.0);
  // Within range, exact.
  want.thrust = c.mass * kGravity;
  want.torque = Vec3(0.2, 0.1, -0.1);
  const Wrench exact = mixer.wrench(mixer.speeds(want));
  EXPECT_NEAR(exact.thrust, want.thrust, 1e-9);
  EXPECT_LT((exact.torque - want.torque).norm(), 1e-9);
  // The rotors' layout: a positive x torque (roll right side down) comes
  // from the left rotors pushing harder.
  want.torque = Vec3(0.5, 0, 0);
  const RotorSpeeds w = mixer.speeds(want);
  for (int i = 0; i < 4; ++i) {
    if (mixer.position(i).y() > 0) {
      EXPECT_GT(w[i], std::sqrt(want.thrust / 4 / c.k_f()));
    }
  }
}

TEST(RigidBody, DisarmedItFallsAndRestsOnTheGear) {
  RigidBodyDynamics m = hovering();
  AttitudeCommand c;
  c.armed = false;
  run(m, c, 0.3);  // the rotors spin down over a few motor time constants
  EXPECT_NEAR(m.state().acceleration.z(), -kGravity, 0.5);
  run(m, c, 3.0);
  EXPECT_TRUE(m.state().on_ground);
  EXPECT_NEAR(m.state().position.z(), MavConfig{}.gear_height, 1e-9);
  EXPECT_EQ(m.state().velocity.norm(), 0.0);
  EXPECT_EQ(m.state().roll, 0.0);
  EXPECT_EQ(m.state().pitch, 0.0);
}

TEST(RigidBody, LandsAndStaysDown) {
  RigidBodyDynamics m = hovering();
  run(m, climb(-1.0), 6.0);
  EXPECT_TRUE(m.state().on_ground);
  run(m, climb(0.0), 2.0);
  EXPECT_TRUE(m.state().on_ground);
  EXPECT_NEAR(m.state().position.z(), MavConfig{}.gear_height, 1e-9);
}

TEST(RigidBody, WindCarriesALevelVehicleDownwind) {
  RigidBodyDynamics m = hovering();
  run(m, climb(0.0), 120.0, Vec3(3, 0, 0));
  EXPECT_NEAR(m.state().velocity.x(), 3.0, 0.05);
}

TEST(RigidBody, ConfigErrorsNameTheParameter) {
  auto message = [](const RigidBodyConfig& c) {
    try {
      RigidBodyDynamics m(MavConfig{}, c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  RigidBodyConfig c;
  c.mass = 0;
  EXPECT_NE(message(c).find("rigid_mass"), std::string::npos);
  c = {};
  c.mass = 12.0;  // too heavy for its rotors
  EXPECT_NE(message(c).find("rigid_rotor_max_thrust"), std::string::npos);
  c = {};
  c.inertia.y() = -1;
  EXPECT_NE(message(c).find("rigid_inertia"), std::string::npos);
  c = {};
  c.motor_tau = 0;
  EXPECT_NE(message(c).find("rigid_motor_tau"), std::string::npos);
  RigidBodyDynamics m(MavConfig{}, RigidBodyConfig{});
  EXPECT_THROW(m.step(AttitudeCommand{}, 0.0, Vec3::Zero(), 0.0), std::invalid_argument);
}

TEST(RigidBody, FliesInTheSimulatorWithItsSensors) {
  WorldSpec w;
  w.name = "open";
  w.boxes.push_back({Vec3(30, 0, 3), Vec3(0.2, 20, 6), 0.0});
  SimConfig c;
  c.dynamics = DynamicsModel::RigidBody;
  Simulator sim(std::make_shared<World>(w), c);
  EXPECT_NE(dynamic_cast<const RigidBodyDynamics*>(&sim.dynamics()), nullptr);
  std::vector<ImuSample> imu;
  sim.advance(1.0, {}, [&](const ImuSample& m) { imu.push_back(m); });
  EXPECT_TRUE(sim.mav_state().on_ground);
  sim.command(climb(1.0));
  sim.advance(4.0, {}, [&](const ImuSample& m) { imu.push_back(m); });
  EXPECT_GT(sim.truth().pose.position.z(), 2.0);
  // Hovering, the accelerometer reads the gravity reaction along body z.
  sim.command(climb(0.0));
  imu.clear();
  sim.advance(12.0, {}, [&](const ImuSample& m) { imu.push_back(m); });
  ASSERT_FALSE(imu.empty());
  EXPECT_NEAR(imu.back().specific_force.z(), kGravity, 0.2);
  EXPECT_EQ(sim.collisions(), 0);
  c.rigid_body.mass = -1;
  EXPECT_THROW(Simulator(std::make_shared<World>(w), c), std::invalid_argument);
}
