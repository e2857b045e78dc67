// The supervisor's watchdogs and the escalation hold -> land -> disarm.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "kestrel/config.hpp"
#include "kestrel/supervisor.hpp"

using namespace kestrel;

namespace {
// Armed from t = 0, as after a valid state at start-up.
Supervisor make() {
  Supervisor s(Params::defaults(supervisor_schema()));
  s.arm(0.0);
  return s;
}
// Feeds every stream as healthy up to t.
void healthy(Supervisor& s, double t) {
  s.imu(t, true);
  s.odometry(t, true);
  s.estimator(t, true);
}
}  // namespace

TEST(Supervisor, NominalWhileEveryStreamIsFresh) {
  Supervisor s = make();
  for (double t = 0; t < 5; t += 0.02) {
    healthy(s, t);
    EXPECT_EQ(s.update(t, Vec3::Zero(), false), SafetyMode::Nominal);
  }
  EXPECT_TRUE(s.events().empty());
}

TEST(Supervisor, OdometryLossHoldsThenLandsThenDisarms) {
  Supervisor s = make();
  double t = 0;
  for (; t < 2; t += 0.02) {
    healthy(s, t);
    s.update(t, Vec3(0, 0, 1), false);
  }
  for (; t < 10; t += 0.02) {  // odometry silent from t = 2
    s.imu(t, true);
    s.estimator(t, true);
    s.update(t, Vec3(0, 0, 1), false);
  }
  ASSERT_EQ(s.events().size(), 2u);
  EXPECT_EQ(s.events()[0].to, SafetyMode::Hold);
  EXPECT_NEAR(s.events()[0].t, 2.6, 0.05);  // odometry_timeout 0.6 s
  EXPECT_NE(s.events()[0].cause.find("odometry_stale"), std::string::npos);
  EXPECT_EQ(s.events()[1].to, SafetyMode::Land);
  EXPECT_NEAR(s.events()[1].t, 5.6, 0.05);  // hold_timeout 3 s
  s.update(t, Vec3(0, 0, 0), true);
  EXPECT_EQ(s.mode(), SafetyMode::Disarm);
  EXPECT_EQ(s.events().back().cause, "landed");
}

TEST(Supervisor, HoldRecoversWhenTheCauseClears) {
  Supervisor s = make();
  double t = 0;
  for (; t < 1; t += 0.02) {
    healthy(s, t);
    s.update(t, Vec3::Zero(), false);
  }
  for (; t < 2; t += 0.02) {
    s.imu(t, true);
    s.estimator(t, true);
    s.update(t, Vec3::Zero(), false);
  }
  EXPECT_EQ(s.mode(), SafetyMode::Hold);
  healthy(s, t);
  EXPECT_EQ(s.update(t, Vec3::Zero(), false), SafetyMode::Nominal);
  EXPECT_EQ(s.events().back().cause, "faults cleared");
}

TEST(Supervisor, ImuLossLandsAtOnce) {
  Supervisor s = make();
  double t = 0;
  for (; t < 1; t += 0.02) {
    healthy(s, t);
    s.update(t, Vec3::Zero(), false);
  }
  for (; t < 1.5; t += 0.02) {
    s.odometry(t, true);
    s.estimator(t, true);
    s.update(t, Vec3::Zero(), false);
  }
  ASSERT_FALSE(s.events().empty());
  EXPECT_EQ(s.events()[0].to, SafetyMode::Land);
  EXPECT_NE(s.events()[0].cause.find("imu_stale"), std::string::npos);
}

