// The map's scan filters (issue 23, item 7) on the simulator's OS0-128 with
// its artefacts: the isolated-return filter (DROR) takes out the early
// returns of smoke as dense as the smoke hall's hot layer and keeps the
// room's walls, floor and ceiling behind and around it, but for returns seen
// at grazing incidence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "../../sim/test/lidar_test_world.hpp"
#include "kestrel/isolated_returns.hpp"
#include "kestrel/mixed_pixels.hpp"
#include "kestrel/sim/lidar.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

Iso3 at_origin(double) { return Iso3::Identity(); }

/// The OS0-128 with the realistic profile's range noise, footprint, mixed
/// pixels and calibration error (configs/profiles/realistic.yaml).
LidarConfig os0_realistic() {
  LidarConfig c;
  c.range_noise_per_m = 0.0005;
  c.beam_divergence = 0.0061;
  c.mixed_pixel_prob = 0.5;
  c.calibration_error = 0.0005;
  c.mask_body = false;
  return c;
}

/// The closed room with smoke filling x in [2, 6] at `rate` per metre.
WorldPtr smoky_room(double rate) {
  WorldSpec s = sim::testing::closed_room()->spec();
  SmokeSpec m;
  m.region = Box{Vec3(2, -10, -2), Vec3(6, 10, 8)};
  m.return_rate = rate;
  m.extinction = 0.5 * rate;  // as the smoke hall's
  s.smoke.push_back(m);
  return std::make_shared<World>(s);
}

struct Split {
  long smoke = 0, smoke_flagged = 0, surface = 0, surface_flagged = 0;
};

/// Which of the smoky sweep's returns came from the smoke (well short of the
/// room's surface along the same beam) and which of each the filter flags.
Split split(const Scan& smoky, const std::vector<uint8_t>& flag) {
  Rng r(1);
  std::map<std::pair<int, int>, double> surface_range;
  for (const LidarPoint& p : LidarModel(sim::testing::ideal()).sweep(*sim::testing::closed_room(), at_origin, 0.0, r).points)
    surface_range[{p.ring, p.column}] = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
  Split s;
  for (size_t i = 0; i < smoky.points.size(); ++i) {
    const LidarPoint& p = smoky.points[i];
    const auto it = surface_range.find({p.ring, p.column});
    if (it == surface_range.end()) continue;
    const double range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    const bool from_smoke = range < it->second - 0.25;
    (from_smoke ? s.smoke : s.surface) += 1;
    (from_smoke ? s.smoke_flagged : s.surface_flagged) += flag[i];
  }
  return s;
}

}  // namespace

TEST(IsolatedReturns, DenseSmokeGoesTheRoomStays) {
  Rng rng(23);
  const Scan smoky = LidarModel(os0_realistic()).sweep(*smoky_room(0.275), at_origin, 0.0, rng);
  IsolatedReturnFilter f;
  f.min_neighbours = 3;  // DROR's published setting
  const Split s = split(smoky, isolated_returns(smoky, f));
  std::printf("smoke 0.275 /m: %ld of %ld smoke returns flagged, %ld of %ld surface returns\n", s.smoke_flagged,
              s.smoke, s.surface_flagged, s.surface);
  ASSERT_GT(s.smoke, 5000);
  EXPECT_GT(double(s.smoke_flagged), 0.98 * double(s.smoke));
  // Behind the smoke the walls are seen through it at long range, many at
  // grazing angles (see the next test for where the losses are).
  EXPECT_LT(double(s.surface_flagged), 0.12 * double(s.surface));
}

TEST(IsolatedReturns, TheMixedPixelFilterAloneLeavesSmokeInTheMap) {
  // Why a second filter: smoke returns whose neighbours happen to lie at
  // about their range are not edge-on, and a few per cent of tens of
  // thousands is hundreds of phantom voxels a sweep.
  Rng rng(23);
  const Scan smoky = LidarModel(os0_realistic()).sweep(*smoky_room(0.275), at_origin, 0.0, rng);
  const Split s = split(smoky, mixed_pixels(smoky, 10 * M_PI / 180));
  std::printf("mixed-pixel filter: %ld of %ld smoke returns flagged\n", s.smoke_flagged, s.smoke);
  EXPECT_GT(s.smoke - s.smoke_flagged, 100);
}

TEST(IsolatedReturns, ASurfaceLosesReturnsOnlyAtGrazingIncidence) {
  // The room alone, the sensor off-centre so that ranges run from 1 to 18 m
  // and walls are seen at every incidence. The footprint and the mixed
  // pixels smear a grazing return's range, so it has no neighbour at its
  // own; seen face-on a surface keeps everything.
  Rng rng(24);
  const Vec3 sensor(-7, 4, 0);
  auto off_centre = [&](double) { return Iso3(Eigen::Translation3d(sensor)); };
  const Scan clear = LidarModel(os0_realistic()).sweep(*sim::testing::closed_room(), off_centre, 0.0, rng);
  IsolatedReturnFilter f;
  f.min_neighbours = 3;
  const std::vector<uint8_t> flag = isolated_returns(clear, f);
  long flagged = 0, steep = 0, steep_flagged = 0;
  for (size_t i = 0; i < clear.points.size(); ++i) {
    const LidarPoint& p = clear.points[i];
    const Vec3 beam(p.x, p.y, p.z), g = beam + sensor;
    // The room's faces: floor z = -2, ceiling z = 8, walls at x, y = +-10.
    const Vec3 normal = std::abs(g.z() + 2) < 0.3 || std::abs(g.z() - 8) < 0.3 ? Vec3::UnitZ()
                        : std::abs(std::abs(g.x()) - 10) < 0.3              ? Vec3::UnitX()
                                                                            : Vec3::UnitY();
    const bool below_60_deg = std::abs(beam.normalized().dot(normal)) > 0.5;
    flagged += flag[i];
    steep += below_60_deg;
    steep_flagged += below_60_deg && flag[i];
  }
  std::printf("clear room: %ld of %zu returns flagged; %ld of the %ld seen at under 60 deg\n", flagged,
              clear.points.size(), steep_flagged, steep);
  EXPECT_LT(double(flagged), 0.06 * double(clear.points.size()));
  EXPECT_LT(double(steep_flagged), 0.002 * double(steep));
}

TEST(IsolatedReturns, OffKeepsEverything) {
  Rng rng(25);
  const Scan smoky = LidarModel(os0_realistic()).sweep(*smoky_room(0.275), at_origin, 0.0, rng);
  for (uint8_t x : isolated_returns(smoky, IsolatedReturnFilter{})) ASSERT_EQ(x, 0);
}
