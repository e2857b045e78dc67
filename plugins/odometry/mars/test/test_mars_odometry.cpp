#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include "flight.hpp"
#include "mars_odometry.hpp"
#include "trajectory_metrics.hpp"

using namespace kestrel;
using namespace kestrel::mars;

namespace {
struct FlightRun {
  std::vector<OdometryEstimate> estimates;
  std::vector<StampedPose> truth, est;
  int degenerate = 0;
};

Iso3 mount() {
  // LiDAR 12 cm below and 5 cm ahead of the base, yawed by 45 degrees.
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(0.05, 0.0, -0.12);
  T.linear() = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix();
  return T;
}

// The true attitude at the start of a sweep, as a (gravity-aligned) IMU sample.
ImuSample attitude_at(const synth::Recorder& rec, const Scan& s) {
  ImuSample i;
  i.t = s.stamp;
  i.orientation = Quat(rec.flight.base(s.stamp).rotation());
  return i;
}

// The estimator's state at t, base_link relative to the first scan's (T0):
// here the truth with the given velocity, as the flight loop hands it over.
VehicleState state_from_truth(const synth::Recorder& rec, const Iso3& T0, double t, const Vec3& velocity_world) {
  VehicleState s;
  s.t = t;
  s.position = (T0.inverse() * rec.flight.base(t)).translation();
  s.velocity = T0.rotation().transpose() * velocity_world;
  s.valid = true;
  return s;
}

// The realistic profile's odometry (configs/profiles/realistic.yaml).
MarsConfig realistic_config() {
  MarsConfig c;
  c.extent_weight = 0.0;
  c.drop_weak_terms = true;
  c.degenerate_prior = true;
  return c;
}

// The room flight at 1 m/s with 0.8 rad/s of yaw, LiDAR on the mount.
synth::Flight fast_room_flight() {
  synth::Flight f = synth::lissajous(Vec3(0, 0, 2.0), 5.0, 3.0, 0.5, 1.0, 0.8);
  f.T_base_lidar = mount();
  return f;
}

FlightRun fly(MarsOdometry* odo, synth::Recorder* rec, int scans, bool imu = true) {
  FlightRun run;
  for (int k = 0; k < scans; ++k) {
    const Scan s = rec->scan(k);
    if (imu) odo->add_imu(attitude_at(*rec, s));
    const OdometryEstimate e = odo->process(s);
    run.estimates.push_back(e);
    run.est.push_back({e.t, e.pose});
    run.truth.push_back({e.t, Pose::from_iso(rec->flight.base(e.t))});
    run.degenerate += e.degenerate ? 1 : 0;
  }
  return run;
}

}  // namespace

// A sweep distorted by fast motion (1 m/s, 0.8 rad/s yaw) is deskewed by the
// spline so that a planar wall is flat again within 2 cm RMS.
TEST(MarsOdometry, DeskewedWallIsFlat) {
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec{&world, {}, synth::line(Vec3(-4, -1, 1.5), Vec3(1, 0.2, 0), 1.0, 0.8)};
  MarsOdometry odo(MarsConfig{}, Iso3::Identity());
  fly(&odo, &rec, 30);
  const double t_end = 30 * 0.1;
  const Iso3 T_end = rec.flight.base(t_end);
  const Scan last = rec.scan(29);
  double sq_deskewed = 0, sq_raw = 0;
  int n = 0;
  const std::vector<Vec3f> desk = odo.deskewed_last_scan(last);
  // Only the last sweep's poses are kept: another sweep is an error, not a wrong answer.
  EXPECT_THROW(odo.deskewed_last_scan(rec.scan(28)), std::invalid_argument);
  ASSERT_EQ(desk.size(), last.points.size());
  for (size_t i = 0; i < desk.size(); ++i) {
    const Vec3 w = T_end * desk[i].cast<double>();
    const Vec3 raw = T_end * Vec3(last.points[i].x, last.points[i].y, last.points[i].z);
    if (std::abs(raw.x() - 10.0) > 0.4 || std::abs(raw.y()) > 5.0 || raw.z() < 0.3 || raw.z() > 4.7) continue;
    sq_deskewed += (w.x() - 10.0) * (w.x() - 10.0);
    sq_raw += (raw.x() - 10.0) * (raw.x() - 10.0);
    ++n;
  }
  ASSERT_GT(n, 2000);
  const double rms = std::sqrt(sq_deskewed / n), rms_raw = std::sqrt(sq_raw / n);
  std::printf("wall RMS: deskewed %.4f m, raw %.4f m over %d points\n", rms, rms_raw, n);
  EXPECT_LT(rms, 0.02) << "raw " << rms_raw;
  EXPECT_GT(rms_raw, 0.03);  // the distortion was real
}

TEST(MarsOdometry, TracksShortFlightInRoom) {
  const synth::BoxWorld world = synth::box_room();
  const synth::Flight f = fast_room_flight();
  synth::Recorder rec{&world, {}, f};
  MarsConfig cfg;
  cfg.max_keyframes = 5;
  MarsOdometry odo(cfg, f.T_base_lidar);
  const FlightRun run = fly(&odo, &rec, 100);
  const auto pairs = odom::associate(run.truth, run.est);
  const auto ate = odom::absolute_trajectory_error(pairs);
  std::printf("10 s room flight: ATE rmse %.4f m, max %.4f m\n", ate.rmse, ate.max);
  EXPECT_LT(ate.rmse, 0.05) << "max " << ate.max;
  // Estimates are relative to the first base pose: compare the motion in that frame.
  const Vec3 flown_est = run.est.back().pose.position - run.est.front().pose.position;
  const Vec3 flown_truth = run.truth.front().pose.orientation.conjugate() *
                           (run.truth.back().pose.position - run.truth.front().pose.position);
  EXPECT_LT((flown_est - flown_truth).norm(), 0.10);
  EXPECT_EQ(run.degenerate, 0);
  EXPECT_LE(odo.local_map().keyframes(), 5);  // memory bound
  EXPECT_GT(odo.keyframes_added(), 5);
}