TEST(Supervisor, SustainedDegenerateOdometryHoldsThenLandsButShortSpellsDoNot) {
  Supervisor s = make();
  double t = 0;
  // Degenerate spells of 10 s with a good scan between them: nominal.
  for (int k = 0; t < 40; t += 0.1, ++k) {
    s.imu(t, true);
    s.estimator(t, true);
    s.odometry(t, true, k % 100 != 0);
    EXPECT_EQ(s.update(t, Vec3(0, 0, 1), false), SafetyMode::Nominal) << "t " << t;
  }
  // Then degenerate without a break: hold after degenerate_timeout (60 s), land 3 s later.
  s.odometry(t, true, false);  // the last good scan
  t += 0.1;
  const double from = t;
  for (; t < from + 70; t += 0.1) {
    s.imu(t, true);
    s.estimator(t, true);
    s.odometry(t, true, true);
    s.update(t, Vec3(0, 0, 1), false);
  }
  ASSERT_EQ(s.events().size(), 2u);
  EXPECT_EQ(s.events()[0].to, SafetyMode::Hold);
  EXPECT_NEAR(s.events()[0].t, from + 60.0, 0.15);
  EXPECT_NE(s.events()[0].cause.find("odometry_degenerate"), std::string::npos) << s.events()[0].cause;
  EXPECT_EQ(s.events()[1].to, SafetyMode::Land);
  EXPECT_NEAR(s.events()[1].t, from + 63.0, 0.25);  // two 0.1 s steps past each bound
}

// supervisor.degenerate_sd: degenerate sweeps whose reported position sd
// stays within it (a tunnel's pilasters place the vehicle along the axis)
// do not count towards degenerate_timeout; the others do, and they add up
// across the localized stretches between them. An odometry that reports no
// covariance (NaN) counts in full, as does every sweep with the default 0.
TEST(Supervisor, DegenerateSweepsThatStillLocalizeDoNotCountTowardsTheBound) {
  Params p = Params::defaults(supervisor_schema());
  p.set("degenerate_sd", 0.05);
  Supervisor s(p);
  s.arm(0.0);
  double t = 0;
  // Every stream fresh, the odometry degenerate with the given sd, at 10 Hz.
  auto step = [](Supervisor& sup, double at, double sd) {
    sup.imu(at, true);
    sup.estimator(at, true);
    sup.odometry(at, true, true, sd);
    sup.update(at, Vec3(0, 0, 1), false);
  };
  auto fly = [&](double seconds, double sd) {
    for (const double end = t + seconds; t < end - 1e-9; t += 0.1) step(s, t, sd);
  };
  fly(100.0, 0.02);  // degenerate for 100 s, localized all along
  EXPECT_TRUE(s.events().empty()) << s.events()[0].cause;
  fly(35.0, 0.14);   // 35 s unlocalized, 10 s localized, 35 s unlocalized again: 70 s
  fly(10.0, 0.03);
  EXPECT_TRUE(s.events().empty());
  const double from = t;
  fly(35.0, 0.14);
  ASSERT_FALSE(s.events().empty());
  EXPECT_EQ(s.events()[0].to, SafetyMode::Hold);
  EXPECT_NEAR(s.events()[0].t, from + 25.0, 0.25) << "60 s of unlocalized sweeps in the one spell";
  EXPECT_NE(s.events()[0].cause.find("unlocalized"), std::string::npos) << s.events()[0].cause;

  Supervisor none(p);  // no covariance reported: every degenerate sweep counts
  none.arm(0.0);
  for (t = 0; t < 61; t += 0.1) step(none, t, std::numeric_limits<double>::quiet_NaN());
  ASSERT_FALSE(none.events().empty());
  EXPECT_NEAR(none.events()[0].t, 60.0, 0.25);
}

TEST(Supervisor, RepeatedPlannerFailuresHold) {
  Supervisor s = make();
  healthy(s, 0);
  s.plan(0, false);
  s.plan(0, false);
  EXPECT_EQ(s.update(0, Vec3::Zero(), false), SafetyMode::Nominal);
  s.plan(0, false);
  EXPECT_EQ(s.update(0, Vec3::Zero(), false), SafetyMode::Hold);
  s.plan(0.5, true);
  healthy(s, 0.5);
  EXPECT_EQ(s.update(0.5, Vec3::Zero(), false), SafetyMode::Nominal);
}

TEST(Supervisor, GeofenceBreachHolds) {
  Params p = Params::defaults(supervisor_schema());
  p.set("geofence_max", std::vector<double>{5, 5, 5});
  Supervisor s(p);
  s.arm(0.0);
  healthy(s, 0);
  s.update(0, Vec3(0, 0, 0), false);
  healthy(s, 0.1);
  EXPECT_EQ(s.update(0.1, Vec3(6, 0, 1), false), SafetyMode::Hold);
  EXPECT_NE(s.events()[0].cause.find("geofence"), std::string::npos);
}

