#pragma once
// Shared by the dynamics tests: commands and fixed-step runs of either model.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/sim/dynamics.hpp"

namespace kestrel::sim::test {

constexpr double kDt = 1.0 / 400;  // the simulator's default physics rate

inline AttitudeCommand climb(double rate) {
  AttitudeCommand c;
  c.climb_rate = rate;
  return c;
}

/// `seconds` of steps of kDt under `c` over flat ground at z = 0.
inline void run(VehicleDynamics& m, const AttitudeCommand& c, double seconds, const Vec3& wind = Vec3::Zero()) {
  const int n = int(std::round(seconds / kDt));
  for (int i = 0; i < n; ++i) m.step(c, kDt, wind, 0.0);
}

/// Reset onto flat ground and a second without a climb command: the vehicle
/// stays on its gear.
inline void expect_rests_on_the_gear(VehicleDynamics& m, double gear_height) {
  m.reset(Pose{});
  run(m, climb(0.0), 1.0);
  EXPECT_TRUE(m.state().on_ground);
  EXPECT_NEAR(m.state().position.z(), gear_height, 1e-12);
}

/// Three seconds of a 1 m/s climb from the gear: airborne, at the climb rate
/// within `rate_tolerance`, above `min_height`.
inline void expect_takes_off(VehicleDynamics& m, double rate_tolerance, double min_height) {
  run(m, climb(1.0), 3.0);
  EXPECT_FALSE(m.state().on_ground);
  EXPECT_NEAR(m.state().velocity.z(), 1.0, rate_tolerance);
  EXPECT_GT(m.state().position.z(), min_height);
}

}  // namespace kestrel::sim::test
