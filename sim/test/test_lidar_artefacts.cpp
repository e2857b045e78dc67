// The LiDAR's real-sensor artefacts (issue 23, item 1), each measured against
// its parameter: range- and incidence-dependent noise, mixed pixels at depth
// edges, range- and reflectivity-dependent dropout, intrinsic calibration
// error, airframe returns, time-stamp jitter, lost packets and lost sweeps, and
// smoke (early returns and attenuation).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "kestrel/sim/lidar.hpp"
#include "kestrel/sim/world_io.hpp"
#include "lidar_test_world.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

using kestrel::sim::testing::closed_room;
using kestrel::sim::testing::ideal;

Iso3 origin(double) { return Iso3::Identity(); }

double range(const LidarPoint& p) { return std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z); }

/// The range of every beam by (ring, column).
std::map<std::pair<int, int>, double> ranges(const Scan& s) {
  std::map<std::pair<int, int>, double> m;
  for (const LidarPoint& p : s.points) m[{p.ring, p.column}] = range(p);
  return m;
}

/// The ideal sensor's ranges (the truth) and a sweep with `c`, each drawn
/// from its own generator of the same seed, so that they differ by `c` alone.
std::pair<std::map<std::pair<int, int>, double>, Scan> truth_and_sweep(const World& world, const LidarConfig& c,
                                                                         uint64_t seed) {
  Rng a(seed), b(seed);
  auto truth = ranges(LidarModel(ideal()).sweep(world, origin, 0.0, a));
  return {std::move(truth), LidarModel(c).sweep(world, origin, 0.0, b)};
}

/// |cos| of a return's incidence on the axis-aligned room: the wall it lies on gives the normal.
double incidence_cos(const LidarPoint& p) {
  const Vec3 d = Vec3(p.x, p.y, p.z).normalized();
  if (std::abs(std::abs(p.x) - 10.0) < 0.3) return std::abs(d.x());
  if (std::abs(std::abs(p.y) - 10.0) < 0.3) return std::abs(d.y());
  return std::abs(d.z());  // floor or ceiling
}

}  // namespace

TEST(LidarArtefacts, RangeNoiseGrowsWithRangeAsConfigured) {
  const auto world = closed_room();
  LidarConfig c = ideal();
  c.range_noise_per_m = 0.002;
  const auto [truth, noisy] = truth_and_sweep(*world, c, 1);
  double z2 = 0.0;
  long n = 0;
  for (const LidarPoint& p : noisy.points) {
    const double r0 = truth.at({p.ring, p.column});
    const double z = (range(p) - r0) / (c.range_noise_per_m * r0);
    z2 += z * z;
    ++n;
  }
  const double rms = std::sqrt(z2 / n);
  std::printf("range noise 0.002 m/m: normalised RMS %.3f over %ld returns (1 expected)\n", rms, n);
  EXPECT_NEAR(rms, 1.0, 0.03);
}

TEST(LidarArtefacts, TheBeamFootprintSpreadsObliqueReturns) {
  const auto world = closed_room();
  LidarConfig c = ideal();
  c.beam_divergence = 0.0061;
  const auto [truth, noisy] = truth_and_sweep(*world, c, 2);
  double z2_oblique = 0.0, worst_normal = 0.0;
  long n = 0;
  for (const LidarPoint& p : noisy.points) {
    const double r0 = truth.at({p.ring, p.column}), ci = std::max(incidence_cos(p), 0.05);
    const double sigma = 0.5 * r0 * c.beam_divergence * std::sqrt(1 - ci * ci) / ci;
    if (ci > 0.9999) worst_normal = std::max(worst_normal, std::abs(range(p) - r0));
    if (ci < 0.2 || ci > 0.8) continue;  // the middle: neither degenerate nor zero
    z2_oblique += std::pow((range(p) - r0) / sigma, 2);
    ++n;
  }
  const double rms = std::sqrt(z2_oblique / n);
  std::printf("footprint 0.35 deg: normalised RMS %.3f at oblique incidence over %ld returns; "
              "worst %.4f m head-on\n", rms, n, worst_normal);
  EXPECT_NEAR(rms, 1.0, 0.05);
  EXPECT_LT(worst_normal, 0.002) << "a surface facing the beam is not spread";
}

