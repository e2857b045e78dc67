// The mixed-pixel filter (mixed_pixels.hpp): a return hanging between a
// foreground and a background along the ring goes, the edges' own returns,
// a wall seen face-on and the rings' ends stay.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/mixed_pixels.hpp"

using namespace kestrel;

namespace {

constexpr int kColumns = 360;

/// One ring of a sweep at elevation 0: column c at azimuth c degrees, at `range(c)` (<= 0: no return).
template <class RangeFn>
Scan ring(RangeFn range) {
  Scan s;
  for (int c = 0; c < kColumns; ++c) {
    const double r = range(c);
    if (r <= 0) continue;
    const double az = c * M_PI / 180;
    LidarPoint p;
    p.x = float(r * std::cos(az));
    p.y = float(r * std::sin(az));
    p.ring = 0;
    p.column = uint16_t(c);
    s.points.push_back(p);
  }
  return s;
}

}  // namespace

TEST(MixedPixels, AReturnBetweenForegroundAndBackgroundGoesTheEdgesStay) {
  // A pillar at 5 m over columns 100-110 in front of a wall at 20 m; column 111
  // straddles the pillar's edge and returns 12 m, between the two.
  const Scan s = ring([](int c) { return c >= 100 && c <= 110 ? 5.0 : c == 111 ? 12.0 : 20.0; });
  const std::vector<uint8_t> f = mixed_pixels(s, 10 * M_PI / 180);
  ASSERT_EQ(f.size(), s.points.size());
  int flagged = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    if (!f[i]) continue;
    ++flagged;
    EXPECT_EQ(s.points[i].column, 111);
  }
  EXPECT_EQ(flagged, 1);
}

TEST(MixedPixels, AWallSeenFaceOnAndMissingNeighboursAreKept) {
  // A circle around the sensor at 8 m with a gap: every segment is across its beam.
  const Scan s = ring([](int c) { return c > 200 && c < 210 ? 0.0 : 8.0; });
  for (uint8_t f : mixed_pixels(s, 10 * M_PI / 180)) EXPECT_EQ(f, 0);
}

TEST(MixedPixels, AWallSeenAtAGrazingAngleGoesBelowTheAngle) {
  // A straight wall 2 m to the side, y = 2: at azimuth a its range is 2 / sin(a).
  // Far along it the segments run within a few degrees of the beams.
  const Scan s = ring([](int c) { return c >= 3 && c <= 90 ? 2.0 / std::sin(c * M_PI / 180) : 0.0; });
  const std::vector<uint8_t> f = mixed_pixels(s, 10 * M_PI / 180);
  for (size_t i = 0; i < f.size(); ++i) {
    const int c = s.points[i].column;
    if (c > 4 && c < 9) {
      EXPECT_EQ(f[i], 1) << "column " << c << ": grazing, under 10 deg";
    } else if (c > 12 && c < 90) {
      EXPECT_EQ(f[i], 0) << "column " << c << ": over 10 deg";
    }
  }
}

TEST(MixedPixels, OffKeepsEverything) {
  const Scan s = ring([](int c) { return c == 111 ? 12.0 : 20.0; });
  for (uint8_t f : mixed_pixels(s, 0.0)) EXPECT_EQ(f, 0);
}

TEST(MixedPixels, AReturnAcrossAWallsTopGoesToo) {
  // One column, 32 rings 1 deg apart: a wall at 5 m up to ring 15, the
  // background at 20 m above it; ring 16 straddles the top and returns 12 m.
  Scan s;
  for (int r = 0; r < 32; ++r) {
    const double el = (r - 16) * M_PI / 180, range = r <= 15 ? 5.0 : r == 16 ? 12.0 : 20.0;
    for (int c = 0; c < 3; ++c) {  // three columns, so that azimuth neighbours exist and see a face-on wall
      const double az = (c - 1) * M_PI / 180;
      LidarPoint p;
      p.x = float(range * std::cos(el) * std::cos(az));
      p.y = float(range * std::cos(el) * std::sin(az));
      p.z = float(range * std::sin(el));
      p.ring = uint16_t(r);
      p.column = uint16_t(c);
      s.points.push_back(p);
    }
  }
  const std::vector<uint8_t> f = mixed_pixels(s, 10 * M_PI / 180);
  for (size_t i = 0; i < f.size(); ++i)
    EXPECT_EQ(f[i], s.points[i].ring == 16 ? 1 : 0) << "ring " << s.points[i].ring << " column " << s.points[i].column;
}
