// The flight loop's land detector (a private header of the framework): a
// landing ends a second after the estimate is low and slow, or two seconds
// after a commanded descent stalls near the ground although the height
// estimate has drifted up; never in the air.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "land_detector.hpp"

using kestrel::LandDetector;

namespace {

constexpr double kStep = 0.02;  // the 50 Hz controller
constexpr double kStart = 0.3;  // start height (the vehicle's resting height)

/// Descends at `speed` from z0 until the (estimated) height reaches `floor`,
/// then sits there; returns the time the detector first says landed, or -1.
/// `ground`: the top of what the map has under the vehicle (NaN: nothing).
double landing_time(LandDetector* d, double z0, double floor, double speed, double duration, bool landing = true,
                    double ground = std::numeric_limits<double>::quiet_NaN()) {
  double z = z0;
  for (double t = 0.0; t < duration; t += kStep) {
    const double vz = z > floor ? -speed : 0.0;
    if (d->update(t, landing, z, kStart, vz, ground)) return t;
    z = std::max(floor, z + vz * kStep);
  }
  return -1.0;
}

}  // namespace

TEST(LandDetector, ALowSlowEstimateLandsAfterASecond) {
  LandDetector d(LandDetector::Config{}, 0.5);
  const double touchdown = (2.0 - kStart) / 0.5;
  const double t = landing_time(&d, 2.0, kStart, 0.5, 10.0);
  ASSERT_GT(t, 0.0) << "never landed";
  EXPECT_NEAR(t - touchdown, 1.0, 0.1) << "the low rule (1 s) should end a normal landing, before the stall rule (2 s)";
}

// The estimate sits 0.17 m above the start height on the ground (the
// campaign's outdoor_passage seed 58): not low, but the descent stalled.
TEST(LandDetector, AStalledDescentLandsDespiteAHeightEstimateDriftedUp) {
  LandDetector d(LandDetector::Config{}, 0.5);
  const double floor = kStart + 0.17;
  const double touchdown = (2.0 - floor) / 0.5;
  const double t = landing_time(&d, 2.0, floor, 0.5, 10.0);
  ASSERT_GT(t, 0.0) << "the vehicle on the ground with a drifted height estimate was never seen landed";
  EXPECT_NEAR(t - touchdown, 2.0, 0.1);
}

TEST(LandDetector, AStallOnTheMappedGroundLandsFarAboveTheStartHeight) {
  // Seed 45 of the tunnel probe: at the goal the estimate stood 0.75 m above
  // the start height on the ground, and the map, built in the same drifted
  // frame, had the floor 0.3 m under it.
  const double floor = kStart + 0.75;
  const double touchdown = (2.5 - floor) / 0.5;
  LandDetector by_map(LandDetector::Config{}, 0.5);
  const double t = landing_time(&by_map, 2.5, floor, 0.5, 10.0, true, floor - 0.3);
  ASSERT_GT(t, 0.0) << "on the mapped floor, the vehicle was never seen landed";
  EXPECT_NEAR(t - touchdown, 2.0, 0.1);
  // Without the map's floor that is a stall at altitude: no.
  LandDetector blind(LandDetector::Config{}, 0.5);
  EXPECT_LT(landing_time(&blind, 2.5, floor, 0.5, 10.0), 0.0);
  // A stall 1 m above what the map has below (a blocked descent): no.
  LandDetector blocked(LandDetector::Config{}, 0.5);
  EXPECT_LT(landing_time(&blocked, 2.5, floor, 0.5, 10.0, true, floor - 1.0), 0.0);
}

TEST(LandDetector, NeverLandsInTheAir) {
  // A descent that stalls 1 m up (blocked, or the estimate stuck high): no.
  LandDetector high(LandDetector::Config{}, 0.5);
  EXPECT_LT(landing_time(&high, 2.0, kStart + 1.0, 0.5, 20.0), 0.0);
  // Still descending through the band at the commanded speed: no.
  LandDetector moving(LandDetector::Config{}, 0.5);
  EXPECT_LT(landing_time(&moving, 2.0, -100.0, 0.5, 4.0), 0.0);
  // Low and still, but no descent commanded (before take-off, or hovering low): no.
  LandDetector idle(LandDetector::Config{}, 0.5);
  EXPECT_LT(landing_time(&idle, kStart, kStart, 0.5, 10.0, false), 0.0);
}

TEST(LandDetector, ASlowCommandedDescentIsNotAStall) {
  // At land_speed 0.1 m/s the stall threshold drops to 0.03 m/s: the descent
  // itself through the band does not count, only its end on the ground.
  LandDetector d(LandDetector::Config{}, 0.1);
  const double floor = kStart + 0.3;
  const double touchdown = (1.0 - floor) / 0.1;
  const double t = landing_time(&d, 1.0, floor, 0.1, 20.0);
  ASSERT_GT(t, 0.0);
  EXPECT_NEAR(t - touchdown, 2.0, 0.1);
}

TEST(LandDetector, LeavingTheLandingStartsOver) {
  LandDetector d(LandDetector::Config{}, 0.5);
  double t = 0.0;
  for (; t < 0.9; t += kStep) EXPECT_FALSE(d.update(t, true, kStart, kStart, 0.0));
  EXPECT_FALSE(d.update(t, false, kStart, kStart, 0.0));  // the landing was aborted for a moment
  t += kStep;
  const double again = t;
  for (; t < again + 0.95; t += kStep) EXPECT_FALSE(d.update(t, true, kStart, kStart, 0.0)) << t;
  for (; t < again + 1.1; t += kStep) d.update(t, true, kStart, kStart, 0.0);
  EXPECT_TRUE(d.landed());
}
