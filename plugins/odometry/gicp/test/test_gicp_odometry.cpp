#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "constant_velocity.hpp"
#include "flight.hpp"
#include "gicp_odometry.hpp"
#include "gicp_pair.hpp"
#include "scan_matcher.hpp"
#include "trajectory_metrics.hpp"

using namespace kestrel;
using kestrel::gicp::GicpConfig;
using kestrel::gicp::GicpOdometry;

namespace {
constexpr double kDeg = M_PI / 180.0;

Iso3 pose(const Vec3& p, double yaw) {
  Iso3 T = Iso3::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

Iso3 pose(const Vec3& p, const Vec3& axis, double angle) {
  Iso3 T = Iso3::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = p;
  return T;
}

double angle_deg(const Iso3& a, const Iso3& b) { return Quat(a.rotation()).angularDistance(Quat(b.rotation())) / kDeg; }

/// A sweep from a sensor held still at T_world_lidar.
Scan still_sweep(const synth::BoxWorld& world, const Iso3& T_world_lidar, double stamp, uint64_t seq,
                 double max_range = 50.0) {
  synth::LidarSpec spec;
  spec.max_range = max_range;
  std::mt19937_64 rng(seq + 11);
  return synth::sweep(world, spec, [&](double) { return T_world_lidar; }, stamp, seq, &rng);
}

std::vector<Vec3f> points_of(const Scan& s) {
  std::vector<Vec3f> out;
  for (const LidarPoint& p : s.points) out.emplace_back(p.x, p.y, p.z);
  return out;
}

/// Scan-to-scan registration of a still sensor moved by D, from the guess `guess`.
gicp::MatchResult match_moved(const synth::BoxWorld& world, const Iso3& A, const Iso3& D, const Iso3& guess,
                              const GicpConfig& cfg, double max_range = 50.0) {
  gicp::ScanMatcher matcher(cfg);
  matcher.set_target(points_of(still_sweep(world, A, 0.0, 0, max_range)));
  return matcher.align(points_of(still_sweep(world, A * D, 0.1, 1, max_range)), guess);
}

/// The odometry flown through the room along `flight` for `sweeps` sweeps
/// (the IMU's attitude at each sweep's start): its ATE and its rejected sweeps.
struct RoomFlight {
  double ate = 0.0;
  int rejected = 0;
};
RoomFlight fly_room(const synth::Flight& flight, const GicpConfig& cfg, int sweeps) {
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec{&world, {}, flight};
  GicpOdometry odo(cfg, Iso3::Identity());
  std::vector<StampedPose> truth, est;
  RoomFlight out;
  for (int k = 0; k < sweeps; ++k) {
    const Scan s = rec.scan(k);
    ImuSample imu;
    imu.t = s.stamp;
    imu.orientation = Quat(rec.flight.base(s.stamp).rotation());
    odo.add_imu(imu);
    const OdometryEstimate e = odo.process(s);
    out.rejected += e.note.find("rejected") != std::string::npos ? 1 : 0;
    est.push_back({e.t, e.pose});
    truth.push_back({e.t, Pose::from_iso(rec.flight.base(e.t))});
  }
  out.ate = odom::absolute_trajectory_error(odom::associate(truth, est)).rmse;
  return out;
}

/// ATE of the odometry over 3 s of `flight` in the room, with deskew_passes = passes.
double flight_ate(const synth::Flight& flight, int passes) {
  GicpConfig cfg;
  cfg.deskew_passes = passes;
  return fly_room(flight, cfg, 30).ate;
}
}  // namespace

TEST(GicpOdometry, RegistersTwoStandingScans) {
  const synth::BoxWorld world = synth::box_room();
  synth::LidarSpec spec;
  std::mt19937_64 rng(5);
  const Iso3 A = pose(Vec3(-1.0, 0.5, 1.5), 0.2);
  const Iso3 B = A * pose(Vec3(0.15, -0.1, 0.03), 0.04);
  // Each sweep is taken standing, the jump between them is instantaneous: a
  // re-deskew pass would (rightly, for a real sensor) spread it over the sweep.
  GicpConfig cfg;
  cfg.deskew_passes = 1;
  GicpOdometry odo(cfg, Iso3::Identity());
  ImuSample imu;
  imu.orientation = Quat(A.rotation());
  odo.add_imu(imu);
  odo.process(synth::sweep(world, spec, [&](double) { return A; }, 0.0, 0, &rng));
  const OdometryEstimate e = odo.process(synth::sweep(world, spec, [&](double) { return B; }, 0.1, 1, &rng));
  // Estimates are relative to the first pose A.
  const Iso3 rel_est = A * e.pose.iso();
  EXPECT_LT((rel_est.translation() - B.translation()).norm(), 0.02);
  EXPECT_LT(Quat(rel_est.rotation()).angularDistance(Quat(B.rotation())) * 180 / M_PI, 0.2);
  EXPECT_FALSE(e.degenerate) << e.note;
}

TEST(GicpOdometry, TracksShortFlightInRoom) {
  const RoomFlight f = fly_room(synth::lissajous(Vec3(0, 0, 2.0), 5.0, 3.0, 0.5, 1.0, 0.8), GicpConfig{}, 60);
  EXPECT_LT(f.ate, 0.10);
  EXPECT_EQ(f.rejected, 0);  // the checks pass a good flight
}

TEST(GicpOdometry, RejectsBadInput) {
  GicpOdometry odo(GicpConfig{}, Iso3::Identity());
  Scan s;
  s.stamp = 1.0;
  EXPECT_THROW(odo.process(s), std::invalid_argument);  // empty
  LidarPoint p;
  p.x = NAN;
  s.points.push_back(p);
  EXPECT_THROW(odo.process(s), std::invalid_argument);  // NaN
  for (auto bad : {+[](GicpConfig& c) { c.scan_voxel = 0; }, +[](GicpConfig& c) { c.min_inlier_ratio = 1.5; },
                   +[](GicpConfig& c) { c.max_inlier_rms = 0; }, +[](GicpConfig& c) { c.point_noise = -1; },
                   +[](GicpConfig& c) { c.deskew_passes = 0; }, +[](GicpConfig& c) { c.rotation_epsilon = 0; }}) {
    GicpConfig c;
    bad(c);
    EXPECT_THROW(GicpOdometry(c, Iso3::Identity()), std::invalid_argument);
  }
}

TEST(GicpOdometry, RejectsOutOfOrderScans) {
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec{&world, {}, synth::line(Vec3(0, 0, 1.5), Vec3(1, 0, 0), 0.2, 0.0)};
  GicpOdometry odo(GicpConfig{}, Iso3::Identity());
  odo.process(rec.scan(1));
  EXPECT_THROW(odo.process(rec.scan(0)), std::invalid_argument);
}

TEST(GicpOdometry, CorridorIsReportedDegenerate) {
  const synth::BoxWorld world = synth::corridor();
  synth::Recorder rec{&world, {}, synth::line(Vec3(-3, 0, 1.5), Vec3(1, 0, 0), 0.5, 0.0)};
  rec.spec.max_range = 20.0;
  GicpOdometry odo(GicpConfig{}, Iso3::Identity());
  int degenerate = 0;
  for (int k = 0; k < 6; ++k) degenerate += odo.process(rec.scan(k)).degenerate ? 1 : 0;
  EXPECT_GE(degenerate, 4);
}

// (a) PCL's GICP reports hasConverged() whenever it runs out of iterations:
// one iteration from 0.5 m and 10 degrees off must not count as converged.
TEST(GicpConvergence, OneIterationFarFromTruthIsRejected) {
  const synth::BoxWorld world = synth::box_room();
  const Iso3 A = pose(Vec3(-1.0, 0.5, 1.5), 0.2);
  const Iso3 D = pose(Vec3(0.4, -0.3, 0.0), Vec3(0.1, 0.1, 1.0), 10 * kDeg);
  GicpConfig one;
  one.max_iterations = 1;
  const gicp::MatchResult r = match_moved(world, A, D, Iso3::Identity(), one);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.accepted());
  EXPECT_NE(r.failure.find("max_iterations"), std::string::npos) << r.failure;
  // The control: with iterations to spare the same problem converges and passes.
  GicpConfig many;
  many.max_iterations = 100;
  const gicp::MatchResult ok = match_moved(world, A, D, Iso3::Identity(), many);
  EXPECT_TRUE(ok.converged) << ok.failure;
  EXPECT_TRUE(ok.accepted()) << ok.failure;
  EXPECT_LT(ok.iterations, 100);
  EXPECT_LT((ok.T.translation() - D.translation()).norm(), 0.02);
  EXPECT_GT(ok.fitness.inlier_ratio, 0.9);
  EXPECT_LT(ok.fitness.rms, 0.05);
}