TEST(LidarArtefacts, MixedPixelsFallBetweenTheEdgesAtTheirRate) {
  const auto world = closed_room(true);
  // Returns between the pillar's face (2.7 m) and the wall behind it (10 m), away from both.
  const auto between = [&](double prob) {
    LidarConfig c = ideal();
    c.mixed_pixel_prob = prob;
    Rng rng(3);
    long n = 0;
    for (const LidarPoint& p : LidarModel(c).sweep(*world, origin, 0.0, rng).points) {
      const double r = range(p);
      if (std::abs(p.z) < 1.5 && std::abs(std::atan2(p.y, p.x)) < 0.3 && r > 3.5 && r < 9.5 &&
          std::abs(std::abs(p.y) - 10.0) > 0.3)
        ++n;
    }
    return n;
  };
  const long none = between(0.0), half = between(0.5), all = between(1.0);
  std::printf("mixed pixels between pillar and wall: %ld at p = 0, %ld at 0.5, %ld at 1\n", none, half, all);
  EXPECT_EQ(none, 0);
  EXPECT_GT(all, 50);
  EXPECT_NEAR(double(half) / double(all), 0.5, 0.1);
}

TEST(LidarArtefacts, AContinuousFloorSeenFarOffHasNoMixedPixels) {
  // Open ground 1 m under the sensor, nothing else. Far off, neighbouring
  // rings hit it metres apart, far past mixed_pixel_edge, but no footprint
  // straddles an edge: every return stays on the floor.
  WorldSpec spec;
  spec.name = "floor";
  spec.ground_z = -1.0;
  const auto world = std::make_shared<World>(spec);
  LidarConfig c = ideal();
  c.mixed_pixel_prob = 1.0;
  const auto [truth, s] = truth_and_sweep(*world, c, 5);
  long far = 0, jumps = 0;
  double worst = 0.0;
  for (const LidarPoint& p : s.points) {
    worst = std::max(worst, std::abs(range(p) - truth.at({p.ring, p.column})));
    far += range(p) > 10.0;
    const auto up = truth.find({p.ring + 1, p.column});
    jumps += up != truth.end() && std::abs(up->second - range(p)) > c.mixed_pixel_edge;
  }
  std::printf("open floor: %zu returns, %ld beyond 10 m, %ld ring-to-ring jumps over %.1f m; worst shift %.4f m\n",
              s.points.size(), far, jumps, c.mixed_pixel_edge, worst);
  EXPECT_GT(jumps, 1000) << "the floor must jump from ring to ring for the test to mean anything";
  EXPECT_LT(worst, 1e-3) << "a return mixed on a continuous surface";
}

TEST(LidarArtefacts, DetectionFadesWithRangeAndIncidence) {
  const auto world = closed_room();
  LidarConfig c = ideal();
  c.detection_range = 14.0;
  c.reflectivity = 0.5;
  Rng a(4), b(4);
  const Scan all = LidarModel(ideal()).sweep(*world, origin, 0.0, a);
  const auto seen = ranges(LidarModel(c).sweep(*world, origin, 0.0, b));
  double expected = 0.0;
  for (const LidarPoint& p : all.points) {
    const double r50 = c.detection_range * std::sqrt(c.reflectivity * std::max(incidence_cos(p), 0.05));
    expected += 1.0 / (1.0 + std::pow(range(p) / r50, 8));
  }
  std::printf("detection: %zu of %zu returns seen, %.0f expected\n", seen.size(), all.points.size(), expected);
  EXPECT_NEAR(double(seen.size()), expected, 0.01 * double(all.points.size()));
  EXPECT_LT(double(seen.size()), 0.9 * double(all.points.size())) << "the test must lose a good share";
}