// The rounds' early exit stops well before cfg.iterations on a fast flight
// (1 m/s, 0.8 rad/s yaw) and ends where running every round ends: the update
// it skips is below its own thresholds (a tenth of them, typically).
TEST(MarsOdometry, EarlyExitReachesThePoseOfAllRounds) {
  const synth::BoxWorld world = synth::box_room();
  const synth::Flight f = fast_room_flight();
  synth::Recorder rec{&world, {}, f};
  MarsConfig six_rounds;  // above the default cap (3), so that the exit has rounds to save
  six_rounds.iterations = 6;
  MarsConfig all_rounds = six_rounds;
  all_rounds.convergence_position = all_rounds.convergence_rotation = 0.0;
  MarsOdometry early(six_rounds, f.T_base_lidar), full(all_rounds, f.T_base_lidar);
  int early_rounds = 0, full_rounds = 0, registered = 0;
  double max_dp = 0.0, max_dr = 0.0;
  for (int k = 0; k < 30; ++k) {
    const Scan s = rec.scan(k);
    early.add_imu(attitude_at(rec, s));
    full.add_imu(attitude_at(rec, s));
    const OdometryEstimate a = early.process(s), b = full.process(s);
    if (k == 0) continue;
    ++registered;
    early_rounds += early.last_registration().rounds;
    full_rounds += full.last_registration().rounds;
    max_dp = std::max(max_dp, (a.pose.position - b.pose.position).norm());
    max_dr = std::max(max_dr, a.pose.orientation.angularDistance(b.pose.orientation));
  }
  std::printf("early exit: %.2f rounds per scan (all: %.2f), pose differs by <= %.2e m, %.2e rad\n",
              double(early_rounds) / registered, double(full_rounds) / registered, max_dp, max_dr);
  EXPECT_EQ(full_rounds, registered * all_rounds.iterations);
  EXPECT_LT(early_rounds, registered * all_rounds.iterations * 2 / 3);
  EXPECT_LT(max_dp, MarsConfig{}.convergence_position);
  EXPECT_LT(max_dr, MarsConfig{}.convergence_rotation);
}

// The estimate starts at identity (the slot's contract) even when the IMU
// reports a tilted, turned attitude; the internal map is gravity aligned.
TEST(MarsOdometry, FirstPoseIsIdentityWithTiltedImu) {
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec{&world, {}, synth::line(Vec3(0, 0, 1.5), Vec3(1, 0, 0), 0.0, 0.0)};
  rec.flight.base = [](double) {
    Iso3 T = Iso3::Identity();
    T.linear() = (Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Eigen::AngleAxisd(0.1, Vec3::UnitX())).toRotationMatrix();
    return T;
  };
  MarsOdometry odo(MarsConfig{}, Iso3::Identity());
  const FlightRun run = fly(&odo, &rec, 1);
  EXPECT_LT(run.est[0].pose.orientation.angularDistance(Quat::Identity()), 1e-9);
  EXPECT_LT(run.est[0].pose.position.norm(), 1e-9);
  const Quat internal(odo.spline().sample(0.1).q);  // LiDAR = base here: the IMU's attitude
  EXPECT_LT(internal.angularDistance(run.truth[0].pose.orientation), 1e-9);
}

namespace {
// Hovers in the room for `scans` sweeps; from the second sweep on the IMU
// (50 Hz) reports the attitude tilted by `tilt` rad about x (the first sweep,
// which levels the map, gets the true attitude unless `imu_at_start` is false).
// Returns the estimated base tilt about x at the end, relative to the truth.
double tilt_after_biased_imu(double imu_tilt_std, double tilt, bool imu_at_start, int scans = 12) {
  const synth::BoxWorld world = synth::box_room();
  synth::Flight f = synth::line(Vec3(0, 0, 1.5), Vec3(1, 0, 0), 0.0, 0.0);
  f.T_base_lidar = mount();
  synth::Recorder rec{&world, {}, f};
  MarsConfig cfg;
  cfg.imu_tilt_std = imu_tilt_std;
  MarsOdometry odo(cfg, mount());
  OdometryEstimate e;
  for (int k = 0; k < scans; ++k) {
    const Scan s = rec.scan(k);
    for (int j = 0; j < 5 && (k > 0 || imu_at_start); ++j) {  // 50 Hz
      ImuSample i;
      i.t = s.stamp + 0.02 * j;
      i.orientation = Quat(rec.flight.base(i.t).rotation());
      if (k > 0) i.orientation = i.orientation * Quat(Eigen::AngleAxisd(tilt, Vec3::UnitX()));
      odo.add_imu(i);
    }
    e = odo.process(s);
  }
  // The flight is level: the estimate's roll is its error.
  return Eigen::AngleAxisd(e.pose.orientation).angle() *
         Eigen::AngleAxisd(e.pose.orientation).axis().dot(Vec3::UnitX());
}
}  // namespace

// The IMU's gravity direction is a prior on the spline's roll and pitch: an
// IMU that (wrongly) reports 1.7 degrees of roll pulls a strongly weighted
// estimate towards it, and nothing happens when the prior is off.
TEST(MarsOdometry, ImuTiltPriorActsOnRollAndPitch) {
  const double tilt = 0.03;
  const double with_prior = tilt_after_biased_imu(1e-4, tilt, true);
  const double lidar_only = tilt_after_biased_imu(0.0, tilt, true);
  std::printf("roll after a %.3f rad IMU bias: prior %.4f rad, LiDAR only %.4f rad\n", tilt, with_prior, lidar_only);
  EXPECT_GT(with_prior, 0.3 * tilt);
  EXPECT_LT(with_prior, 1.05 * tilt);
  EXPECT_LT(std::abs(lidar_only), 0.002);
}