// (a) A target that covers a sliver of what the source sees: GICP settles,
// but most of the source has nothing to lie on, and the fit is rejected.
TEST(GicpConvergence, TooLittleOverlapIsRejected) {
  const synth::BoxWorld world = synth::box_room();
  const Iso3 A = pose(Vec3(-1.0, 0.5, 1.5), 0.2);
  const Iso3 D = pose(Vec3(0.1, 0.05, 0.0), 0.02);
  std::vector<Vec3f> sliver;  // 40 degrees of azimuth of the target sweep
  for (const Vec3f& p : points_of(still_sweep(world, A, 0.0, 0)))
    if (std::abs(std::atan2(p.y(), p.x())) < 20 * kDeg) sliver.push_back(p);
  gicp::ScanMatcher matcher{GicpConfig{}};
  matcher.set_target(sliver);
  const gicp::MatchResult r = matcher.align(points_of(still_sweep(world, A * D, 0.1, 1)), D);
  EXPECT_LT(r.fitness.inlier_ratio, 0.3);
  EXPECT_FALSE(r.accepted());
  EXPECT_NE(r.failure.find("min_inlier_ratio"), std::string::npos) << r.failure;
}

// (a) In the sequence, a rejected alignment leaves the prediction, flagged.
TEST(GicpConvergence, RejectedSweepFallsBackToPrediction) {
  const synth::BoxWorld world = synth::box_room();
  const Iso3 A = pose(Vec3(-1.0, 0.5, 1.5), 0.2);
  const Iso3 D = pose(Vec3(0.4, -0.3, 0.0), Vec3(0.1, 0.1, 1.0), 10 * kDeg);
  GicpConfig one;
  one.max_iterations = 1;
  GicpOdometry odo(one, Iso3::Identity());
  odo.process(still_sweep(world, A, 0.0, 0));
  const OdometryEstimate e = odo.process(still_sweep(world, A * D, 0.1, 1));  // a jump the model cannot predict
  EXPECT_TRUE(e.degenerate);
  EXPECT_NE(e.note.find("GICP rejected"), std::string::npos) << e.note;
  // The prediction from a single pose: standing still at the first one.
  EXPECT_LT(e.pose.position.norm(), 1e-9);
  EXPECT_LT(e.pose.orientation.angularDistance(Quat::Identity()), 1e-9);
  // A prediction measures nothing, and its covariance says so.
  EXPECT_GT(std::sqrt(e.covariance(0, 0)), 100.0);
  EXPECT_GT(std::sqrt(e.covariance(5, 5)), 100.0);
}