TEST(LidarArtefacts, CalibrationErrorIsSystematicPerSensor) {
  // Rays go along each beam's true direction, points are reported along the nominal one:
  // the walls come out rough, the same way in every sweep of one sensor.
  const auto world = closed_room();
  const auto wall_rms = [&](const Scan& s) {
    double e2 = 0.0;
    long n = 0;
    for (const LidarPoint& p : s.points)
      if (std::abs(std::abs(p.x) - 10.0) < 0.5 && std::abs(p.y) < 8 && p.z > -1.5 && p.z < 7.5) {
        e2 += std::pow(std::abs(p.x) - 10.0, 2);
        ++n;
      }
    return std::sqrt(e2 / n);
  };
  LidarConfig c = ideal();
  c.calibration_error = 0.001;
  Rng r1(5), r2(6), r3(5);
  const LidarModel sensor(c);
  const Scan s1 = sensor.sweep(*world, origin, 0.0, r1), s2 = sensor.sweep(*world, origin, 0.1, r2);
  const Scan clean = LidarModel(ideal()).sweep(*world, origin, 0.0, r3);
  std::printf("calibration error 1 mrad: wall roughness %.4f m (ideal %.6f m)\n", wall_rms(s1), wall_rms(clean));
  EXPECT_LT(wall_rms(clean), 1e-4);
  EXPECT_GT(wall_rms(s1), 0.002);
  EXPECT_LT(wall_rms(s1), 0.03);
  EXPECT_EQ(ranges(s1), ranges(s2)) << "no other noise: the same sensor, the same error";
  c.calibration_seed = 2;
  Rng r4(5);
  EXPECT_NE(ranges(LidarModel(c).sweep(*world, origin, 0.0, r4)), ranges(s1)) << "another sensor, another error";
}

TEST(LidarArtefacts, TheAirframeReturnsItsPropsAndLegs) {
  const auto world = closed_room();
  LidarConfig c = ideal();
  c.mask_body = true;
  c.airframe_parts = airframe_m210();
  const auto near = [&](bool returns) {
    c.airframe_returns = returns;
    Rng rng(7);
    long n = 0;
    for (const LidarPoint& p : LidarModel(c).sweep(*world, origin, 0.0, rng).points) n += range(p) < 1.0;
    return n;
  };
  const long masked = near(false), returned = near(true);
  const LidarModel m(c);
  long blocked = 0, beyond_min = 0;
  for (int col = 0; col < c.columns; ++col)
    for (int r = 0; r < c.rings; ++r) {
      blocked += m.masked(r, col);
      beyond_min += m.airframe_range(r, col) >= c.min_range;
    }
  std::printf("airframe (M210): %ld beams blocked, %ld of them beyond min_range; %ld returns within 1 m "
              "(%ld with the airframe masked)\n", blocked, beyond_min, returned, masked);
  EXPECT_EQ(masked, 0);
  EXPECT_GT(beyond_min, 500) << "the props and legs stand beyond the blind zone";
  EXPECT_EQ(returned, beyond_min) << "without range noise every one of them returns";
}