// Without an IMU attitude at the first sweep the map is not gravity aligned,
// so a later IMU's "up" means nothing in it and must not be used.
TEST(MarsOdometry, ImuTiltPriorNeedsALevelledMap) {
  EXPECT_LT(std::abs(tilt_after_biased_imu(1e-4, 0.03, false)), 0.002);
}

TEST(MarsOdometry, CorridorIsReportedDegenerate) {
  const synth::BoxWorld world = synth::corridor();
  synth::Recorder rec{&world, {}, synth::line(Vec3(-3, 0, 1.5), Vec3(1, 0, 0), 0.5, 0.0)};
  rec.spec.max_range = 20.0;  // the end walls stay out of reach
  MarsOdometry odo(MarsConfig{}, Iso3::Identity());
  const FlightRun run = fly(&odo, &rec, 10);
  EXPECT_GE(run.degenerate, 8);
  EXPECT_NE(run.estimates.back().note.find("translation"), std::string::npos) << run.estimates.back().note;
}

// drop_weak_terms: once a sweep finds the corridor's axis unlocalizable, the
// next ones count only the pairs that constrain it strongly, and the
// covariance they report along it is no smaller than with every pair; across
// it nothing changes.
TEST(MarsOdometry, CorridorAxisCountsOnlyItsStrongPairs) {
  const synth::BoxWorld world = synth::corridor();
  double axis_sd[2], across_sd[2], axis_error[2];
  for (const bool drop : {false, true}) {
    synth::Recorder rec{&world, {}, synth::line(Vec3(-3, 0, 1.5), Vec3(1, 0, 0), 0.5, 0.0)};
    rec.spec.max_range = 20.0;
    MarsConfig c;
    c.extent_weight = 0.0;  // the realistic profile's pairs
    c.drop_weak_terms = drop;
    MarsOdometry odo(c, Iso3::Identity());
    const FlightRun run = fly(&odo, &rec, 10);
    const OdometryEstimate& last = run.estimates.back();
    axis_sd[drop] = std::sqrt(last.covariance(0, 0));
    across_sd[drop] = std::sqrt(last.covariance(1, 1));
    axis_error[drop] = std::abs(run.est.back().pose.position.x() -
                                (rec.flight.base(rec.scan(0).stamp).inverse() * rec.flight.base(last.t)).translation().x());
    EXPECT_GE(run.degenerate, 8);
  }
  std::printf("corridor axis sd %.4f m with every pair, %.4f m with the strong ones (across %.4f / %.4f m); "
              "axis error %.3f / %.3f m\n", axis_sd[0], axis_sd[1], across_sd[0], across_sd[1], axis_error[0], axis_error[1]);
  EXPECT_GT(axis_sd[1], 1.02 * axis_sd[0]);
  EXPECT_NEAR(across_sd[1], across_sd[0], 0.1 * across_sd[0]);
}

// degenerate_prior: along the corridor's axis the pose is held to the
// estimator's prediction (from the second sweep on: the first has no
// unlocalizable direction before it); across it the scans still place it.
// The reported covariance is the scans' own: weak along the axis. This is
// the solve's hold, so the position reported is the held one
// (held_axis_from_scans off; HeldAxisReportsWhereTheScansPlaceIt below).
TEST(MarsOdometry, CorridorAxisIsHeldToTheEstimatorsPrediction) {
  const synth::BoxWorld world = synth::corridor();
  synth::Recorder rec{&world, {}, synth::line(Vec3(-3, 0, 1.5), Vec3(1, 0, 0), 0.5, 0.0)};
  rec.spec.max_range = 20.0;
  MarsConfig c;
  c.extent_weight = 0.0;  // as in flight: at 1 every wall pair constrains the axis through its extent
  c.degenerate_prior = true;
  c.held_axis_from_scans = false;
  MarsOdometry odo(c, Iso3::Identity());
  const Iso3 T0 = rec.flight.base(rec.scan(0).stamp);
  double worst_axis = 0.0, worst_across = 0.0;
  int held = 0;
  for (int k = 0; k < 12; ++k) {
    const Scan s = rec.scan(k);
    odo.add_imu(attitude_at(rec, s));
    // The estimator's state at the sweep's start (a little late, as the flight loop gives it).
    odo.set_state_prior(state_from_truth(rec, T0, s.stamp, Vec3(0.5, 0, 0)));
    const OdometryEstimate e = odo.process(s);
    if (k == 0) continue;
    const Vec3 truth = (T0.inverse() * rec.flight.base(e.t)).translation();
    worst_axis = std::max(worst_axis, std::abs(e.pose.position.x() - truth.x()));
    worst_across = std::max(worst_across, (e.pose.position - truth).tail<2>().norm());
    if (e.note.find("held to the estimator's prediction") != std::string::npos) {
      ++held;
      EXPECT_GT(std::sqrt(e.covariance(0, 0)), 5.0 * std::sqrt(e.covariance(1, 1)));
      EXPECT_LT(std::sqrt(e.covariance(1, 1)), 0.1) << "across the corridor the scans still constrain it";
    }
  }
  // A state from long before the sweep is no prediction: the axis is not held to it.
  const Scan late = rec.scan(12);
  odo.set_state_prior(state_from_truth(rec, T0, late.stamp - 2.0, Vec3(0.5, 0, 0)));
  EXPECT_EQ(odo.process(late).note.find("held to the estimator's prediction"), std::string::npos);
  std::printf("corridor held: %d of 11 sweeps, worst error along %.3f m, across %.3f m\n", held, worst_axis, worst_across);
  EXPECT_GE(held, 9);
  EXPECT_LT(worst_axis, 0.05);
  EXPECT_LT(worst_across, 0.05);
}

