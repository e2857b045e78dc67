// The simulator as a whole: sample schedule, determinism, truth, collisions,
// kinematic mode, and scans consistent with the truth they were taken along.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "kestrel/sim/simulator.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

const std::string kWorlds = std::string(KESTREL_SOURCE_DIR) + "/configs/worlds/";

WorldPtr wall_world() {
  // A wall across x = 5 (x in [4.9, 5.1]) and a post.
  WorldSpec s;
  s.name = "wall";
  s.boxes.push_back({Vec3(5, 0, 3), Vec3(0.2, 20, 6), 0.0});
  s.cylinders.push_back({Vec3(-3, 3, 0), 0.2, 4});
  return std::make_shared<World>(s);
}

struct Recording {
  std::vector<ScanPtr> scans;
  std::vector<ImuSample> imu;
};

/// Climbs, pitches and turns, with a command every `step`; each step's
/// advance is split into `pieces` calls (the sweep is cast piece by piece).
Recording fly(Simulator& sim, double until, double step = 0.02, int pieces = 1) {
  Recording r;
  for (double t = step; t <= until + 1e-9; t += step) {
    AttitudeCommand c;
    c.t = t;
    c.climb_rate = t < 2 ? 1.0 : 0.0;
    c.pitch = t > 2 ? 0.05 : 0.0;
    c.yaw_rate = t > 2.5 ? 0.3 : 0.0;
    sim.command(c);
    for (int j = 1; j <= pieces; ++j)
      sim.advance(j == pieces ? t : t - step + step * (j * j) / (pieces * pieces),  // uneven pieces
                  [&](ScanPtr s) { r.scans.push_back(s); }, [&](const ImuSample& m) { r.imu.push_back(m); });
  }
  return r;
}

Pose straight_line(double t, const Vec3& p0, const Vec3& v) {
  Pose p;
  p.position = p0 + t * v;
  return p;
}

}  // namespace

TEST(Simulator, OneSecondHasTenScansAndFiftyImuSamples) {
  Simulator sim(wall_world(), SimConfig{});
  std::vector<ScanPtr> scans;
  std::vector<double> imu_t;
  sim.advance(1.0, [&](ScanPtr s) { scans.push_back(s); }, [&](const ImuSample& m) { imu_t.push_back(m.t); });
  ASSERT_EQ(scans.size(), 10u);
  ASSERT_EQ(imu_t.size(), 50u);
  for (size_t i = 0; i < scans.size(); ++i) {
    EXPECT_EQ(scans[i]->seq, i);
    EXPECT_NEAR(scans[i]->stamp, 0.1 * i, 1e-12);
    EXPECT_LE(scans[i]->end_time(), 1.0 + 1e-12);
  }
  for (size_t i = 0; i < imu_t.size(); ++i) EXPECT_NEAR(imu_t[i], 0.02 * (i + 1), 1e-12);
  EXPECT_DOUBLE_EQ(sim.time(), 1.0);
}

TEST(Simulator, SamplesAreEmittedOnlyOnceAcrossManySmallAdvances) {
  Simulator sim(wall_world(), SimConfig{});
  int scans = 0, imu = 0;
  for (int k = 1; k <= 700; ++k) sim.advance(k * 0.00137, [&](ScanPtr) { ++scans; }, [&](const ImuSample&) { ++imu; });
  EXPECT_EQ(scans, int(0.95900 / 0.1));
  EXPECT_EQ(imu, int(0.95900 / 0.02));
  EXPECT_THROW(sim.advance(0.5, {}, {}), std::invalid_argument);
}

// The sweep under way is reported as it is fired: each report's points are
// final and sit where the finished scan keeps them, so that odometry can
// start on them in another thread while the sweep goes on.
TEST(Simulator, ProgressReportsAreTheFinishedScansFirstPoints) {
  Simulator sim(World::load(kWorlds + "indoor_gate.yaml"), SimConfig{});
  struct Report {
    ScanProgress p;
    std::vector<LidarPoint> copy;  // the points as they were when reported
  };
  std::vector<Report> reports;
  std::vector<ScanPtr> scans;
  for (int k = 1; k <= 100; ++k)  // 5 ms steps, as the flight loop takes them
    sim.advance(
        k * 0.005, [&](ScanPtr s) { scans.push_back(s); }, {}, {},
        [&](const ScanProgress& p) { reports.push_back({p, std::vector<LidarPoint>(p.points, p.points + p.count)}); });
  ASSERT_EQ(scans.size(), 5u);
  size_t checked = 0;
  for (const ScanPtr& s : scans) {
    size_t last = 0, n = 0;
    for (const Report& r : reports) {
      if (r.p.seq != s->seq) continue;
      ++n;
      EXPECT_EQ(r.p.stamp, s->stamp);
      EXPECT_EQ(r.p.period, s->period);
      EXPECT_EQ(r.p.points, s->points.data()) << "the report points into the scan's own storage";
      EXPECT_GT(r.p.count, last) << "only reports that add points";
      ASSERT_LT(r.p.count, s->points.size()) << "the finished scan is delivered as a scan, not as progress";
      last = r.p.count;
      EXPECT_EQ(0, std::memcmp(r.copy.data(), s->points.data(), r.copy.size() * sizeof(LidarPoint)));
      ++checked;
    }
    EXPECT_GE(n, 15u) << "a 0.1 s sweep in 5 ms steps is reported about 19 times";
  }
  EXPECT_GT(checked, 70u);
  // Without a scan listener nothing is cast, so nothing is reported either.
  Simulator quiet(wall_world(), SimConfig{});
  int quiet_reports = 0;
  quiet.advance(0.3, {}, {}, {}, [&](const ScanProgress&) { ++quiet_reports; });
  EXPECT_EQ(quiet_reports, 0);
}