// (b) In a corridor (along x, its ends out of range) the correspondences
// constrain y and z; along the axis only the noise does.
TEST(GicpInformation, LargerAcrossACorridorThanAlongIt) {
  const synth::BoxWorld world = synth::corridor();
  const Iso3 A = pose(Vec3(-3.0, 0.1, 1.5), 0.0);
  const Iso3 D = pose(Vec3(0.2, 0.0, 0.0), 0.0);
  const gicp::MatchResult r = match_moved(world, A, D, D, GicpConfig{}, 20.0);
  const Mat6& H = r.fitness.information;
  EXPECT_GT(r.fitness.inliers, 500u);
  EXPECT_GT(H(1, 1), 20 * H(0, 0)) << H;
  EXPECT_GT(H(2, 2), 20 * H(0, 0)) << H;
  // The same in the room: every axis constrained.
  const gicp::MatchResult room = match_moved(synth::box_room(), A, D, D, GicpConfig{});
  const Mat6& Hr = room.fitness.information;
  EXPECT_GT(Hr(0, 0), 0.1 * Hr(1, 1)) << Hr;
  EXPECT_GT(Hr(0, 0), 20 * H(0, 0));
  // And the weight is point_noise's: twice the noise, a quarter of the information.
  GicpConfig noisy;
  noisy.point_noise = 0.02;
  const gicp::MatchResult rn = match_moved(world, A, D, D, noisy, 20.0);
  EXPECT_NEAR(rn.fitness.information(1, 1), 0.25 * H(1, 1), 0.01 * H(1, 1));
}