// Along a corridor at 1 m/s, then braking to a stop (1 m/s^2) and hovering:
// the tunnel's failure (docs/simulator.md). The scans say nothing along the
// axis, so without the estimator's state the window's motion prior carries
// the cruise on past the stop; with degenerate_prior the pose follows the
// estimator (here the truth, as an IMU-carried estimate would be over a few
// seconds) through the braking.
namespace {
struct BrakingRun {
  double worst_axis = 0.0;   ///< m, after the braking began
  double final_axis = 0.0;   ///< m
  double worst_across = 0.0; ///< m
};

BrakingRun fly_braking(bool prior) {
  // x(t): a smooth start to 1 m/s over 1 s, cruise to 2 s, a smooth stop by 3 s, then hover.
  auto x_of = [](double t) {
    auto ramp = [](double s) { return s * s * s - 0.5 * s * s * s * s; };  // integral of 3s^2 - 2s^3
    if (t < 1.0) return ramp(std::max(t, 0.0));
    if (t < 2.0) return 0.5 + (t - 1.0);
    if (t < 3.0) return 1.5 + (t - 2.0) - ramp(t - 2.0);
    return 2.0;
  };
  auto v_of = [](double t) {
    auto step = [](double s) { return s * s * (3.0 - 2.0 * s); };
    if (t < 1.0) return step(std::max(t, 0.0));
    if (t < 2.0) return 1.0;
    if (t < 3.0) return 1.0 - step(t - 2.0);
    return 0.0;
  };
  // Yawed by 0.5 rad while it flies along the corridor, the LiDAR on the
  // offset, turned mount: the prior goes through both frames.
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix();
  synth::Flight f;
  f.base = [x_of, yaw](double t) {
    Iso3 T = Iso3::Identity();
    T.translation() = Vec3(-3.0 + x_of(t), 0.0, 1.5);
    T.linear() = yaw;
    return T;
  };
  f.T_base_lidar = mount();
  const synth::BoxWorld world = synth::corridor();
  synth::Recorder rec{&world, {}, f};
  rec.spec.max_range = 20.0;
  MarsConfig c = realistic_config();
  c.degenerate_prior = prior;
  MarsOdometry odo(c, f.T_base_lidar);
  const Iso3 T0 = rec.flight.base(rec.scan(0).stamp);
  BrakingRun out;
  for (int k = 0; k < 40; ++k) {
    const Scan s = rec.scan(k);
    odo.add_imu(attitude_at(rec, s));
    odo.set_state_prior(state_from_truth(rec, T0, s.stamp, Vec3(v_of(s.stamp), 0, 0)));
    const OdometryEstimate e = odo.process(s);
    // The error in the world, where the corridor runs along x.
    const Vec3 error = T0.rotation() * (e.pose.position - (T0.inverse() * rec.flight.base(e.t)).translation());
    out.final_axis = std::abs(error.x());
    if (e.t >= 2.0) out.worst_axis = std::max(out.worst_axis, out.final_axis);
    out.worst_across = std::max(out.worst_across, error.tail<2>().norm());
  }
  return out;
}
}  // namespace

TEST(MarsOdometry, CorridorAxisFollowsTheEstimatorThroughABrake) {
  const BrakingRun free = fly_braking(false), held = fly_braking(true);
  std::printf("corridor brake: axis error worst %.3f / final %.3f m on the scans alone, %.3f / %.3f m held "
              "(across %.3f / %.3f m)\n", free.worst_axis, free.final_axis, held.worst_axis, held.final_axis,
              free.worst_across, held.worst_across);
  EXPECT_GT(free.worst_axis, 0.2) << "the corridor no longer hides its axis: the test shows nothing";
  EXPECT_LT(held.worst_axis, 0.05);
  EXPECT_LT(held.worst_across, 0.05);
}

// held_axis_from_scans: a corridor whose walls have a few narrow ribs
// (pilasters) still leaves its axis unlocalizable, so it is held to the
// estimator's position; but the ribs' faces say a little about it. With an
// estimator that has drifted 0.3 m along the axis while the vehicle
// hovers, the held solution is the drifted position, and the estimator,
// fusing it at the scans' covariance, would confirm its own drift. The
// reported position is where the ribs put it, and it is 0.3 m off only
// with the option off.
namespace {
struct DriftedHover {
  int held = 0;
  double axis_error = 0.0;  ///< m, mean over the drifted sweeps
  double axis_sd = 0.0;     ///< m, reported, mean over them
  double across_sd = 0.0;
};

DriftedHover hover_with_drifted_prior(bool from_scans) {
  synth::BoxWorld world = synth::corridor();
  for (const double x : {-9.0, -3.5, 4.0, 11.0}) {
    world.solids.push_back(Box{Vec3(x, 1.05, 0.0), Vec3(x + 0.3, 1.25, 3.0)});
    world.solids.push_back(Box{Vec3(x + 1.5, -1.25, 0.0), Vec3(x + 1.8, -1.05, 3.0)});
  }
  synth::Flight f = synth::line(Vec3(-1, 0, 1.5), Vec3(1, 0, 0), 0.0, 0.0);
  f.T_base_lidar = mount();
  synth::Recorder rec{&world, {}, f};
  rec.spec.max_range = 20.0;
  MarsConfig c = realistic_config();
  c.held_axis_from_scans = from_scans;
  MarsOdometry odo(c, f.T_base_lidar);
  const Iso3 T0 = rec.flight.base(rec.scan(0).stamp);
  DriftedHover out;
  int drifted = 0;
  for (int k = 0; k < 24; ++k) {
    const Scan s = rec.scan(k);
    odo.add_imu(attitude_at(rec, s));
    VehicleState prior = state_from_truth(rec, T0, s.stamp, Vec3::Zero());
    // From sweep 12 on the estimator is 0.3 m off along the corridor (in
    // the start frame: the corridor's x turned into it).
    const Vec3 axis = T0.rotation().transpose() * Vec3::UnitX();
    if (k >= 12) prior.position += 0.3 * axis;
    odo.set_state_prior(prior);
    const OdometryEstimate e = odo.process(s);
    if (k < 14) continue;  // the first two drifted sweeps still carry the true prior in their window
    const Vec3 truth = (T0.inverse() * rec.flight.base(e.t)).translation();
    ++drifted;
    out.held += e.note.find("held to the estimator's prediction") != std::string::npos ? 1 : 0;
    out.axis_error += std::abs(axis.dot(e.pose.position - truth));
    out.axis_sd += std::sqrt(axis.dot(e.covariance.topLeftCorner<3, 3>() * axis));
    const Vec3 across = T0.rotation().transpose() * Vec3::UnitY();
    out.across_sd += std::sqrt(across.dot(e.covariance.topLeftCorner<3, 3>() * across));
    if (k == 23) std::printf("  %s\n", e.note.c_str());
  }
  out.axis_error /= drifted;
  out.axis_sd /= drifted;
  out.across_sd /= drifted;
  return out;
}
}  // namespace