TEST(LidarArtefacts, StampJitterPacketAndSweepLossAtTheirRates) {
  const auto world = closed_room();
  LidarConfig c = ideal();
  c.columns = 256;
  c.rings = 16;
  c.stamp_jitter = 0.002;
  c.packet_loss = 0.05;
  c.sweep_loss = 0.05;
  const LidarModel m(c);
  Rng rng(8);
  double j2 = 0.0;
  long sweeps = 0, lost = 0, packets = 0, empty = 0;
  for (int k = 0; k < 2000; ++k) {
    LidarModel::SweepInProgress s(m, 0.1 * k, rng, uint64_t(k));
    const Scan scan = s.finish(*world, origin);
    if (s.lost()) {
      ++lost;
      EXPECT_TRUE(scan.points.empty());
      continue;
    }
    ++sweeps;
    j2 += std::pow(scan.stamp - 0.1 * k, 2);
    std::set<int> with_points;
    for (const LidarPoint& p : scan.points) with_points.insert(p.column / LidarConfig::kColumnsPerPacket);
    packets += c.columns / LidarConfig::kColumnsPerPacket;
    empty += c.columns / LidarConfig::kColumnsPerPacket - long(with_points.size());
  }
  const double jitter = std::sqrt(j2 / sweeps);
  std::printf("stamp jitter %.5f s (0.002), packets lost %.4f (0.05), sweeps lost %.4f (0.05)\n", jitter,
              double(empty) / packets, double(lost) / 2000.0);
  EXPECT_NEAR(jitter, c.stamp_jitter, 0.1 * c.stamp_jitter);
  EXPECT_NEAR(double(empty) / packets, c.packet_loss, 0.01);
  EXPECT_NEAR(double(lost) / 2000.0, c.sweep_loss, 0.015);
}

TEST(LidarArtefacts, OffByDefaultTheSweepIsTheIdealOne) {
  // With every artefact at its default the random stream and the points are what they always were.
  const auto world = closed_room();
  LidarConfig c;  // defaults: noise and dropout on, artefacts off
  Rng a(9), b(9);
  const Scan x = LidarModel(c).sweep(*world, origin, 0.0, a);
  c.mixed_pixel_edge = 0.5;  // an unused knob changes nothing
  const Scan y = LidarModel(c).sweep(*world, origin, 0.0, b);
  ASSERT_EQ(x.points.size(), y.points.size());
  EXPECT_EQ(ranges(x), ranges(y));
  EXPECT_EQ(x.stamp, 0.0);
}

namespace {

/// The room with smoke filling x in [2, 6] (the whole width and height): beams towards +x cross it.
WorldPtr smoky_room(double return_rate, double extinction) {
  WorldSpec s = closed_room()->spec();
  SmokeSpec m;
  m.region = Box{Vec3(2, -10, -2), Vec3(6, 10, 8)};
  m.return_rate = return_rate;
  m.extinction = extinction;
  s.smoke.push_back(m);
  return std::make_shared<World>(s);
}

/// Metres of the beam towards ideal point p inside x in [2, 6], up to p.
double smoke_path(const LidarPoint& p) {
  const Vec3 d = Vec3(p.x, p.y, p.z).normalized();
  if (d.x() <= 1e-9) return 0.0;
  const double r = range(p), t_in = 2.0 / d.x(), t_out = std::min(6.0 / d.x(), r);
  return std::max(0.0, t_out - std::min(t_in, r));
}

}  // namespace

TEST(LidarArtefacts, SmokeReturnsBeamsEarlyAtItsRate) {
  Rng a(10), b(10);
  const Scan clear = LidarModel(ideal()).sweep(*closed_room(), origin, 0.0, a);
  const auto smoky = ranges(LidarModel(ideal()).sweep(*smoky_room(0.1, 0.0), origin, 0.0, b));
  double expected = 0.0;
  long early = 0, inside = 0;
  for (const LidarPoint& p : clear.points) {
    const double L = smoke_path(p);
    expected += 1.0 - std::exp(-0.1 * L);
    const double r = smoky.at({p.ring, p.column});
    if (r < range(p) - 1e-3) {
      ++early;
      const Vec3 q = r * Vec3(p.x, p.y, p.z).normalized();
      inside += q.x() >= 2.0 - 1e-3 && q.x() <= 6.0 + 1e-3;
    }
  }
  std::printf("smoke 0.1 /m: %ld early returns, %.0f expected; %ld of them inside the smoke\n", early, expected,
              inside);
  EXPECT_GT(early, 1000);
  EXPECT_NEAR(double(early), expected, 0.03 * expected);
  EXPECT_EQ(inside, early);
}