TEST(Supervisor, GeofenceFloorIsNotJudgedWhileLanding) {
  // Seed 32 of the tunnel probe: after 120 m the height estimate was 0.76 m
  // low, so the landing at the goal crossed the fence's floor 0.7 m above the
  // ground, held there for 3 s and was counted a failure.
  Params p = Params::defaults(supervisor_schema());
  p.set("geofence_min", std::vector<double>{-5, -5, -0.5});
  p.set("geofence_max", std::vector<double>{5, 5, 5});
  Supervisor s(p);
  s.arm(0.0);
  healthy(s, 0);
  s.update(0, Vec3(0, 0, 0), false);
  s.landing(true);
  healthy(s, 0.1);
  EXPECT_EQ(s.update(0.1, Vec3(0, 0, -0.8), false), SafetyMode::Nominal);
  // The sides still count while landing.
  healthy(s, 0.2);
  EXPECT_EQ(s.update(0.2, Vec3(6, 0, -0.8), false), SafetyMode::Hold);
  // Not landing, the floor counts again.
  Supervisor flying(p);
  flying.arm(0.0);
  healthy(flying, 0);
  flying.update(0, Vec3(0, 0, 0), false);
  healthy(flying, 0.1);
  EXPECT_EQ(flying.update(0.1, Vec3(0, 0, -0.8), false), SafetyMode::Hold);
  EXPECT_NE(flying.events()[0].cause.find("geofence"), std::string::npos);
}

TEST(Supervisor, PlanningBoundsKeepPlansAboveTheTakeOffPoint) {
  Params p = Params::defaults(supervisor_schema());
  p.set("min_plan_altitude", 0.5);
  Supervisor s(p);
  s.arm(0.0);
  healthy(s, 0);
  EXPECT_EQ(s.planning_bounds(Vec3(0, 0, 2)).min.z(), s.geofence().min.z() + 0.5);  // no start known yet: the margin
  s.update(0, Vec3(0, 0, 0.3), false);                                          // on the ground
  EXPECT_DOUBLE_EQ(s.planning_bounds(Vec3(1, 1, 2)).min.z(), 0.8);
  EXPECT_DOUBLE_EQ(s.planning_bounds(Vec3(1, 1, 0.6)).min.z(), 0.6);  // a plan from lower still starts
  // Everywhere else geofence_margin (0.5 m) inside the fence: tracking along it does not breach it.
  EXPECT_TRUE(s.planning_bounds(Vec3(1, 1, 2)).max.isApprox(s.geofence().max - Vec3::Constant(0.5)));
  EXPECT_EQ(s.geofence().min.z(), -1.0);  // the geofence itself is unchanged: on the ground is no breach
}

TEST(Supervisor, StreamThatNeverStartedTrips) {
  Supervisor s = make();
  EXPECT_EQ(s.update(1.0, Vec3::Zero(), false), SafetyMode::Land);
}

TEST(Supervisor, ALandingThatTakesLongerThanLandTimeoutNeverDisarmsInTheAir) {
  // From 25 m at 0.5 m/s a landing takes 50 s, past the 30 s land_timeout: it is logged once
  // and goes on; the motors stop only at the touchdown.
  Supervisor s = make();
  healthy(s, 0);
  s.update(0, Vec3(0, 0, 0.3), false);  // the take-off point
  s.request_land(0, "operator");
  double t = 0.1;
  for (; t < 49; t += 0.1) {
    healthy(s, t);
    s.update(t, Vec3(0, 0, 25.3 - 0.5 * t), false);
  }
  EXPECT_EQ(s.mode(), SafetyMode::Land);
  int noted = 0;
  for (const auto& e : s.events()) noted += e.cause.find("land_timeout") != std::string::npos;
  EXPECT_EQ(noted, 1);
  EXPECT_NE(s.events().back().cause.find("descending on"), std::string::npos) << s.events().back().cause;
  healthy(s, t);
  s.update(t, Vec3(0, 0, 0.3), true);
  EXPECT_EQ(s.mode(), SafetyMode::Disarm);
  EXPECT_EQ(s.events().back().cause, "landed");
}