TEST(MarsOdometry, HeldAxisReportsWhereTheScansPlaceIt) {
  const DriftedHover echo = hover_with_drifted_prior(false), scans = hover_with_drifted_prior(true);
  std::printf("ribbed corridor, estimator 0.3 m off along the axis: reported error %.3f m held, %.3f m from the "
              "scans (axis sd %.3f m, across %.3f m; held %d / %d of 10 sweeps)\n",
              echo.axis_error, scans.axis_error, scans.axis_sd, scans.across_sd, echo.held, scans.held);
  EXPECT_GE(echo.held, 8) << "the ribs made the axis localizable: the test shows nothing";
  EXPECT_GE(scans.held, 8);
  EXPECT_GT(echo.axis_error, 0.08) << "held, the reported position is pulled to the estimator's";
  EXPECT_LT(scans.axis_error, 0.3 * echo.axis_error) << "the ribs place it";
  EXPECT_GT(scans.axis_sd, 2.0 * scans.across_sd) << "and say it is weak along the axis";
}

// The price of it: in the featureless corridor at 0.5 m/s, with the true
// prior, the few pairs left along the axis (the beams' ring pattern) place
// the pose behind the held one, towards "not moved": measured up to 0.11 m,
// about 3 of their reported sd, where held it is within 0.05 m. Bounded
// here so that it cannot grow unseen (docs/simulator.md, tunnel).
TEST(MarsOdometry, FeaturelessCorridorPullsTheReportedAxisALittleBehind) {
  const synth::BoxWorld world = synth::corridor();
  synth::Recorder rec{&world, {}, synth::line(Vec3(-3, 0, 1.5), Vec3(1, 0, 0), 0.5, 0.0)};
  rec.spec.max_range = 20.0;
  MarsConfig c;
  c.extent_weight = 0.0;
  c.degenerate_prior = true;
  MarsOdometry odo(c, Iso3::Identity());
  const Iso3 T0 = rec.flight.base(rec.scan(0).stamp);
  double worst = 0.0;
  for (int k = 0; k < 12; ++k) {
    const Scan s = rec.scan(k);
    odo.add_imu(attitude_at(rec, s));
    odo.set_state_prior(state_from_truth(rec, T0, s.stamp, Vec3(0.5, 0, 0)));
    const OdometryEstimate e = odo.process(s);
    worst = std::max(worst, std::abs(e.pose.position.x() - (T0.inverse() * rec.flight.base(e.t)).translation().x()));
  }
  std::printf("featureless corridor, reported from the scans: worst axis error %.3f m\n", worst);
  EXPECT_LT(worst, 0.15);
}

TEST(MarsOdometry, OpenFieldIsReportedDegenerate) {
  const synth::BoxWorld world = synth::open_field();
  synth::Recorder rec{&world, {}, synth::line(Vec3(0, 0, 2.0), Vec3(1, 0, 0), 0.5, 0.0)};
  MarsOdometry odo(MarsConfig{}, Iso3::Identity());
  const FlightRun run = fly(&odo, &rec, 6);
  EXPECT_GE(run.degenerate, 4);
}

TEST(MarsOdometry, RejectsBadInputAndRecovers) {
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec{&world, {}, synth::line(Vec3(0, 0, 1.5), Vec3(1, 0, 0), 0.3, 0.0)};
  MarsConfig strict;
  strict.input.drop_invalid = false;  // a NaN is then the driver's error, not a missing return
  MarsOdometry odo(strict, Iso3::Identity());
  odo.process(rec.scan(0));
  Scan s1 = rec.scan(1);
  Scan nan_scan = s1;
  nan_scan.points[100].x = std::nanf("");
  EXPECT_THROW(odo.process(nan_scan), std::invalid_argument);
  Scan empty = s1;
  empty.points.clear();
  EXPECT_THROW(odo.process(empty), std::invalid_argument);
  Scan old = s1;
  old.stamp = -1.0;
  EXPECT_THROW(odo.process(old), std::invalid_argument);
  EXPECT_NO_THROW(odo.process(s1));  // the rejected scans left no trace
  ImuSample bad;
  bad.orientation.coeffs().setConstant(NAN);
  EXPECT_THROW(odo.add_imu(bad), std::invalid_argument);
  bad.has_orientation = false;  // a bare IMU's orientation is not looked at
  EXPECT_NO_THROW(odo.add_imu(bad));
}

