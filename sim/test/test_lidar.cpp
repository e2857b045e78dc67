// The rotating LiDAR: scan shape, noise, dropouts, own-body mask, motion distortion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numeric>

#include "kestrel/sim/lidar.hpp"
#include "lidar_test_world.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

using kestrel::sim::testing::closed_room;
using kestrel::sim::testing::ideal;

LidarModel::PoseFn still(const Vec3& p = Vec3::Zero()) {
  return [p](double) {
    Iso3 T = Iso3::Identity();
    T.translation() = p;
    return T;
  };
}

double range(const LidarPoint& p) { return std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z); }

}  // namespace

TEST(LidarShape, Os0DefaultsAreThePapersSensor) {
  const LidarModel m{LidarConfig{}};
  EXPECT_EQ(m.config().rings, 128);
  EXPECT_EQ(m.config().columns, 1024);
  EXPECT_NEAR(m.elevation(0), -M_PI / 4, 1e-12);
  EXPECT_NEAR(m.elevation(127), M_PI / 4, 1e-12);
  EXPECT_NEAR(m.elevation(64) - m.elevation(63), M_PI / 2 / 127, 1e-12);
  EXPECT_NEAR(m.column_time(1023), 0.1 * 1023 / 1024, 1e-12);
  EXPECT_DOUBLE_EQ(m.config().period(), 0.1);
}

TEST(LidarShape, EveryBeamReturnsInAClosedRoomWithItsRingAndColumnAngles) {
  const auto world = closed_room();
  const LidarModel m(ideal());
  Rng rng(1);
  const Scan s = m.sweep(*world, still(), 0.0, rng);
  ASSERT_EQ(s.points.size(), size_t(128 * 1024));
  std::vector<int> per_column(1024, 0);
  for (const LidarPoint& p : s.points) {
    ++per_column[p.column];
    const double el = std::atan2(double(p.z), std::hypot(double(p.x), double(p.y)));
    ASSERT_NEAR(el, m.elevation(p.ring), 1e-5);
    double az = std::atan2(double(p.y), double(p.x));
    if (az < 0) az += 2 * M_PI;
    ASSERT_NEAR(std::remainder(az - m.azimuth(p.column), 2 * M_PI), 0.0, 1e-5);
  }
  for (int c = 0; c < 1024; ++c) ASSERT_EQ(per_column[c], 128) << c;
}

TEST(LidarShape, PointTimesAreMonotonicAndSpanTheSweep) {
  const auto world = closed_room();
  const LidarModel m{LidarConfig{}};
  Rng rng(2);
  const Scan s = m.sweep(*world, still(Vec3(0, 0, 1)), 3.0, rng, 7);
  EXPECT_EQ(s.seq, 7u);
  EXPECT_DOUBLE_EQ(s.stamp, 3.0);
  EXPECT_DOUBLE_EQ(s.end_time(), 3.1);
  ASSERT_GT(s.points.size(), 90000u);
  for (size_t i = 1; i < s.points.size(); ++i) {
    ASSERT_GE(s.points[i].time, s.points[i - 1].time);
    ASSERT_GE(s.points[i].column, s.points[i - 1].column);
  }
  EXPECT_GE(s.points.front().time, 0.f);
  EXPECT_LT(s.points.back().time, 0.1f);
  EXPECT_GT(s.points.back().time, 0.099f);
}

TEST(LidarNoise, RangeNoiseHasTheConfiguredSigma) {
  const auto world = closed_room();
  LidarConfig c = ideal();
  c.range_noise = 0.015;
  const LidarModel noisy(c), clean(ideal());
  Rng r1(3), r2(3);
  const Scan a = noisy.sweep(*world, still(), 0.0, r1), b = clean.sweep(*world, still(), 0.0, r2);
  ASSERT_EQ(a.points.size(), b.points.size());
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < a.points.size(); ++i) {
    const double e = range(a.points[i]) - range(b.points[i]);
    sum += e;
    sum2 += e * e;
  }
  const double n = double(a.points.size());
  EXPECT_NEAR(sum / n, 0.0, 0.0005);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.015, 0.0005);
}