TEST(Simulator, SameSeedIsBitForBitIdentical) {
  auto world = World::load(kWorlds + "indoor_gate.yaml");
  SimConfig cfg;
  cfg.wind.gust_sigma = 0.5;
  cfg.seed = 99;
  Simulator a(world, cfg), b(world, cfg);
  const Recording ra = fly(a, 3.0), rb = fly(b, 3.0);
  ASSERT_EQ(ra.scans.size(), 30u);
  ASSERT_EQ(ra.scans.size(), rb.scans.size());
  for (size_t i = 0; i < ra.scans.size(); ++i) {
    ASSERT_EQ(ra.scans[i]->points.size(), rb.scans[i]->points.size());
    ASSERT_EQ(0, std::memcmp(ra.scans[i]->points.data(), rb.scans[i]->points.data(),
                             ra.scans[i]->points.size() * sizeof(LidarPoint)));
  }
  ASSERT_EQ(ra.imu.size(), rb.imu.size());
  for (size_t i = 0; i < ra.imu.size(); ++i) {
    ASSERT_EQ(ra.imu[i].specific_force, rb.imu[i].specific_force);
    ASSERT_EQ(ra.imu[i].orientation.coeffs(), rb.imu[i].orientation.coeffs());
  }
  EXPECT_EQ(a.truth().pose.position, b.truth().pose.position);
}

TEST(Simulator, OtherSeedGivesOtherNoise) {
  auto world = wall_world();
  SimConfig cfg;
  cfg.seed = 1;
  Simulator a(world, cfg);
  cfg.seed = 2;
  Simulator b(world, cfg);
  const Recording ra = fly(a, 0.2), rb = fly(b, 0.2);
  EXPECT_NE(ra.imu[0].specific_force, rb.imu[0].specific_force);
}

TEST(Simulator, TakesOffAndHovers) {
  Simulator sim(wall_world(), SimConfig{});
  EXPECT_NEAR(sim.truth().pose.position.z(), 0.3, 1e-9);
  AttitudeCommand c;
  c.climb_rate = 1.0;
  sim.command(c);
  sim.advance(3.0, {}, {});
  c.climb_rate = 0.0;
  sim.command(c);
  sim.advance(6.0, {}, {});
  const double z = sim.truth().pose.position.z();
  EXPECT_GT(z, 2.8);
  sim.advance(10.0, {}, {});
  EXPECT_NEAR(sim.truth().pose.position.z(), z, 0.01);
  EXPECT_EQ(sim.collisions(), 0);
}

TEST(Simulator, ScriptedFlightIntoAWallIsACollision) {
  Simulator sim(wall_world(), SimConfig{});
  sim.set_kinematic([](double t) { return straight_line(t, Vec3(0, 0, 2), Vec3(1, 0, 0)); });
  sim.advance(4.0, {}, {});
  EXPECT_EQ(sim.collisions(), 0);
  EXPECT_NEAR(sim.clearance(), 0.9 - 0.5, 1e-3);
  sim.advance(5.0, {}, {});
  ASSERT_EQ(sim.collisions(), 1);
  EXPECT_TRUE(sim.in_collision());
  EXPECT_NEAR(sim.collision_events()[0].t, 4.4, 0.01);  // body surface reaches x = 4.9
  EXPECT_FALSE(sim.collision_events()[0].with_actor);
  sim.advance(8.0, {}, {});  // through the wall and out again: still one contact
  EXPECT_EQ(sim.collisions(), 1);
  EXPECT_FALSE(sim.in_collision());
}