TEST(Supervisor, AStaleEstimateStillDisarmsOnceTheDescentHasCoveredTheStartHeight) {
  // The estimate freezes 1.5 m up (odometry silent): the open-loop descent at land_speed has
  // long reached the ground when land_timeout passes, so the motors stop then.
  Supervisor s = make();
  healthy(s, 0);
  s.update(0, Vec3(0, 0, 0.3), false);
  s.request_land(0, "operator");
  for (double t = 0.1; t < 31; t += 0.1) {
    healthy(s, t);
    s.update(t, Vec3(0, 0, 1.8), false);
  }
  EXPECT_EQ(s.mode(), SafetyMode::Disarm);
  EXPECT_NE(s.events().back().cause.find("covered the height it started from"), std::string::npos)
      << s.events().back().cause;
}

TEST(Supervisor, TheTerminatePolicyDisarmsAfterLandTimeout) {
  Params p = Params::defaults(supervisor_schema());
  p.set("land_timeout_action", std::string("terminate"));
  Supervisor s(p);
  s.arm(0.0);
  healthy(s, 0);
  s.request_land(0, "operator");
  for (double t = 0; t < 31; t += 0.1) {
    healthy(s, t);
    s.update(t, Vec3(0, 0, 3), false);
  }
  EXPECT_EQ(s.mode(), SafetyMode::Disarm);
  EXPECT_NE(s.events().back().cause.find("terminate"), std::string::npos);
}

TEST(Supervisor, NewEventsAreHandedOutOnce) {
  Supervisor s = make();
  s.request_land(0, "test");
  EXPECT_EQ(s.take_new_events().size(), 1u);
  EXPECT_TRUE(s.take_new_events().empty());
}

TEST(Supervisor, NoWatchdogTripsDuringStartupGrace) {
  Supervisor s(Params::defaults(supervisor_schema()));  // startup_grace 5 s, nothing fed
  EXPECT_EQ(s.update(4.9, Vec3::Zero(), false), SafetyMode::Nominal);
  EXPECT_FALSE(s.armed());
  // A sensor that never delivered trips once the grace is over (counted from arming).
  EXPECT_EQ(s.update(5.0, Vec3::Zero(), false), SafetyMode::Nominal);
  EXPECT_TRUE(s.armed());
  EXPECT_EQ(s.update(5.3, Vec3::Zero(), false), SafetyMode::Land);
}

namespace {
// A step of a vehicle tilted `pitch` forward (yaw 0) whose estimate moves at `v_est`.
// `with_imu`: the IMU too, level and unaccelerated (it reads gravity alone).
void control_step(Supervisor& s, double t, double pitch, double v_est, bool with_imu = false) {
  healthy(s, t);
  if (with_imu) {
    ImuSample imu;
    imu.t = t;
    imu.specific_force = Vec3(0, 0, 9.81);
    s.imu_motion(imu);
  }
  AttitudeCommand cmd;
  cmd.armed = true;
  cmd.pitch = pitch;
  VehicleState est;
  est.t = t;
  est.valid = true;
  est.velocity = Vec3(v_est, 0, 0);
  s.control(t, cmd, est, true);
  s.update(t, Vec3(0, 0, 1.5), false);
}
}  // namespace

TEST(Supervisor, AnEstimateThatFollowsTheCommandedTiltStaysNominal) {
  Supervisor s = make();
  // 0.1 rad forward for 3 s, then back: the estimate accelerates and brakes with it.
  double v = 0;
  for (double t = 0; t < 12; t += 0.02) {
    const double pitch = t < 3 ? 0.1 : t < 6 ? -0.1 : 0.0;
    v += 9.81 * std::tan(pitch) * 0.02;
    control_step(s, t, pitch, v * 0.9);  // drag and lag: a tenth less than commanded
  }
  EXPECT_TRUE(s.events().empty()) << s.events()[0].cause;
}