TEST(LidarNoise, DropoutFractionAndGrazingLoss) {
  const auto world = closed_room();
  LidarConfig c = ideal();
  c.dropout = 0.03;
  Rng rng(4);
  const Scan s = LidarModel(c).sweep(*world, still(), 0.0, rng);
  const double kept = double(s.points.size()) / (128 * 1024);
  EXPECT_NEAR(kept, 0.97, 0.003);
  c.grazing_cos = 0.3;  // now grazing returns on the floor and ceiling go too
  Rng rng2(4);
  const Scan g = LidarModel(c).sweep(*world, still(), 0.0, rng2);
  EXPECT_LT(g.points.size(), s.points.size());
}

TEST(LidarRange, NothingOutsideMinAndMaxRange) {
  WorldSpec spec;
  spec.name = "far";
  spec.ground_z = -0.2;  // ground partly closer than 0.3 m
  spec.boxes.push_back({Vec3(60, 0, 0), Vec3(1, 200, 200), 0.0});  // beyond 50 m
  World w(spec);
  Rng rng(5);
  const Scan s = LidarModel(LidarConfig{}).sweep(w, still(), 0.0, rng);
  ASSERT_GT(s.points.size(), 1000u);
  for (const LidarPoint& p : s.points) {
    ASSERT_GE(range(p), 0.3);
    ASSERT_LE(range(p), 50.0);
  }
}

TEST(LidarMask, OwnBodyBlocksUpperBeamsOnly) {
  const LidarModel m{LidarConfig{}};
  int masked = 0, masked_below = 0;
  for (int c = 0; c < 1024; ++c)
    for (int r = 0; r < 128; ++r)
      if (m.masked(r, c)) {
        ++masked;
        if (m.elevation(r) < 0) ++masked_below;
      }
  // The LiDAR hangs under the airframe: the body covers the top of its view.
  EXPECT_GT(masked, 1024 * 10);
  EXPECT_EQ(masked_below, 0);
  LidarConfig off;
  off.mask_body = false;
  const LidarModel n(off);
  for (int r = 0; r < 128; ++r) EXPECT_FALSE(n.masked(r, 0));
  EXPECT_THROW(m.masked(128, 0), std::invalid_argument);
}

TEST(LidarMask, NoPointsOfTheBodyInAScan) {
  const auto world = closed_room();
  LidarConfig c;
  const LidarModel m(c);
  Rng rng(6);
  const Scan s = m.sweep(*world, still(), 0.0, rng);
  for (const LidarPoint& p : s.points) {
    const Vec3 in_base = c.extrinsic * Vec3(p.x, p.y, p.z);
    ASSERT_FALSE(c.body.contains(in_base));
    ASSERT_FALSE(m.masked(p.ring, p.column));
  }
  EXPECT_LT(s.points.size(), size_t(128 * 1024 * 0.9));
}

TEST(LidarDistortion, WallScannedWhileMovingAtOneMetrePerSecond) {
  // A wall at x = 10; the LiDAR moves along +x at v = 1 m/s during the sweep.
  // Each point's wall distance is 10 - v * (its own time): the scan is skewed
  // by v * dt between the first and the last column.
  WorldSpec spec;
  spec.name = "wall";
  spec.has_ground = false;
  spec.boxes.push_back({Vec3(10.5, 0, 0), Vec3(1, 100, 100), 0.0});
  World w(spec);
  const double v = 1.0, t0 = 2.0;
  auto moving = [&](double t) {
    Iso3 T = Iso3::Identity();
    T.translation() = Vec3(v * (t - t0), 0, 0);
    return T;
  };
  Rng rng(8);
  const Scan s = LidarModel(ideal()).sweep(w, moving, t0, rng);
  double first = 0, last = 0;
  int nf = 0, nl = 0;
  for (const LidarPoint& p : s.points) {
    if (std::abs(p.y) > 5.0 || p.x <= 0) continue;
    ASSERT_NEAR(p.x, 10.0 - v * p.time, 2e-4);
    if (p.column < 8) first += p.x, ++nf;
    if (p.column >= 1016) last += p.x, ++nl;
  }
  ASSERT_GT(nf, 0);
  ASSERT_GT(nl, 0);
  const double dt = 0.1 * (1016 + 1023) / 2.0 / 1024 - 0.1 * 3.5 / 1024;
  EXPECT_NEAR(first / nf - last / nl, v * dt, 1e-3);
}