// With the defaults a real sensor needs, the same NaN is a missing return:
// dropped and counted, and the sweep registered.
TEST(MarsOdometry, DropsInvalidReturnsByDefault) {
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec{&world, {}, synth::line(Vec3(0, 0, 1.5), Vec3(1, 0, 0), 0.3, 0.0)};
  MarsOdometry odo(MarsConfig{}, Iso3::Identity());
  odo.process(rec.scan(0));
  Scan s1 = rec.scan(1);
  s1.points[100].x = std::nanf("");
  s1.points[200].x = s1.points[200].y = s1.points[200].z = 0.0f;
  s1.points[301] = s1.points[300];
  EXPECT_NO_THROW(odo.process(s1));
  EXPECT_EQ(odo.filtered().invalid, 3u);
  EXPECT_EQ(odo.deskewed_last_scan(s1).size(), s1.points.size());  // index-aligned with what was given
}

TEST(MarsOdometry, RejectsInvalidConfig) {
  MarsConfig c;
  c.window_scans = 0;
  EXPECT_THROW(MarsOdometry(c, Iso3::Identity()), std::invalid_argument);
  c = MarsConfig{};
  c.grid.levels = 0;
  EXPECT_THROW(MarsOdometry(c, Iso3::Identity()), std::invalid_argument);
  c = MarsConfig{};
  c.imu_tilt_std = -0.01;
  EXPECT_THROW(MarsOdometry(c, Iso3::Identity()), std::invalid_argument);
  c = MarsConfig{};
  c.convergence_rotation = -1e-4;
  EXPECT_THROW(MarsOdometry(c, Iso3::Identity()), std::invalid_argument);
  EXPECT_THROW(parse_robust_loss("tukey"), std::invalid_argument);
}

// The pool (MarsConfig::workers) splits surfel building, association, the
// keyframe insertion and deskewing over threads; every sum is still taken in
// one order, so the estimates are the same bit for bit for any thread count,
// through keyframes and a recentring of the local map. A simulated flight
// stays reproducible on any machine, and the campaign's results hold.
TEST(MarsOdometry, EstimatesDoNotDependOnTheNumberOfWorkers) {
  const synth::BoxWorld world = synth::box_room();
  const synth::Flight f = fast_room_flight();
  std::vector<std::vector<OdometryEstimate>> runs;
  std::vector<std::vector<Vec3f>> deskewed;
  for (int workers : {1, 2, 3}) {
    synth::Recorder rec{&world, {}, f};
    MarsConfig cfg;
    cfg.workers = workers;
    cfg.keyframe_distance = 0.5;  // half the default: more keyframes, and a recentring, in a short flight
    MarsOdometry odo(cfg, f.T_base_lidar);
    runs.push_back(fly(&odo, &rec, 90).estimates);
    deskewed.push_back(odo.deskewed_last_scan(rec.scan(89)));
    EXPECT_GE(odo.local_map().rebuilds(), 2) << "the flight should recentre the map at least once after the start";
    EXPECT_GT(odo.keyframes_added(), 10);
  }
  for (size_t w = 1; w < runs.size(); ++w) {
    ASSERT_EQ(runs[w].size(), runs[0].size());
    for (size_t k = 0; k < runs[0].size(); ++k) {
      const OdometryEstimate &a = runs[0][k], &b = runs[w][k];
      ASSERT_EQ(a.pose.position, b.pose.position) << "workers " << w + 1 << ", scan " << k;
      ASSERT_EQ(a.pose.orientation.coeffs(), b.pose.orientation.coeffs()) << "workers " << w + 1 << ", scan " << k;
      ASSERT_EQ(a.covariance, b.covariance) << "workers " << w + 1 << ", scan " << k;
      ASSERT_EQ(a.degenerate, b.degenerate);
    }
    ASSERT_EQ(deskewed[w].size(), deskewed[0].size());
    EXPECT_TRUE(std::equal(deskewed[w].begin(), deskewed[w].end(), deskewed[0].begin()));
  }
}

namespace {
ScanProgress prefix_of(const Scan& s, double fraction) {
  ScanProgress p;
  p.seq = s.seq;
  p.stamp = s.stamp;
  p.period = s.period;
  p.points = s.points.data();
  p.count = static_cast<size_t>(fraction * static_cast<double>(s.points.size()));
  p.owner = std::shared_ptr<const void>(std::shared_ptr<const void>(), &s);  // the test keeps the scan alive
  return p;
}
// An offer may be turned away while the stream's thread holds its lock: retried until taken.
void offer(MarsOdometry* odo, const ScanProgress& p) {
  for (int tries = 0; tries < 1000000; ++tries) {
    if (odo->offer(p)) return;
    std::this_thread::yield();
  }
  ADD_FAILURE() << "offer of sweep " << p.seq << " never taken in";
}
}  // namespace