TEST(LidarArtefacts, SmokeAttenuatesTheTargetsBehindIt) {
  Rng a(11), b(11);
  const Scan clear = LidarModel(ideal()).sweep(*closed_room(), origin, 0.0, a);
  const auto smoky = ranges(LidarModel(ideal()).sweep(*smoky_room(0.0, 0.1), origin, 0.0, b));
  double expected = 0.0;
  long crossing = 0, seen = 0;
  for (const LidarPoint& p : clear.points) {
    const double L = smoke_path(p);
    if (L <= 0.0) continue;
    ++crossing;
    expected += std::exp(-2.0 * 0.1 * L);
    seen += smoky.count({p.ring, p.column});
  }
  std::printf("smoke extinction 0.1 /m: %ld of %ld beams through it return, %.0f expected\n", seen, crossing,
              expected);
  EXPECT_NEAR(double(seen), expected, 0.03 * double(crossing));
  EXPECT_LT(double(seen), 0.8 * double(crossing));
}

TEST(LidarArtefacts, SmokeIsReadFromTheWorldFileWithItsErrorsLocated) {
  const std::string ok = "name: s\nobjects:\n  - smoke: {min: [0, 0, 0], max: [4, 4, 3], return_rate: 0.2, extinction: 0.05}\n";
  const WorldSpec w = parse_world_spec(ok, "smoke.yaml", ".");
  ASSERT_EQ(w.smoke.size(), 1u);
  EXPECT_DOUBLE_EQ(w.smoke[0].return_rate, 0.2);
  EXPECT_DOUBLE_EQ(w.smoke[0].region.max.z(), 3.0);
  const std::string bad = "name: s\nobjects:\n  - smoke: {min: [0, 0, 0], max: [4, -4, 3]}\n";
  try {
    parse_world_spec(bad, "smoke.yaml", ".");
    FAIL() << "expected WorldFileError";
  } catch (const WorldFileError& e) {
    EXPECT_NE(std::string(e.what()).find("smoke.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("smoke.min must be below smoke.max"), std::string::npos) << e.what();
  }
}

TEST(LidarArtefacts, GlassReturnsItsShareOfTheBeamsAndPassesTheRest) {
  // A pane across the room at x = 5: the LiDAR sees the wall behind it through it, the vehicle may not fly there.
  WorldSpec s = closed_room()->spec();
  GlassSpec g;
  g.pane = {Vec3(5, 0, 3), Vec3(0.01, 20, 10), 0.0};
  g.reflectance = 0.2;
  s.glass.push_back(g);
  const World glassy(s);
  Rng rng(12);
  long through = 0, from_glass = 0;
  for (const LidarPoint& p : LidarModel(ideal()).sweep(glassy, origin, 0.0, rng).points) {
    if (p.x <= 0.f) continue;
    const double x = p.x;
    if (std::abs(x - 5.0) < 0.01) ++from_glass;
    else if (x > 5.01) ++through;  // beyond the pane: it spans the room, so these beams crossed it
  }
  const double share = double(from_glass) / double(from_glass + through);
  std::printf("glass with reflectance 0.2: %ld returns from the pane, %ld through it (share %.3f)\n", from_glass,
              through, share);
  EXPECT_NEAR(share, 0.2, 0.01);
  EXPECT_LT(glassy.distance(Vec3(5.2, 0, 1), 0.0), 0.21) << "solid to the vehicle";
  EXPECT_GT(closed_room()->distance(Vec3(5.2, 0, 1), 0.0), 2.5);
  const WorldSpec parsed = parse_world_spec(
      "name: g\nobjects:\n  - glass: {center: [5, 0, 3], size: [0.01, 20, 10], reflectance: 0.2}\n", "g.yaml", ".");
  ASSERT_EQ(parsed.glass.size(), 1u);
  EXPECT_DOUBLE_EQ(parsed.glass[0].reflectance, 0.2);
}