TEST(LidarDeterminism, SameSeedSamePointsOtherSeedOthers) {
  const auto world = closed_room();
  const LidarModel m{LidarConfig{}};
  Rng a(11), b(11), c(12);
  const Scan sa = m.sweep(*world, still(), 0.0, a), sb = m.sweep(*world, still(), 0.0, b), sc = m.sweep(*world, still(), 0.0, c);
  ASSERT_EQ(sa.points.size(), sb.points.size());
  EXPECT_EQ(0, std::memcmp(sa.points.data(), sb.points.data(), sa.points.size() * sizeof(LidarPoint)));
  EXPECT_TRUE(sa.points.size() != sc.points.size() ||
              std::memcmp(sa.points.data(), sc.points.data(), sa.points.size() * sizeof(LidarPoint)) != 0);
}

TEST(LidarConfig, BadValuesAreNamed) {
  LidarConfig c;
  c.rings = 0;
  try {
    LidarModel m(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rings"), std::string::npos);
  }
  c = {};
  c.dropout = 1.0;
  EXPECT_THROW(LidarModel{c}, std::invalid_argument);
  c = {};
  c.max_range = 0.1;
  EXPECT_THROW(LidarModel{c}, std::invalid_argument);
}

TEST(LidarActor, PersonAppearsInTheScanWhereItIs) {
  WorldSpec spec;
  spec.name = "person";
  spec.ground_z = -1.5;
  ActorSpec a;
  a.waypoints = {{0.0, Vec3(4, 0, -1.5)}};
  spec.actors.push_back(a);
  World w(spec);
  Rng rng(9);
  const Scan s = LidarModel(ideal()).sweep(w, still(), 0.0, rng);
  int on_person = 0;
  for (const LidarPoint& p : s.points)
    if (std::hypot(p.x - 4.0, double(p.y)) < 0.31 && p.z > -1.49) ++on_person;
  EXPECT_GT(on_person, 50);
}

// Cast column by column as time passes, a sweep has exactly the points of
// one cast at its end, and never fires a column before its instant.
TEST(LidarIncremental, ColumnByColumnGivesTheSweepsPoints) {
  const auto world = closed_room();
  LidarModel m{LidarConfig{}};
  const LidarModel::PoseFn moving = [](double t) {
    Iso3 T = Iso3::Identity();
    T.translation() = Vec3(0.8 * t, -0.3 * t, 0.2 * t);
    T.linear() = Eigen::AngleAxisd(0.5 * t, Vec3::UnitZ()).toRotationMatrix();
    return T;
  };
  Rng r1(5), r2(5);
  const Scan whole = m.sweep(*world, moving, 2.0, r1, 3);
  LidarModel::SweepInProgress part(m, 2.0, r2, 3);
  for (double t = 2.0; t < 2.1; t += 0.0173) {
    part.cast_before(*world, moving, t);
    EXPECT_FALSE(part.complete());
  }
  part.cast_before(*world, moving, 2.1);  // the last column fires before the sweep's end
  EXPECT_TRUE(part.complete());
  const Scan pieced = part.finish(*world, moving);
  EXPECT_EQ(pieced.seq, 3u);
  EXPECT_EQ(pieced.stamp, 2.0);
  ASSERT_EQ(whole.points.size(), pieced.points.size());
  EXPECT_EQ(0, std::memcmp(whole.points.data(), pieced.points.data(), whole.points.size() * sizeof(LidarPoint)));

  Rng r3(5);
  LidarModel::SweepInProgress early(m, 2.0, r3, 3);
  early.cast_before(*world, moving, 2.04);
  const Scan first = early.finish(*world, [](double t) -> Iso3 {
    if (t < 2.04) throw std::logic_error("column fired twice");
    return Iso3::Identity();
  });
  EXPECT_GT(first.points.size(), whole.points.size() / 4);
}