TEST(Simulator, CommandedFlightIntoAWallIsACollision) {
  Simulator sim(wall_world(), SimConfig{});
  AttitudeCommand c;
  c.climb_rate = 1.0;
  sim.command(c);
  sim.advance(2.0, {}, {});
  c.climb_rate = 0.0;
  c.pitch = 0.2;
  sim.command(c);
  sim.advance(8.0, {}, {});
  EXPECT_GE(sim.collisions(), 1);
}

TEST(Simulator, PersonWalkingIntoTheHoveringVehicleIsAnActorCollision) {
  auto world = World::load(kWorlds + "indoor_gate.yaml");
  Simulator sim(world, SimConfig{});
  sim.set_kinematic([](double) { return straight_line(0, Vec3(0, 10, 1.0), Vec3::Zero()); });
  sim.advance(3.0, {}, {});  // she sets off at t = 0 s, 6.4 m away: 2.8 m to go
  EXPECT_EQ(sim.collisions(), 0);
  sim.advance(20.0, {}, {});
  ASSERT_EQ(sim.collisions(), 1);
  EXPECT_TRUE(sim.collision_events()[0].with_actor);
}

TEST(Simulator, TruthAtInterpolatesTheHistory) {
  Simulator sim(wall_world(), SimConfig{});
  auto circle = [](double t) {
    Pose p;
    p.position = Vec3(2 * std::cos(0.5 * t), 2 * std::sin(0.5 * t), 2);
    p.orientation = Quat(Eigen::AngleAxisd(0.5 * t, Vec3::UnitZ()));
    return p;
  };
  sim.set_kinematic(circle);
  sim.advance(3.0, {}, {});
  for (double t = 1.0; t < 3.0; t += 0.0371) {
    const TruthState s = sim.truth_at(t);
    EXPECT_NEAR((s.pose.position - circle(t).position).norm(), 0.0, 1e-6);
    EXPECT_NEAR(s.pose.orientation.angularDistance(circle(t).orientation), 0.0, 1e-6);
    EXPECT_NEAR(s.velocity.norm(), 1.0, 1e-4);
    EXPECT_NEAR(s.angular_velocity.z(), 0.5, 1e-4);
  }
  EXPECT_NEAR(sim.truth_at(-5.0).t, 0.0, 1e-12);  // clamped to the oldest kept state
}

TEST(Simulator, KinematicImuSeesTheScriptedAcceleration) {
  SimConfig cfg;
  cfg.imu.accel_noise_density = cfg.imu.accel_bias_walk = cfg.imu.accel_bias_initial = 0.0;
  Simulator sim(wall_world(), cfg);
  sim.set_kinematic([](double t) { return straight_line(0, Vec3(0.5 * 0.4 * t * t, 0, 2), Vec3::Zero()); });
  std::vector<ImuSample> imu;
  sim.advance(1.0, {}, [&](const ImuSample& m) { imu.push_back(m); });
  ASSERT_EQ(imu.size(), 50u);
  for (const ImuSample& m : imu) {
    EXPECT_NEAR(m.specific_force.x(), 0.4, 1e-4);
    EXPECT_NEAR(m.specific_force.z(), kGravity, 1e-4);
  }
}