TEST(Supervisor, AnEstimateStuckWhileTheVehicleIsTiltedLands) {
  Supervisor s = make();
  // The odometry holds the estimate still (a tunnel) while the controller,
  // seeing no progress, keeps the vehicle tilted 0.1 rad: 0.98 m/s^2 for nothing.
  double t = 0;
  for (; t < 10 && s.events().empty(); t += 0.02) control_step(s, t, 0.1, 0.0);
  ASSERT_EQ(s.events().size(), 1u);
  EXPECT_EQ(s.events()[0].to, SafetyMode::Land);
  EXPECT_NE(s.events()[0].cause.find("estimate_unresponsive"), std::string::npos) << s.events()[0].cause;
  // A full window (4 s) is needed before it can say; 2 m/s at 0.98 m/s^2 is reached within it.
  EXPECT_GE(s.events()[0].t, 4.0 - 1e-9);
  EXPECT_LT(s.events()[0].t, 4.1);
}

namespace {
// Level, coasting along x with nothing commanded, the estimate at v_est.
void coast_step(Supervisor& s, double t, double v_est) { control_step(s, t, 0.0, v_est, true); }
}  // namespace

// The command check's hole: the vehicle coasts at 1.5 m/s, nothing is
// commanded, and the estimate stops within a second (an odometry that holds
// a pose). The commands asked for nothing, so they cannot tell; the IMU
// says the vehicle never braked.
TEST(Supervisor, AnEstimateThatStopsWhileTheVehicleCoastsLandsByTheImu) {
  Supervisor s = make();
  double t = 0;
  for (; t < 10; t += 0.02) coast_step(s, t, 1.5);
  EXPECT_TRUE(s.events().empty()) << s.events()[0].cause;
  const double stuck = t;
  for (; t < 20 && s.events().empty(); t += 0.02) coast_step(s, t, std::max(0.0, 1.5 * (1.0 - (t - stuck))));
  ASSERT_EQ(s.events().size(), 1u);
  EXPECT_EQ(s.events()[0].to, SafetyMode::Land);
  EXPECT_NE(s.events()[0].cause.find("than the IMU measured"), std::string::npos) << s.events()[0].cause;
  EXPECT_LT(s.events()[0].t - stuck, 1.5);
  // The blind descent brakes from the estimate plus this: the IMU's 1.5 m/s.
  EXPECT_NEAR(std::max(0.0, 1.5 * (1.0 - (s.events()[0].t - stuck))) + s.velocity_error().x(), 1.5, 0.1);
}

// The tunnel's slow slip: the estimate slides 0.3 m/s^2 behind a vehicle
// that coasts at 3 m/s. 0.6 m/s per 2 s window is under the IMU check's
// 1 m/s, 1.2 m/s per 4 s under the command check's 2 m/s; the 8 s span
// sees 2.4 m/s.
namespace {
// 20 s coasting at 3 m/s, then the estimate slips 0.3 m/s^2 behind until
// `until` or the first event. Returns when the slip began.
double coast_then_slip(Supervisor& s, double until) {
  double t = 0;
  for (; t < 20; t += 0.02) coast_step(s, t, 3.0);
  EXPECT_TRUE(s.events().empty()) << s.events()[0].cause;
  const double slip = t;
  for (; t < until && s.events().empty(); t += 0.02) coast_step(s, t, 3.0 - 0.3 * (t - slip));
  return slip;
}
}  // namespace

TEST(Supervisor, AnEstimateThatSlowlySlipsBehindLandsByTheImuDrift) {
  Supervisor s = make();
  const double slip = coast_then_slip(s, 35);
  ASSERT_EQ(s.events().size(), 1u);
  EXPECT_EQ(s.events()[0].to, SafetyMode::Land);
  EXPECT_NE(s.events()[0].cause.find("drifted"), std::string::npos) << s.events()[0].cause;
  EXPECT_LT(s.events()[0].t - slip, 10.0);
  // The blind descent brakes from the estimate plus what the span gained:
  // short of the truth by what slipped before the span began.
  const double estimated = 3.0 - 0.3 * (s.events()[0].t - slip);
  EXPECT_GT(estimated + s.velocity_error().x(), 3.0 - 0.3 * 2.5);
  EXPECT_LT(estimated + s.velocity_error().x(), 3.2);
}