// The next sweep offered while it is fired (as the flight loop does while the
// odometry registers the previous one): its finished segments are built in
// the background and only the rest when it is complete. The estimates are
// the same bit for bit, whether the background thread finished everything
// offered (drain) or raced the registration.
TEST(MarsOdometry, StreamedSweepsGiveTheSameEstimatesBitForBit) {
  const synth::BoxWorld world = synth::box_room();
  const synth::Flight f = fast_room_flight();
  constexpr int kScans = 40;
  synth::Recorder rec{&world, {}, f};
  std::vector<Scan> scans;
  for (int k = 0; k < kScans; ++k) scans.push_back(rec.scan(k));
  std::vector<std::vector<OdometryEstimate>> runs;
  std::vector<uint64_t> taken;
  for (int mode : {0, 1, 2}) {  // 0: not streamed, 1: streamed and drained, 2: streamed, racing
    MarsConfig cfg;
    cfg.keyframe_distance = 0.5;  // half the default: keyframes inserted while sweeps are streamed
    MarsOdometry odo(cfg, f.T_base_lidar);
    std::vector<OdometryEstimate> est;
    for (int k = 0; k < kScans; ++k) {
      const Scan& s = scans[static_cast<size_t>(k)];
      if (mode > 0) {
        offer(&odo, prefix_of(s, 0.3));
        offer(&odo, prefix_of(s, 0.7));
        offer(&odo, prefix_of(s, 0.95));
        if (mode == 1) odo.stream().drain();
      }
      odo.add_imu(attitude_at(rec, s));
      est.push_back(odo.process(s));
      // The next sweep's first part, offered while this one's keyframe may still be inserted.
      if (mode > 0 && k + 1 < kScans) offer(&odo, prefix_of(scans[static_cast<size_t>(k) + 1], 0.2));
    }
    runs.push_back(est);
    taken.push_back(odo.stream().segments_taken());
    EXPECT_GT(odo.keyframes_added(), 3);
  }
  EXPECT_EQ(taken[0], 0u);
  // Offered up to 95 %: all but the last segment of each of the 16 is final.
  EXPECT_GE(taken[1], static_cast<uint64_t>(kScans) * 14);
  for (size_t m = 1; m < runs.size(); ++m)
    for (size_t k = 0; k < runs[0].size(); ++k) {
      ASSERT_EQ(runs[0][k].pose.position, runs[m][k].pose.position) << "mode " << m << ", scan " << k;
      ASSERT_EQ(runs[0][k].pose.orientation.coeffs(), runs[m][k].pose.orientation.coeffs()) << "mode " << m;
      ASSERT_EQ(runs[0][k].covariance, runs[m][k].covariance) << "mode " << m << ", scan " << k;
    }
}

// A bad point in the part that was streamed is found there, and process()
// rejects the scan naming the same point as without streaming. A streamed
// sweep that is never processed (dropped) does not get in the way.
TEST(MarsOdometry, StreamedBadPointIsRejectedLikeAnyOther) {
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec{&world, {}, synth::line(Vec3(0, 0, 1.5), Vec3(1, 0, 0), 0.3, 0.0)};
  const Scan s0 = rec.scan(0), s1 = rec.scan(1), s2 = rec.scan(2), s3 = rec.scan(3);
  Scan bad = s1;
  bad.points[200].z = std::nanf("");
  std::string plain, streamed;
  MarsConfig strict;
  strict.input.drop_invalid = false;  // the NaN is rejected, not dropped
  {
    MarsOdometry odo(strict, Iso3::Identity());
    odo.process(s0);
    try {
      odo.process(bad);
    } catch (const std::invalid_argument& e) {
      plain = e.what();
    }
  }
  MarsOdometry odo(strict, Iso3::Identity());
  odo.process(s0);
  offer(&odo, prefix_of(bad, 0.5));
  odo.stream().drain();
  try {
    odo.process(bad);
  } catch (const std::invalid_argument& e) {
    streamed = e.what();
  }
  EXPECT_NE(plain.find("point 200 has a NaN"), std::string::npos) << plain;
  EXPECT_EQ(streamed, plain);
  offer(&odo, prefix_of(s2, 0.6));  // dropped on the way: never processed
  offer(&odo, prefix_of(s3, 0.6));
  ScanProgress orphan = prefix_of(s3, 0.8);
  orphan.owner.reset();  // nothing would keep its points alive: refused
  EXPECT_FALSE(odo.offer(orphan));
  odo.stream().drain();
  EXPECT_NO_THROW(odo.process(s3));
  EXPECT_GE(odo.stream().segments_taken(), 8u);
}

namespace {
// Hovering in the room, then a hard yaw: the rate steps from 0 to 2.5 rad/s
// within 50 ms at t = 1 s, as a gust or a pilot's stick would make it.
double hard_yaw_rate(double t) {
  const double s = std::clamp((t - 1.0) / 0.05, 0.0, 1.0);
  return 2.5 * s * s * (3.0 - 2.0 * s);
}
double hard_yaw_angle(double t) {
  // The integral of hard_yaw_rate, in 1 ms steps (exact enough for a test).
  double a = 0.0;
  for (double u = 0.0005; u < t; u += 0.001) a += hard_yaw_rate(u) * 0.001;
  return a;
}
synth::Flight hard_yaw_flight() {
  synth::Flight f;
  f.base = [](double t) {
    Iso3 T = Iso3::Identity();
    T.translation() = Vec3(0.0, 0.0, 1.5);
    T.linear() = Eigen::AngleAxisd(hard_yaw_angle(t), Vec3::UnitZ()).toRotationMatrix();
    return T;
  };
  f.T_base_lidar = mount();
  return f;
}
struct HardYawRun {
  double yaw_error = 0.0;         ///< rad, at the last sweep
  double worst_prediction = 0.0;  ///< rad, the largest turn a registration had to add to its prediction
};
HardYawRun fly_hard_yaw(bool gyro) {
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec{&world, {}, hard_yaw_flight()};
  MarsConfig cfg;
  cfg.imu_rotation_prediction = gyro;
  MarsOdometry odo(cfg, mount());
  HardYawRun run;
  for (int k = 0; k < 18; ++k) {
    const Scan s = rec.scan(k);
    // The IMU at 200 Hz up to the sweep's end: the true rate and attitude.
    for (int i = 0; i < 20; ++i) {
      ImuSample imu;
      imu.t = s.stamp + 0.005 * (i + 1);
      imu.angular_velocity = Vec3(0, 0, hard_yaw_rate(imu.t));
      imu.orientation = Quat(rec.flight.base(imu.t).rotation());
      odo.add_imu(imu);
    }
    const OdometryEstimate e = odo.process(s);
    const Iso3 d = rec.flight.base(0.0).inverse() * rec.flight.base(e.t);
    run.yaw_error = Eigen::AngleAxisd(d.rotation().transpose() * e.pose.iso().rotation()).angle();
    if (k > 0) run.worst_prediction = std::max(run.worst_prediction, odo.last_prediction_error().second);
  }
  return run;
}
}  // namespace