TEST(Simulator, ScanPointsLieOnTheWorldWhenPlacedWithTheTruthAtTheirTime) {
  // The distortion is exactly the truth: re-placing each point with the pose at
  // its own time puts it on a surface (within the range noise).
  auto world = World::load(kWorlds + "indoor_gate.yaml");
  SimConfig cfg;
  cfg.lidar.range_noise = 0.0;
  Simulator sim(world, cfg);
  const Recording r = fly(sim, 4.0);
  const Scan& scan = *r.scans.back();  // moving forward and turning
  ASSERT_GT(sim.truth().velocity.norm(), 0.2);
  int checked = 0;
  for (size_t i = 0; i < scan.points.size(); i += 97) {
    const LidarPoint& p = scan.points[i];
    const Iso3 T = sim.truth_at(scan.stamp + p.time).pose.iso() * cfg.lidar.extrinsic;
    const Vec3 q = T * Vec3(p.x, p.y, p.z);
    ASSERT_LT(world->distance(q, scan.stamp + p.time), 2e-3) << i;
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

TEST(Simulator, NonFiniteCommandsAreRejectedAndTheLastOneHeld) {
  Simulator sim(wall_world(), SimConfig{});
  AttitudeCommand c;
  c.climb_rate = 1.0;
  sim.command(c);
  c.pitch = NAN;
  sim.command(c);
  EXPECT_EQ(sim.rejected_commands(), 1);
  sim.advance(3.0, {}, {});
  EXPECT_GT(sim.truth().pose.position.z(), 2.0);
  EXPECT_NEAR(sim.truth().pose.position.x(), 0.0, 1e-9);
}

TEST(Simulator, GnssHasAFixOutsideAndNoneInTheHall) {
  auto world = World::load(kWorlds + "indoor_gate.yaml");
  SimConfig cfg;
  cfg.gnss.enabled = true;
  Simulator sim(world, cfg);
  sim.set_kinematic([](double t) { return straight_line(t, Vec3(-10, 10, 2), Vec3(2, 0, 0)); });
  std::vector<GnssFix> fixes;
  sim.advance(12.0, {}, {}, [&](const GnssFix& f) { fixes.push_back(f); });
  ASSERT_FALSE(fixes.empty());
  EXPECT_LT(fixes.front().position.x(), 0.0);
  for (const GnssFix& f : fixes) EXPECT_LT(f.t, 6.5);  // past the gate (x > 3 m) no fix
}

TEST(Simulator, BadConfigIsNamed) {
  SimConfig cfg;
  cfg.physics_rate_hz = 50;
  EXPECT_THROW(Simulator(wall_world(), cfg), std::invalid_argument);
  cfg = {};
  cfg.body_radius = 0;
  EXPECT_THROW(Simulator(wall_world(), cfg), std::invalid_argument);
  EXPECT_THROW(Simulator(nullptr, SimConfig{}), std::invalid_argument);
}

TEST(Simulator, ScansAreTheSameWhetherOrNotEarlierOnesWereKept) {
  auto world = wall_world();
  Simulator a(world, SimConfig{}), b(world, SimConfig{});
  std::vector<ScanPtr> sa, sb;
  a.advance(1.0, [&](ScanPtr s) { sa.push_back(s); }, {});
  b.advance(0.5, {}, {});  // first five sweeps not cast
  b.advance(1.0, [&](ScanPtr s) { sb.push_back(s); }, {});
  ASSERT_EQ(sa.size(), 10u);
  ASSERT_EQ(sb.size(), 5u);
  EXPECT_EQ(sb[0]->seq, 5u);
  ASSERT_EQ(sa[7]->points.size(), sb[2]->points.size());
  EXPECT_EQ(0, std::memcmp(sa[7]->points.data(), sb[2]->points.data(), sa[7]->points.size() * sizeof(LidarPoint)));
  EXPECT_EQ(a.physics_steps(), 400u);
}

// The simulator casts a sweep's columns as soon as the path up to them is
// known (so that the flight loop overlaps the casting with odometry): how the
// flight is cut into advance() calls must not change a single point.
TEST(Simulator, ScansDoNotDependOnHowFinelyTheFlightIsAdvanced) {
  auto world = World::load(kWorlds + "indoor_gate.yaml");
  SimConfig cfg;
  cfg.wind.gust_sigma = 0.5;
  Simulator a(world, cfg), b(world, cfg);
  const Recording ra = fly(a, 3.0), rb = fly(b, 3.0, 0.02, 7);
  ASSERT_EQ(ra.scans.size(), 30u);
  ASSERT_EQ(rb.scans.size(), 30u);
  for (size_t i = 0; i < ra.scans.size(); ++i) {
    ASSERT_EQ(ra.scans[i]->points.size(), rb.scans[i]->points.size()) << "scan " << i;
    ASSERT_EQ(0, std::memcmp(ra.scans[i]->points.data(), rb.scans[i]->points.data(),
                             ra.scans[i]->points.size() * sizeof(LidarPoint))) << "scan " << i;
  }
  EXPECT_EQ(a.truth().pose.position, b.truth().pose.position);
}

// A sweep begun while someone listened and ended while nobody did is dropped;
// the scans after it are those of a run that kept them all.
TEST(Simulator, ASweepLeftUnheardMidwayLeavesLaterScansUnchanged) {
  auto world = wall_world();
  Simulator a(world, SimConfig{}), b(world, SimConfig{});
  std::vector<ScanPtr> sa, sb;
  a.advance(1.0, [&](ScanPtr s) { sa.push_back(s); }, {});
  b.advance(0.35, [&](ScanPtr s) { sb.push_back(s); }, {});  // the fourth sweep is half cast
  b.advance(0.55, {}, {});                                    // and ends unheard, as does the fifth
  b.advance(1.0, [&](ScanPtr s) { sb.push_back(s); }, {});
  ASSERT_EQ(sa.size(), 10u);
  ASSERT_EQ(sb.size(), 3u + 5u);
  EXPECT_EQ(sb[3]->seq, 5u);
  for (size_t i = 3; i < sb.size(); ++i) {
    ASSERT_EQ(sa[i + 2]->points.size(), sb[i]->points.size());
    EXPECT_EQ(0, std::memcmp(sa[i + 2]->points.data(), sb[i]->points.data(), sb[i]->points.size() * sizeof(LidarPoint)));
  }
}