TEST(Supervisor, AZeroImuDriftSpanTurnsTheSlipCheckOff) {
  Params p = Params::defaults(supervisor_schema());
  p.set("imu_drift_span", 0.0);
  Supervisor s(p);
  s.arm(0.0);
  coast_then_slip(s, 30);
  EXPECT_TRUE(s.events().empty()) << s.events()[0].cause;  // every window under its limit: unseen, as before
}

TEST(Supervisor, AZeroImuResponseLimitTurnsTheImuCheckOff) {
  Params p = Params::defaults(supervisor_schema());
  p.set("imu_response_limit", 0.0);
  Supervisor s(p);
  s.arm(0.0);
  double t = 0;
  for (; t < 10; t += 0.02) coast_step(s, t, 1.5);
  for (; t < 20; t += 0.02) coast_step(s, t, 0.0);
  EXPECT_TRUE(s.events().empty()) << s.events()[0].cause;  // under the command check's 2 m/s: unseen, as before
}

TEST(Supervisor, AFaultsCauseNamesItAsItsFailsafeWould) {
  Supervisor s = make();
  EXPECT_EQ(s.cause_of(Fault::EstimateUnresponsive), "estimate_unresponsive");  // not active: the name alone
  s.raise(1.0, Fault::PluginThrew, "control: boom");
  EXPECT_EQ(s.cause_of(Fault::PluginThrew), "plugin_threw: control: boom");
  // The flight loop's blind descent lands the supervisor with it (request_land),
  // so the landing and its cause stay when the fault clears.
  s.request_land(1.0, s.cause_of(Fault::PluginThrew));
  s.clear(Fault::PluginThrew);
  s.update(1.1, Vec3(0, 0, 2), false);
  ASSERT_FALSE(s.events().empty());
  EXPECT_EQ(s.mode(), SafetyMode::Land);
  EXPECT_EQ(s.events()[0].cause, "plugin_threw: control: boom");
}

TEST(Supervisor, OnTheGroundATiltCommandIsNoFault) {
  Supervisor s = make();
  for (double t = 0; t < 10; t += 0.02) {
    healthy(s, t);
    AttitudeCommand cmd;
    cmd.armed = true;
    cmd.pitch = 0.2;
    VehicleState est;
    est.valid = true;
    s.control(t, cmd, est, false);
    s.update(t, Vec3::Zero(), false);
  }
  EXPECT_TRUE(s.events().empty());
}

TEST(Supervisor, StrayingFromThePlannedPathHoldsAndRecovers) {
  Supervisor s = make();
  double t = 0;
  for (; t < 2; t += 0.02) {
    healthy(s, t);
    s.tracking(t, 0.4);  // within max_tracking_error (1 m)
    s.update(t, Vec3(0, 0, 1.5), false);
  }
  EXPECT_TRUE(s.events().empty());
  // A replan's transient of 2 s off the path is no fault; 3 s and more is.
  const double from = t;
  for (; t < from + 2; t += 0.02) {
    healthy(s, t);
    s.tracking(t, 1.3);
    s.update(t, Vec3(0, 0, 1.5), false);
  }
  healthy(s, t);
  s.tracking(t, 0.2);
  s.update(t, Vec3(0, 0, 1.5), false);
  EXPECT_TRUE(s.events().empty());
  const double off = t;
  for (; s.events().empty() && t < off + 10; t += 0.02) {
    healthy(s, t);
    s.tracking(t, 1.3);
    s.update(t, Vec3(0, 0, 1.5), false);
  }
  ASSERT_EQ(s.events().size(), 1u);
  EXPECT_EQ(s.mode(), SafetyMode::Hold);
  EXPECT_NEAR(s.events().back().t, off + 3.0, 0.05);
  EXPECT_NE(s.events().back().cause.find("tracking_error"), std::string::npos) << s.events().back().cause;
  // In hold the vehicle follows no path: the fault clears and the mission resumes.
  t += 0.02;
  healthy(s, t);
  s.tracking(t, 0.0);
  EXPECT_EQ(s.update(t, Vec3(0, 0, 1.5), false), SafetyMode::Nominal);
}