// The gyro's rotation between sweeps is the prediction: through a hard yaw
// (0.25 rad more per sweep than a constant rate predicts) the registration
// has about a degree to add to it, where the constant rate is off by most of
// the jump (and the coarse alignment has to find it in the data).
TEST(MarsOdometry, GyroPredictsAHardYaw) {
  const HardYawRun with = fly_hard_yaw(true);
  const HardYawRun without = fly_hard_yaw(false);
  std::printf("hard yaw: with gyro final error %.3f deg, worst prediction %.2f deg; constant rate %.3f deg, %.2f deg\n",
              with.yaw_error * 180 / M_PI, with.worst_prediction * 180 / M_PI, without.yaw_error * 180 / M_PI,
              without.worst_prediction * 180 / M_PI);
  EXPECT_LT(with.yaw_error, 0.5 * M_PI / 180);
  EXPECT_LT(with.worst_prediction, 2.0 * M_PI / 180);  // the spline's control points only approximate the turn
  EXPECT_GT(without.worst_prediction, 5.0 * M_PI / 180);
  EXPECT_LT(with.worst_prediction, 0.25 * without.worst_prediction);
}

// The accelerometer levels the first sweep where the IMU gives no attitude.
TEST(MarsOdometry, BareImuLevelsTheMapFromTheAccelerometer) {
  const synth::BoxWorld world = synth::box_room();
  synth::Flight f = fast_room_flight();
  const Iso3 tilt(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
  f.base = [b = f.base, tilt](double t) { return b(t) * tilt; };
  synth::Recorder rec{&world, {}, f};
  MarsConfig cfg;
  MarsOdometry bare(cfg, mount());
  ImuSample imu;
  imu.t = 0.0;
  imu.has_orientation = false;
  imu.specific_force = rec.flight.base(0.0).rotation().transpose() * Vec3(0, 0, 9.81);  // at rest: +g up
  bare.add_imu(imu);
  bare.process(rec.scan(0));
  // The map's up is the world's: the first sensor pose carries the 0.2 rad roll.
  const Eigen::Matrix3d R0 = bare.spline().sample(0.0).q.toRotationMatrix() * mount().rotation().transpose();
  const Vec3 up_in_base = R0.transpose() * Vec3::UnitZ();
  const Vec3 truth = rec.flight.base(0.0).rotation().transpose() * Vec3::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up_in_base.dot(truth))), 0.01);
}

// The covariance in flight: each sweep's estimate is a registration against
// the local map, so its error is measured against the truth moved by the
// error of the map's newest keyframe (the map's own drift is no error of
// this sweep's). Over the fast room flight the mean NEES of that error is
// of the reported covariance's size: over-confident by at most two, and
// pessimistic by at most four (measured: 1.9; with residual_correlation 1,
// every residual independent, 7.5; counting every level too, as before,
// doubled the NEES on the pairs of test_pair_registration). In flight the
// window's other sweeps, the motion prior and the IMU's tilt prior add
// information a sweep's own surfels do not count (measured: 1.9, where
// independent pairs give 6.5). Consecutive sweeps share a keyframe, so the
// errors are correlated and the band is wider than a chi-square interval.
TEST(MarsOdometry, CovarianceMatchesTheErrorsInFlight) {
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec{&world, {}, fast_room_flight()};
  MarsConfig cfg;
  cfg.keyframe_distance = 0.5;
  MarsOdometry odo(cfg, mount());
  Iso3 anchor_est = Iso3::Identity(), anchor_true = Iso3::Identity();
  const double t0 = 0.1;  // the first sweep's end: the estimates' origin
  const Iso3 T_true0 = rec.flight.base(t0);
  double sum = 0;
  int n = 0, keyframes = 0;
  for (int k = 0; k < 60; ++k) {
    const Scan s = rec.scan(k);
    odo.add_imu(attitude_at(rec, s));
    const OdometryEstimate e = odo.process(s);
    const Iso3 est = e.pose.iso(), truth = T_true0.inverse() * rec.flight.base(e.t);
    if (odo.keyframes_added() != keyframes) {  // this sweep anchors the map from now on
      keyframes = odo.keyframes_added();
      anchor_est = est;
      anchor_true = truth;
      continue;
    }
    const Iso3 expected = anchor_est * anchor_true.inverse() * truth;
    Eigen::Matrix<double, 6, 1> err;
    err.head<3>() = est.translation() - expected.translation();
    const Eigen::AngleAxisd d(est.rotation() * expected.rotation().transpose());
    err.tail<3>() = d.angle() * d.axis();
    sum += err.dot(e.covariance.ldlt().solve(err));
    ++n;
  }
  ASSERT_GT(n, 20);
  const double mean = sum / n;
  std::printf("in flight: mean NEES %.2f over %d sweeps between %d keyframes (honest: 6)\n", mean, n, keyframes);
  EXPECT_GT(mean, 6.0 / 4.0) << "the covariance is too pessimistic in flight";
  EXPECT_LT(mean, 6.0 * 2.0) << "the covariance is too confident in flight";
}