// (c) Pair registration: a room scan seen again after a known motion, from
// a guess 0.5 m and 10 degrees off it, with a LiDAR mounted off base_link.
TEST(GicpPair, RecoversKnownMotionAndPlacesTheSource) {
  const synth::BoxWorld world = synth::box_room();
  const Iso3 T_base_lidar = pose(Vec3(0.1, 0.0, 0.08), Vec3(0, 1, 0), 5 * kDeg);
  const Iso3 A = pose(Vec3(-1.0, 0.5, 1.5), 0.2);                  // base_link of the target
  const Iso3 D = pose(Vec3(1.2, 0.6, 0.1), Vec3(0, 0, 1), 30 * kDeg);  // the truth, T_target_source
  const Iso3 error = pose(Vec3(0.3, -0.4, 0.0), Vec3(0.1, -0.1, 1.0), 10 * kDeg);
  ASSERT_NEAR(error.translation().norm(), 0.5, 1e-9);
  const Scan target = still_sweep(world, A * T_base_lidar, 0.0, 0);
  const Scan source = still_sweep(world, A * D * T_base_lidar, 0.1, 1);
  std::vector<Vec3f> placed;
  GicpConfig cfg;
  const OdometryEstimate e = gicp::register_pair(cfg, T_base_lidar, target, source, D * error, &placed);
  const Iso3 T = e.pose.iso();
  EXPECT_LT((T.translation() - D.translation()).norm(), 0.02) << T.translation().transpose();
  EXPECT_LT(angle_deg(T, D), 0.2);
  EXPECT_FALSE(e.degenerate) << e.note;
  EXPECT_DOUBLE_EQ(e.t, source.stamp);
  EXPECT_LT(std::sqrt(e.covariance(0, 0)), 0.01);
  // Each source point where the truth puts it in the target's base_link.
  ASSERT_EQ(placed.size(), source.points.size());
  std::vector<double> err;
  const Iso3 truth = D * T_base_lidar;
  for (size_t k = 0; k < placed.size(); ++k) {
    const LidarPoint& p = source.points[k];
    err.push_back((placed[k].cast<double>() - truth * Vec3(p.x, p.y, p.z)).norm());
  }
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() / 2], 0.02);
  EXPECT_LT(err[err.size() * 95 / 100], 0.04);
  // A bad scan is named.
  Scan bad = source;
  bad.points[3].y = NAN;
  try {
    gicp::register_pair(cfg, T_base_lidar, target, bad, Iso3::Identity(), nullptr);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("source scan"), std::string::npos) << ex.what();
  }
}

// (c) A pair that does not overlap enough gives back the guess, flagged.
TEST(GicpPair, RejectedPairReturnsTheGuess) {
  const synth::BoxWorld world = synth::box_room();
  const Iso3 A = pose(Vec3(-1.0, 0.5, 1.5), 0.2);
  Scan target = still_sweep(world, A, 0.0, 0);
  Scan sliver = target;
  sliver.points.clear();
  for (const LidarPoint& p : target.points)
    if (std::abs(std::atan2(p.y, p.x)) < 20 * kDeg) sliver.points.push_back(p);
  const Scan source = still_sweep(world, A * pose(Vec3(0.1, 0, 0), 0.0), 0.1, 1);
  const Iso3 guess = pose(Vec3(0.12, 0.01, 0), 0.01);
  const OdometryEstimate e = gicp::register_pair(GicpConfig{}, Iso3::Identity(), sliver, source, guess, nullptr);
  EXPECT_TRUE(e.degenerate);
  EXPECT_NE(e.note.find("GICP rejected"), std::string::npos) << e.note;
  EXPECT_LT((e.pose.iso().translation() - guess.translation()).norm(), 1e-6);
  EXPECT_GT(std::sqrt(e.covariance(0, 0)), 100.0);
}

// (c) The pair's basin (GicpConfig::pair_*): a street of houses either side
// with 4 m gaps between them, seen by a 32-beam sensor, from a guess 1 m and
// 15 degrees about the vertical off the truth. One GICP alignment from the
// guess finds too little within its 1 m gate and settles beside the truth
// (rejected: the guess comes back); the coarse-to-fine schedule from the
// three starts about the vertical recovers it, either way round.
synth::BoxWorld street() {
  synth::BoxWorld w;
  auto box = [](double x0, double y0, double z0, double x1, double y1, double z1) {
    Box b;
    b.min = Vec3(x0, y0, z0);
    b.max = Vec3(x1, y1, z1);
    return b;
  };
  w.solids.push_back(box(-200, -200, -1, 200, 200, 0));  // the road
  for (int i = -6; i < 6; ++i) {
    const double x = 12.0 * i;
    w.solids.push_back(box(x, 7, 0, x + 8, 15, 6 + (i & 1)));
    w.solids.push_back(box(x + 3, -15, 0, x + 11, -7, 7 - (i & 1)));
  }
  return w;
}

