// The real-data regression suite of the odometry plugins (issue: LiDAR
// odometry that holds on real scans): real KITTI and Newer College clouds,
// registered through the same path as `kestrel register`. No synthetic
// geometry here: every scene is a real scan.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>

#include "kestrel/slots/odometry.hpp"
#include "kestrel/testing/recording_context.hpp"
#include "real_lidar.hpp"

namespace kestrel::real_data {
namespace {

/// Prediction errors of up to 1 m and 15 degrees, in the source's frame
/// (about the source sensor, so the translation error is |t| exactly).
struct Perturbation {
  const char* name;
  Vec3 t, axis;
  double angle;
};
const std::vector<Perturbation>& perturbations() {
  static const std::vector<Perturbation> p = {
      {"1 m forward, yaw +15", {1.0, 0.0, 0.0}, {0, 0, 1}, 15 * kDeg},
      {"1 m left, yaw -15", {0.0, -1.0, 0.0}, {0, 0, 1}, -15 * kDeg},
      {"1 m up, roll 15", {0.0, 0.0, 1.0}, {1, 0, 0}, 15 * kDeg},
      {"1 m diagonal, 15 about (1,1,1)", Vec3(1.0, 1.0, -1.0).normalized(), {1, 1, 1}, 15 * kDeg},
      {"1 m back-left, 15 about a tilted axis", {-0.6, 0.8, 0.0}, {0.3, -0.3, 0.9}, 15 * kDeg},
      {"0.3 m, yaw 5", {0.3, 0.2, 0.1}, {0, 0, 1}, 5 * kDeg},
  };
  return p;
}

class RealRegistration : public ::testing::TestWithParam<std::string> {};

// (a) KITTI submaps: from the truth perturbed by up to 1 m and 15 degrees,
// each consecutive pair converges to within 5 cm and 0.5 degrees.
TEST_P(RealRegistration, KittiSubmapsFromPerturbedTruth) {
  KESTREL_REQUIRE_REAL_DATA(dir);
  const std::string kitti = dir + "/kitti_07_submaps/";
  const std::vector<Iso3> poses = read_poses(kitti + "poses.txt");
  ASSERT_EQ(poses.size(), 5u);
  std::vector<Scan> maps;
  for (int i = 0; i < 5; ++i) maps.push_back(read_cloud(kitti + "00000" + std::to_string(i) + ".pcd"));
  double worst_p = 0, worst_r = 0;
  for (int i = 0; i + 1 < 5; ++i) {
    const Iso3 truth = poses[i].inverse() * poses[i + 1];
    for (const Perturbation& p : perturbations()) {
      const Iso3 initial = truth * make_pose(p.t, p.axis, p.angle);
      const cli::ScanPairResult r = register_with(GetParam(), maps[i], maps[i + 1], initial);
      const PoseError e = error_of(r.T_target_source, truth);
      std::printf("  %s kitti %d<-%d, %-38s error %6.3f m %6.3f deg\n", GetParam().c_str(), i, i + 1, p.name,
                  e.position, e.rotation / kDeg);
      EXPECT_LT(e.position, 0.05) << "pair " << i << "<-" << i + 1 << ", " << p.name;
      EXPECT_LT(e.rotation, 0.5 * kDeg) << "pair " << i << "<-" << i + 1 << ", " << p.name;
      worst_p = std::max(worst_p, e.position);
      worst_r = std::max(worst_r, e.rotation);
    }
  }
  std::printf("%s kitti submaps, 4 pairs x %zu perturbations: worst error %.3f m, %.3f deg\n", GetParam().c_str(),
              perturbations().size(), worst_p, worst_r / kDeg);
}

/// A cloud seen again from a displaced sensor: target and source are
/// different halves of its points, so no point is in both; the source is in
/// the displaced sensor's frame (D: that sensor in the target's frame).
void split_and_move(const Scan& cloud, const Iso3& D, Scan* target, Scan* source) {
  *target = cloud;
  *source = cloud;
  target->points.clear();
  source->points.clear();
  for (size_t k = 0; k < cloud.points.size(); ++k) {
    LidarPoint p = cloud.points[k];
    if (k % 2 == 0) {
      target->points.push_back(p);
      continue;
    }
    const Vec3 q = D.inverse() * Vec3(p.x, p.y, p.z);
    p.x = static_cast<float>(q.x());
    p.y = static_cast<float>(q.y());
    p.z = static_cast<float>(q.z());
    source->points.push_back(p);
  }
}

struct Motion {
  Vec3 t, axis;
  double angle;
};
const std::vector<Motion>& motions() {
  static const std::vector<Motion> m = {{{0.05, 0.0, 0.0}, {0, 0, 1}, 0.0},
                                        {{0.1, 0.15, 0.0}, {0, 0, 1}, 3 * kDeg},
                                        {{-0.3, 0.4, 0.1}, {0.2, 0.1, 1.0}, 7 * kDeg},
                                        {{0.0, 0.0, 0.6}, {1, 0, 0}, 10 * kDeg},
                                        {{0.8, -0.6, 0.0}, {0, 0, 1}, -15 * kDeg},
                                        {{-0.7, -0.7, 0.14}, {0.1, -0.2, 1.0}, 15 * kDeg}};
  return m;
}

/// `cloud` seen again from the sensor moved by `m`, registered from "no motion".
struct SeenAgain {
  Iso3 D;                  ///< the truth: the source sensor in the target's frame
  cli::ScanPairResult r;
  PoseError e;
};
SeenAgain seen_again(const std::string& plugin, const Scan& cloud, const Motion& m) {
  SeenAgain out;
  out.D = make_pose(m.t, m.axis, m.angle);
  Scan target, source;
  split_and_move(cloud, out.D, &target, &source);
  out.r = register_with(plugin, target, source, Iso3::Identity());
  out.e = error_of(out.r.T_target_source, out.D);
  return out;
}

std::string short_name(const std::string& path) {
  return std::filesystem::path(path).parent_path().filename().string() + "/" +
         std::filesystem::path(path).filename().string();
}

// (c) Real geometry, known motion: each real OS1 sweep (the Newer College
// sweeps, raw and deskewed) is seen again from a sensor displaced by
// 0.05-1 m and 0-15 degrees, predicted not to have moved at all.
TEST_P(RealRegistration, RealSweepSeenFromAKnownDisplacement) {
  KESTREL_REQUIRE_REAL_DATA(dir);
  std::vector<std::string> clouds;
  for (const char* kind : {"deskewed_0", "raw_0"})
    for (int i = 0; i < 3; ++i) clouds.push_back(dir + "/newer_college_06/" + kind + std::to_string(i) + ".pcd");
  double worst_p = 0, worst_r = 0, nees_sum = 0;
  int cases = 0;
  for (const std::string& path : clouds) {
    const Scan cloud = read_cloud(path);  // a raw sweep too: as geometry it is as real as any
    for (const Motion& m : motions()) {
      const SeenAgain seen = seen_again(GetParam(), cloud, m);
      const PoseError& e = seen.e;
      const double n = nees(seen.r, seen.D);
      nees_sum += n;
      ++cases;
      std::printf("  %s %-34s moved %.2f m %5.1f deg: error %6.3f m %6.3f deg, NEES %.1f\n", GetParam().c_str(),
                  short_name(path).c_str(), m.t.norm(), std::abs(m.angle) / kDeg, e.position, e.rotation / kDeg, n);
      EXPECT_LT(e.position, 0.05) << short_name(path) << " moved " << m.t.transpose() << ", " << m.angle / kDeg;
      EXPECT_LT(e.rotation, 0.5 * kDeg) << short_name(path) << " moved " << m.t.transpose() << ", " << m.angle / kDeg;
      worst_p = std::max(worst_p, e.position);
      worst_r = std::max(worst_r, e.rotation);
    }
  }
  std::printf("%s real sweeps, %zu sweeps x %zu motions: worst error %.3f m, %.3f deg, mean NEES %.2f (honest: 6)\n",
              GetParam().c_str(), clouds.size(), motions().size(), worst_p, worst_r / kDeg, nees_sum / cases);
  // (The NEES is printed, not asserted: target and source here are
  // interleaved halves of one cloud, sampled far more alike than two sweeps
  // ever are, so the errors are smaller than any real pair's. The covariance
  // is checked on independent simulated pairs: test_pair_registration.)
}

// The same on the KITTI submaps (merged, thinned street scenes): a straight
// street leaves its own axis weakly constrained, and thinned points give
// MARS few fine surfels. There the estimate must say so: within 5 cm and
// 0.5 degrees, or, where it reports that 5 cm is beyond it (degenerate, or a
// position std above 5/3 cm), a position error its covariance accounts for
// (squared Mahalanobis distance below the chi-square 99.9 % bound, 3 dof).
TEST_P(RealRegistration, KittiSubmapSeenFromAKnownDisplacement) {
  KESTREL_REQUIRE_REAL_DATA(dir);
  int degenerate = 0;
  double worst_p = 0;
  for (int i = 0; i < 5; ++i) {
    const std::string path = dir + "/kitti_07_submaps/00000" + std::to_string(i) + ".pcd";
    const Scan cloud = read_cloud(path);
    for (const Motion& m : motions()) {
      const SeenAgain seen = seen_again(GetParam(), cloud, m);
      const cli::ScanPairResult& r = seen.r;
      const PoseError& e = seen.e;
      const Vec3 d = r.T_target_source.translation() - seen.D.translation();
      const double m2 = d.dot(r.covariance.topLeftCorner<3, 3>().inverse() * d);
      std::printf("  %s %-34s moved %.2f m %5.1f deg: error %6.3f m %6.3f deg%s (Mahalanobis^2 %.1f)\n",
                  GetParam().c_str(), short_name(path).c_str(), m.t.norm(), std::abs(m.angle) / kDeg, e.position,
                  e.rotation / kDeg, r.degenerate ? ", degenerate" : "", m2);
      EXPECT_LT(e.rotation, 0.5 * kDeg) << short_name(path) << " moved " << m.t.transpose();
      // The estimate's own word that 5 cm is beyond it: a degenerate flag, or
      // a position std whose largest axis puts 5 cm within three sigmas.
      const Eigen::Matrix3d position_cov = r.covariance.topLeftCorner<3, 3>();
      const double worst_std = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(position_cov).eigenvalues()(2));
      if (e.position >= 0.05 && (r.degenerate || worst_std > 0.05 / 3.0)) {
        ++degenerate;
        EXPECT_LT(m2, 16.27) << short_name(path) << ": the error is not within the reported covariance";
      } else {
        EXPECT_LT(e.position, 0.05) << short_name(path) << " moved " << m.t.transpose();
      }
      worst_p = std::max(worst_p, e.position);
    }
  }
  std::printf("%s kitti submaps, 5 x %zu motions: worst error %.3f m, %d beyond 5 cm and within the reported covariance\n",
              GetParam().c_str(), motions().size(), worst_p, degenerate);
}

INSTANTIATE_TEST_SUITE_P(Plugins, RealRegistration, ::testing::Values("mars", "gicp"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// The case that showed the problem first: `kestrel odometry` over two
// sweeps, the second seen from a pose moved by a known amount, from rest.
// mars predicts no motion and its spline cannot jump; the coarse alignment
// finds the jump and the trajectory restarts at the second sweep. That
// sweep is then alone on its trajectory, its pose read at its end, where
// the spline's velocity is not yet pinned by a next sweep: 10 cm, not the
// 5 cm of a pair registration (measured: 1.6-7.9 cm, 0.04-0.47 deg).
TEST(RealSequence, MarsFromRestRecoversAKnownJump) {
  KESTREL_REQUIRE_REAL_DATA(dir);
  const std::vector<Motion> jumps = {{{0.2, 0.0, 0.0}, {0, 0, 1}, 0.0},
                                     {{0.3, 0.0, 0.0}, {0, 0, 1}, 0.0},
                                     {{0.0, 0.0, 0.0}, {0, 0, 1}, 10 * kDeg},
                                     {{0.45, -0.2, 0.05}, {0, 0, 1}, 3 * kDeg},
                                     {{0.7, 0.5, 0.1}, {0.1, 0.1, 1.0}, 15 * kDeg}};
  static PluginRegistry registry;
  double worst_p = 0, worst_r = 0;
  for (int i = 0; i < 3; ++i) {
    const Scan cloud = read_cloud(dir + "/newer_college_06/deskewed_0" + std::to_string(i) + ".pcd");
    for (const Motion& m : jumps) {
      const Iso3 D = make_pose(m.t, m.axis, m.angle);
      Scan first, second;
      split_and_move(cloud, D, &first, &second);
      first.stamp = 0.0;
      second.stamp = 0.1;
      second.seq = 1;
      std::shared_ptr<Odometry> odo = registry.create<Odometry>("odometry", std::string("mars"));
      kestrel::testing::RecordingContext ctx;
      const PluginInfo& info = registry.find("odometry", std::string("mars"));
      odo->configure(Params::defaults(*info.schema), ctx);
      odo->activate();
      odo->on_scan(first);
      const std::optional<OdometryEstimate> est = odo->on_scan(second);
      ASSERT_TRUE(est.has_value());
      const PoseError e = error_of(est->pose.iso(), D);
      std::printf("  %s sequence deskewed_0%d, jump %.2f m %4.1f deg: error %6.3f m %6.3f deg\n", std::string("mars").c_str(), i,
                  m.t.norm(), std::abs(m.angle) / kDeg, e.position, e.rotation / kDeg);
      EXPECT_LT(e.position, 0.10) << "deskewed_0" << i << " jump " << m.t.transpose();
      EXPECT_LT(e.rotation, 0.5 * kDeg) << "deskewed_0" << i << " jump " << m.t.transpose();
      worst_p = std::max(worst_p, e.position);
      worst_r = std::max(worst_r, e.rotation);
    }
  }
  std::printf("%s two-sweep sequences from rest, 3 sweeps x %zu jumps: worst error %.3f m, %.3f deg\n",
              std::string("mars").c_str(), jumps.size(), worst_p, worst_r / kDeg);
}


// (b) Newer College: one raw (motion-distorted) OS1 sweep registered, in
// continuous time, onto its own deskewed cloud from the 180-degree frame
// rotation alone. Index-wise, the sweep's points must land on their deskewed
// twins better than a constant-velocity interpolation between the source's
// fitted start and end transforms does (README of the data).
TEST(RealDeskew, NewerCollegeRawOntoDeskewed) {
  KESTREL_REQUIRE_REAL_DATA(dir);
  const double constant_velocity_median[3] = {0.105, 0.045, 0.131};
  for (int i = 0; i < 3; ++i) {
    const std::string base = dir + "/newer_college_06/";
    const Scan raw = read_cloud(base + "raw_0" + std::to_string(i) + ".pcd");
    const Scan deskewed = read_cloud(base + "deskewed_0" + std::to_string(i) + ".pcd");
    ASSERT_EQ(raw.points.size(), deskewed.points.size()) << "the clouds must be index-aligned";
    ASSERT_GT(raw.points.back().time, 0.09f) << "raw_0" << i << " must carry per-point times";
    const Iso3 flip = make_pose(Vec3::Zero(), Vec3::UnitZ(), M_PI);
    const cli::ScanPairResult r = register_with("mars", deskewed, raw, flip, true);
    ASSERT_EQ(r.source_in_target.size(), raw.points.size());
    std::vector<double> d(raw.points.size());
    double sq = 0;
    for (size_t k = 0; k < d.size(); ++k) {
      const LidarPoint& q = deskewed.points[k];
      d[k] = (r.source_in_target[k].cast<double>() - Vec3(q.x, q.y, q.z)).norm();
      sq += d[k] * d[k];
    }
    const double rmse = std::sqrt(sq / static_cast<double>(d.size()));
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    const double median = d[d.size() / 2];
    std::printf("mars newer_college raw_0%d -> deskewed_0%d: index-wise RMSE %.3f m, median %.3f m "
                "(constant velocity %.3f m)\n",
                i, i, rmse, median, constant_velocity_median[i]);
    EXPECT_LT(rmse, 0.1) << "raw_0" << i;
    EXPECT_LT(median, constant_velocity_median[i]) << "raw_0" << i;
  }
}

}  // namespace
}  // namespace kestrel::real_data
