// The input filter: what a real sensor gives that no registration should use.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "input_filter.hpp"

using kestrel::Iso3;
using kestrel::LidarPoint;
using kestrel::Scan;
using kestrel::Vec3;
using namespace kestrel::odom;

namespace {
LidarPoint at(float x, float y, float z, float t = 0.0f) {
  LidarPoint p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.time = t;
  return p;
}
Scan scan_of(std::vector<LidarPoint> pts) {
  Scan s;
  s.seq = 3;
  s.stamp = 2.0;
  s.points = std::move(pts);
  return s;
}
}  // namespace

TEST(InputFilter, KeepsAGoodSweepWithoutACopy) {
  const Scan s = scan_of({at(5, 0, 0), at(0, 5, 0, 0.01f), at(0, 0, 5, 0.02f)});
  Scan out;
  out.seq = 99;
  FilterCounts c;
  EXPECT_FALSE(filter_scan(s, InputFilterConfig(), Iso3::Identity(), &out, &c));
  EXPECT_EQ(out.seq, 99u);  // untouched
  EXPECT_EQ(c.total(), 0u);
}

TEST(InputFilter, DropsZeroNaNAndRepeatedReturnsKeepingOrderAndTimes) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Scan s = scan_of({at(5, 0, 0, 0.0f), at(0, 0, 0, 0.01f), at(nan, 1, 1, 0.02f), at(3, 3, 3, 0.03f),
                          at(3, 3, 3, 0.03f), at(7, 1, 0, 0.04f)});
  Scan out;
  FilterCounts c;
  ASSERT_TRUE(filter_scan(s, InputFilterConfig(), Iso3::Identity(), &out, &c));
  ASSERT_EQ(out.points.size(), 3u);
  EXPECT_EQ(out.points[0].x, 5.0f);
  EXPECT_EQ(out.points[1].x, 3.0f);
  EXPECT_FLOAT_EQ(out.points[1].time, 0.03f);
  EXPECT_EQ(out.points[2].x, 7.0f);
  EXPECT_EQ(c.invalid, 3u);
  EXPECT_EQ(out.seq, 3u);
  EXPECT_EQ(out.stamp, 2.0);
}

TEST(InputFilter, WithoutDropInvalidANaNIsLeftForTheChecksToName) {
  InputFilterConfig cfg;
  cfg.drop_invalid = false;
  const Scan s = scan_of({at(5, 0, 0), at(std::numeric_limits<float>::quiet_NaN(), 0, 0)});
  Scan out;
  FilterCounts c;
  EXPECT_FALSE(filter_scan(s, cfg, Iso3::Identity(), &out, &c));
}

TEST(InputFilter, MinimumRangeAndTheAirframeBoxInBaseLink) {
  InputFilterConfig cfg;
  cfg.min_range = 0.5;
  cfg.self_min = Vec3(-0.4, -0.4, -0.1);
  cfg.self_max = Vec3(0.4, 0.4, 0.3);
  // The LiDAR hangs 0.3 m under base_link: a prop 0.35 m above it and 0.3 m
  // out is inside the box, farther than the minimum range.
  Iso3 T_base_lidar = Iso3::Identity();
  T_base_lidar.translation() = Vec3(0, 0, -0.3);
  const Scan s = scan_of({at(0.2f, 0, 0), at(0.3f, 0.0f, 0.45f), at(0.3f, 0.0f, 0.75f), at(4, 0, 0)});
  Scan out;
  FilterCounts c;
  ASSERT_TRUE(filter_scan(s, cfg, T_base_lidar, &out, &c));
  ASSERT_EQ(out.points.size(), 2u);  // above the box, and the wall
  EXPECT_FLOAT_EQ(out.points[0].z, 0.75f);
  EXPECT_EQ(c.near, 1u);
  EXPECT_EQ(c.airframe, 1u);
  cfg.self_min.x() = 1.0;  // min beyond max: no box
  FilterCounts c2;
  ASSERT_TRUE(filter_scan(s, cfg, T_base_lidar, &out, &c2));
  EXPECT_EQ(c2.airframe, 0u);
  EXPECT_EQ(out.points.size(), 3u);
}

TEST(InputFilter, VoxelDownsampleKeepsTheFirstReturnOfEachVoxel) {
  InputFilterConfig cfg;
  cfg.voxel = 1.0;
  const Scan s = scan_of({at(5.1f, 0.1f, 0, 0.0f), at(5.9f, 0.5f, 0.2f, 0.01f), at(6.2f, 0.1f, 0, 0.02f),
                          at(-5.5f, 0.1f, 0, 0.03f)});
  Scan out;
  FilterCounts c;
  ASSERT_TRUE(filter_scan(s, cfg, Iso3::Identity(), &out, &c));
  ASSERT_EQ(out.points.size(), 3u);
  EXPECT_FLOAT_EQ(out.points[0].time, 0.0f);
  EXPECT_FLOAT_EQ(out.points[1].x, 6.2f);
  EXPECT_EQ(c.voxel, 1u);
}

TEST(InputFilter, IsolatedReturnsGoWhenAskedTheWallStays) {
  // A wall 6 m ahead on 8 rings x 64 columns (1024 a turn), and one return
  // at 2.5 m in front of it, as smoke gives: the only one with no neighbour.
  Scan s;
  for (int ring = 0; ring < 8; ++ring)
    for (int col = 0; col < 64; ++col) {
      const double az = (col - 32) * 2 * M_PI / 1024, el = (ring - 4) * 0.0123;
      const double r = ring == 4 && col == 32 ? 2.5 : 6.0 / (std::cos(az) * std::cos(el));
      LidarPoint p = at(float(r * std::cos(el) * std::cos(az)), float(r * std::cos(el) * std::sin(az)),
                        float(r * std::sin(el)), 1e-5f * float(col));
      p.ring = uint16_t(ring);
      p.column = uint16_t(col);
      s.points.push_back(p);
    }
  InputFilterConfig cfg;
  cfg.self_max = Vec3(-1, -1, -1);  // no airframe box
  Scan out;
  FilterCounts c;
  EXPECT_FALSE(filter_scan(s, cfg, Iso3::Identity(), &out, &c)) << "off by default";
  cfg.isolated.min_neighbours = 3;
  ASSERT_TRUE(filter_scan(s, cfg, Iso3::Identity(), &out, &c));
  EXPECT_EQ(c.isolated, 1u);
  EXPECT_EQ(out.points.size(), s.points.size() - 1);
  for (const LidarPoint& p : out.points) EXPECT_GT(p.x, 5.0f);
}

TEST(InputFilter, ValidateNamesTheField) {
  InputFilterConfig cfg;
  cfg.min_range = -1;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
  cfg = InputFilterConfig();
  cfg.voxel = std::nan("");
  try {
    cfg.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("voxel"), std::string::npos);
  }
}