TEST(GicpPair, ScheduleRecoversFifteenDegreesAndAMetre) {
  const synth::BoxWorld world = street();
  synth::LidarSpec spec;
  spec.beams = 32;
  spec.vfov_deg = 40;
  spec.max_range = 60;
  std::mt19937_64 rng(3);
  const Iso3 A = pose(Vec3(0.0, 0.0, 1.8), 0.0);
  const Iso3 D = pose(Vec3(1.0, 0.2, 0.0), 3 * kDeg);  // the truth, T_target_source
  const Scan target = synth::sweep(world, spec, [&](double) { return A; }, 0.0, 0, &rng);
  const Scan source = synth::sweep(world, spec, [&](double) { return A * D; }, 0.1, 1, &rng);
  GicpConfig one_stage;
  one_stage.pair_coarse_stages = 0;
  one_stage.pair_yaw_start = 0;
  for (const Iso3& error : {pose(Vec3(1, 0, 0), 15 * kDeg), pose(Vec3(0, -1, 0), -15 * kDeg)}) {
    const Iso3 guess = D * error;
    const OdometryEstimate e = gicp::register_pair(GicpConfig{}, Iso3::Identity(), target, source, guess, nullptr);
    EXPECT_LT((e.pose.iso().translation() - D.translation()).norm(), 0.02) << e.note;
    EXPECT_LT(angle_deg(e.pose.iso(), D), 0.2);
    EXPECT_FALSE(e.degenerate) << e.note;
    EXPECT_LT(std::sqrt(e.covariance(0, 0)), 0.01);  // the final stage's information
    const OdometryEstimate off = gicp::register_pair(one_stage, Iso3::Identity(), target, source, guess, nullptr);
    EXPECT_GT((off.pose.iso().translation() - D.translation()).norm(), 0.5);
    EXPECT_TRUE(off.degenerate);
    EXPECT_NE(off.note.find("GICP rejected"), std::string::npos) << off.note;
  }
  GicpConfig bad;
  bad.pair_coarse_voxel = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// The motion model: through two poses, and exact for a straight flight
// while yawing (so the deskewed sweep is the world as seen from its end).
TEST(ConstantVelocity, DeskewsAStraightYawingFlightExactly) {
  const synth::BoxWorld world = synth::box_room();
  const Iso3 start = pose(Vec3(-2, 0, 1.5), 0.3);
  const Vec3 v(1.5, 0.5, 0.1);
  const double rate = 2.0;
  const auto truth = [&](double t) {
    Iso3 T = start;
    T.translation() += v * t;
    T.linear() = start.rotation() * Eigen::AngleAxisd(rate * t, Vec3::UnitZ()).toRotationMatrix();
    return T;
  };
  const gicp::ConstantVelocity m = gicp::ConstantVelocity::through(0.9, truth(0.9), 1.0, truth(1.0));
  for (double t : {0.9, 1.0, 1.1}) {
    EXPECT_LT((m.at(t).translation() - truth(t).translation()).norm(), 1e-9);
    EXPECT_LT(angle_deg(m.at(t), truth(t)), 1e-6);
  }
  synth::LidarSpec spec;
  spec.range_noise = 0.0;
  std::mt19937_64 rng(3);
  const Scan s = synth::sweep(world, spec, truth, 1.0, 10, &rng);
  const std::vector<Vec3f> d = m.deskew(s, s.end_time());
  const Iso3 end = truth(s.end_time());
  double worst = 0;
  for (size_t k = 0; k < s.points.size(); ++k) {
    const LidarPoint& p = s.points[k];
    const Vec3 world_point = truth(s.stamp + p.time) * Vec3(p.x, p.y, p.z);
    worst = std::max(worst, (end * d[k].cast<double>() - world_point).norm());
  }
  EXPECT_LT(worst, 1e-4);
}

// (d) A sweep's own motion is known only once it is registered: re-deskewing
// with it must beat deskewing with the previous sweeps' motion while the
// yaw rate keeps changing (from rest, up to 2 rad/s and back, 5 rad/s^2).
TEST(GicpDeskew, SecondPassReducesErrorWhileTurningFast) {
  synth::Flight f;
  f.base = [](double t) {
    Iso3 T = Iso3::Identity();
    T.translation() = Vec3(-3.0 + 0.8 * (t - std::sin(1.5 * t) / 1.5), 0.3 * (1 - std::cos(1.5 * t)), 2.0);
    T.linear() = Eigen::AngleAxisd(0.8 * (1 - std::cos(2.5 * t)), Vec3::UnitZ()).toRotationMatrix();
    return T;
  };
  const double one = flight_ate(f, 1), two = flight_ate(f, 2);
  std::printf("ATE while turning fast: deskew_passes 1: %.4f m, 2: %.4f m\n", one, two);
  EXPECT_LT(two, 0.7 * one);
}
