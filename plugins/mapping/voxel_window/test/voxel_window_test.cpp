// The paper's windowed voxel map (3.D): occupancy, free space, the sliding
// window, the egocentric box and input checks.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>

#include "kestrel/mapping/dda.hpp"
#include "kestrel/mapping/voxel_window.hpp"
#include "synthetic_lidar.hpp"

namespace {

using namespace kestrel;
using namespace kestrel::mapping;
using synth::BoxWorld;
using synth::LidarModel;
using synth::pose_at;

Box make_box(Vec3 lo, Vec3 hi) {
  Box b;
  b.min = lo;
  b.max = hi;
  return b;
}

// A single 1 m crate 5 m in front of the sensor; optionally a wall behind it,
// so beams through the crate's old place return (no return = no evidence).
BoxWorld crate_world(double x = 5.0, double y = 0.0, bool back_wall = false) {
  BoxWorld w;
  w.solids.push_back(make_box(Vec3(x, y - 0.5, 0.0), Vec3(x + 1.0, y + 0.5, 2.0)));
  if (back_wall) w.solids.push_back(make_box(Vec3(12.0, -20.0, -2.0), Vec3(12.5, 20.0, 6.0)));
  return w;
}

LidarModel small_lidar() {
  LidarModel m;
  m.rings = 64;
  m.columns = 512;
  return m;
}

std::string expect_invalid(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return "";
}

using KeyTuple = std::tuple<int, int, int>;
std::map<KeyTuple, std::pair<int, int>> all_counts(const VoxelWindowMap& m) {
  std::map<KeyTuple, std::pair<int, int>> out;
  for (const auto& kv : m.observed_voxels()) {
    int h, mi;
    m.counts(kv.first, &h, &mi);
    out[{kv.first.x(), kv.first.y(), kv.first.z()}] = {h, mi};
  }
  return out;
}

TEST(VoxelWindow, BoxInFrontIsOccupiedAndTheSpaceBetweenIsFree) {
  VoxelWindowMap map{VoxelWindowConfig()};
  const Vec3 o(0.1, 0.1, 1.1);
  map.insert(o, synth::scan(crate_world(), LidarModel(), pose_at(o)));
  EXPECT_EQ(map.state_at(Vec3(5.1, 0.1, 1.1)), Occupancy::Occupied);  // front face
  EXPECT_EQ(map.state_at(Vec3(5.1, -0.4, 0.1)), Occupancy::Occupied);
  for (double x = 0.1; x < 4.9; x += 0.25) EXPECT_EQ(map.state_at(Vec3(x, 0.1, 1.1)), Occupancy::Free) << x;
  EXPECT_EQ(map.state_at(Vec3(7.1, 0.1, 1.1)), Occupancy::Unknown);  // in the crate's shadow
  EXPECT_EQ(map.state_at(Vec3(5.6, 0.1, 1.1)), Occupancy::Unknown);  // inside the crate
  // Every obstacle lies on the crate's visible surface.
  const auto centres = map.occupied_centres();
  ASSERT_FALSE(centres.empty());
  for (const Vec3f& c : centres) {
    EXPECT_GE(c.x(), 5.0f);
    EXPECT_LE(c.x(), 6.0f);
    EXPECT_LE(std::abs(c.y()), 0.75f);
  }
}

TEST(VoxelWindow, OccupiedCentresAreVoxelCentresInsideTheLocalMap) {
  VoxelWindowMap map{VoxelWindowConfig()};
  const Vec3 o(1.0, 2.0, 1.5);
  map.insert(o, synth::scan(synth::make_hall(), small_lidar(), pose_at(o)));
  const Box r = map.region();
  const auto centres = map.occupied_centres();
  ASSERT_GT(centres.size(), 1000u);
  EXPECT_EQ(centres.size(), map.occupied_count());
  for (const Vec3f& c : centres) {
    ASSERT_TRUE(r.contains(c.cast<double>()));
    const Vec3 f = c.cast<double>() / 0.25 - Vec3::Constant(0.5);
    ASSERT_LT((f - f.array().round().matrix()).cwiseAbs().maxCoeff(), 1e-3);
    ASSERT_EQ(map.state_at(c.cast<double>()), Occupancy::Occupied);
  }
}

TEST(VoxelWindow, MovingObstacleLeavesNoStaleVoxelsAfterNScans) {
  VoxelWindowConfig cfg;
  VoxelWindowMap map(cfg);
  const Vec3 o(0.1, 0.1, 1.1);
  const BoxWorld before = crate_world(5.0, 0.0, true);
  const BoxWorld after = crate_world(5.0, 3.0, true);  // the person left the doorway
  for (int i = 0; i < cfg.window_scans; ++i) map.insert(o, synth::scan(before, small_lidar(), pose_at(o)));
  ASSERT_EQ(map.state_at(Vec3(5.1, 0.1, 1.1)), Occupancy::Occupied);
  int freed_after = -1;
  for (int i = 1; i <= cfg.window_scans; ++i) {
    map.insert(o, synth::scan(after, small_lidar(), pose_at(o)));
    if (freed_after < 0 && map.state_at(Vec3(5.1, 0.1, 1.1)) == Occupancy::Free) freed_after = i;
  }
  EXPECT_GT(freed_after, 0);
  EXPECT_LE(freed_after, cfg.window_scans);
  // No obstacle is left where the crate stood.
  for (const Vec3f& c : map.occupied_centres()) EXPECT_FALSE(c.y() < 1.5f && c.x() > 4.0f && c.x() < 7.0f) << c.transpose();
  EXPECT_EQ(map.state_at(Vec3(5.1, 3.1, 1.1)), Occupancy::Occupied);
}

// remember_unobserved: a voxel no scan of the window observes keeps its
// decision (the top of a tall wall above the field of view once the vehicle is
// close); the first scan that passes through it frees it.
TEST(VoxelWindow, UnobservedOccupiedVoxelIsRememberedUntilSeenAgain) {
  for (bool remember : {true, false}) {
    VoxelWindowConfig cfg;
    cfg.remember_unobserved = remember;
    VoxelWindowMap map(cfg);
    const Vec3 o(0.1, 0.1, 1.1);
    const Vec3 top(5.1, 0.1, 1.1);
    const std::vector<Vec3f> crate = {top.cast<float>()};
    const std::vector<Vec3f> elsewhere = {Vec3f(-3.1f, 0.1f, 1.1f)};  // behind: never passes the crate
    map.insert(o, crate);
    for (int i = 0; i < 2 * cfg.window_scans; ++i) map.insert(o, elsewhere);
    EXPECT_EQ(map.state_at(top), remember ? Occupancy::Occupied : Occupancy::Unknown) << "remember " << remember;
    EXPECT_EQ(map.occupied_count(), remember ? 2u : 1u);
    // A beam through the remembered voxel to a point beyond it: free at once.
    map.insert(o, {Vec3f(8.1f, 0.1f, 1.1f)});
    EXPECT_EQ(map.state_at(top), Occupancy::Free);
    bool listed = false;
    for (const Vec3f& c : map.occupied_centres()) listed = listed || (c.cast<double>() - top).norm() < 0.2;
    EXPECT_FALSE(listed) << "a voxel seen free is no obstacle";
  }
}

// The counts behind the report's free_voxels stay exact when a remembered
// voxel (occupied, no observation left in the window) is passed by a beam
// again: it was counted as newly observed by a hit but taken from its expired
// stamp's count by a miss, which wrapped that count and, 256 scans later,
// the observed total (summary.json said 18446744069414776604 free voxels).
TEST(VoxelWindow, ObservedAndFreeCountsStayExactThroughRememberedVoxels) {
  VoxelWindowConfig cfg;
  cfg.remember_unobserved = true;
  VoxelWindowMap map(cfg);
  const Vec3 o(0.1, 0.1, 1.1);
  auto check = [&](int scan) {
    size_t observed = 0, free = 0;
    for (const auto& kv : map.observed_voxels()) {
      ++observed;
      free += kv.second == Occupancy::Free ? 1 : 0;
    }
    ASSERT_EQ(map.observed_count(), observed) << "scan " << scan;
    ASSERT_EQ(map.free_count(), free) << "scan " << scan;
  };
  int scan = 0;
  for (int round = 0; round < 3; ++round) {
    map.insert(o, {Vec3f(5.1f, 0.1f, 1.1f)});  // the crate's top: occupied
    check(scan++);
    for (int i = 0; i < 2 * cfg.window_scans; ++i) {  // looked away: remembered, unobserved
      map.insert(o, {Vec3f(-3.1f, 0.1f, 1.1f)});
      check(scan++);
    }
    ASSERT_GE(map.occupied_count(), 1u);
    map.insert(o, {Vec3f(8.1f, 0.1f, 1.1f)});  // a beam through it: seen free again
    check(scan++);
  }
  for (int i = 0; i < 300; ++i) {  // past the 256 scans after which a stamp comes round again
    map.insert(o, {Vec3f(-3.1f, 0.1f, 1.1f)});
    check(scan++);
  }
}

TEST(VoxelWindow, ExpiredScansAreSubtractedExactly) {
  // The map after 40 scans equals a fresh map fed only the last 30 (the
  // paper's plain window: nothing remembered beyond it).
  VoxelWindowConfig cfg;
  cfg.remember_unobserved = false;
  VoxelWindowMap full(cfg), fresh(cfg);
  const BoxWorld hall = synth::make_hall();
  const Vec3 base(0.3, -0.2, 1.4);
  for (int i = 0; i < 40; ++i) {
    const Vec3 o = base + Vec3(0.07 * i, 0.03 * i, 0.0);  // stays within the recentring margin
    const auto pts = synth::scan(hall, small_lidar(), pose_at(o, 0.05 * i), i);
    full.insert(o, pts);
    if (i == 10) fresh.insert(o, pts);
    if (i > 10) fresh.insert(o, pts);
  }
  ASSERT_EQ(full.window_size(), 30u);
  ASSERT_EQ(fresh.window_size(), 30u);
  EXPECT_EQ(full.observed_count(), fresh.observed_count());
  EXPECT_EQ(full.occupied_count(), fresh.occupied_count());
  EXPECT_TRUE(all_counts(full) == all_counts(fresh));
}

TEST(VoxelWindow, StampsDoNotWrapIntoTheCurrentScan) {
  // Stamps keep the low 8 bits of the scan index: a voxel last touched 256
  // scans ago must still count as new in this scan, and as expired before
  // (the plain window, so that the expired crate reads Unknown).
  VoxelWindowConfig cfg;
  cfg.remember_unobserved = false;
  VoxelWindowMap map{cfg};
  const Vec3 o(0.1, 0.1, 1.1);
  const std::vector<Vec3f> crate = {Vec3f(5.1f, 0.1f, 1.1f)};
  const std::vector<Vec3f> elsewhere = {Vec3f(-3.1f, 0.1f, 1.1f)};
  map.insert(o, crate);
  for (int i = 0; i < 255; ++i) map.insert(o, elsewhere);
  EXPECT_EQ(map.state_at(Vec3(5.1, 0.1, 1.1)), Occupancy::Unknown);
  map.insert(o, crate);  // scan 257: the same low byte as scan 1
  int h, m;
  map.counts(map.key_of(Vec3(5.1, 0.1, 1.1)), &h, &m);
  EXPECT_EQ(h, 1);
  EXPECT_EQ(m, 0);
  map.counts(map.key_of(Vec3(3.1, 0.1, 1.1)), &h, &m);
  EXPECT_EQ(h, 0);
  EXPECT_EQ(m, 1);
  EXPECT_EQ(map.state_at(Vec3(5.1, 0.1, 1.1)), Occupancy::Occupied);
  EXPECT_EQ(map.occupied_count(), 2u);  // the crate and the point elsewhere
}

TEST(VoxelWindow, CountsNeverExceedTheWindow) {
  VoxelWindowConfig cfg;
  cfg.window_scans = 5;
  VoxelWindowMap map(cfg);
  const Vec3 o(0.1, 0.1, 1.1);
  const auto pts = synth::scan(crate_world(), small_lidar(), pose_at(o));
  for (int i = 0; i < 12; ++i) map.insert(o, pts);
  EXPECT_EQ(map.window_size(), 5u);
  for (const auto& kv : all_counts(map)) ASSERT_LE(kv.second.first + kv.second.second, 5);
  int h, m;
  map.counts(map.key_of(Vec3(5.1, 0.1, 1.1)), &h, &m);
  EXPECT_EQ(h, 5);
  EXPECT_EQ(m, 0);
}

TEST(VoxelWindow, MinHitsThresholdDelaysOccupancy) {
  VoxelWindowConfig cfg;
  cfg.min_hits = 3;
  VoxelWindowMap map(cfg);
  const Vec3 o(0.1, 0.1, 1.1);
  const auto pts = synth::scan(crate_world(), small_lidar(), pose_at(o));
  map.insert(o, pts);
  map.insert(o, pts);
  EXPECT_EQ(map.state_at(Vec3(5.1, 0.1, 1.1)), Occupancy::Free);
  EXPECT_EQ(map.occupied_count(), 0u);
  map.insert(o, pts);
  EXPECT_EQ(map.state_at(Vec3(5.1, 0.1, 1.1)), Occupancy::Occupied);
}

TEST(VoxelWindow, OccupiedRatioWeighsHitsAgainstMisses) {
  VoxelWindowConfig cfg;
  cfg.occupied_ratio = 0.6;
  VoxelWindowMap map(cfg);
  const Vec3 o(0.1, 0.1, 1.1);
  const auto with = synth::scan(crate_world(5.0, 0.0, true), small_lidar(), pose_at(o));
  const auto without = synth::scan(crate_world(5.0, 3.0, true), small_lidar(), pose_at(o));
  const Vec3 face(5.1, 0.1, 1.1);
  map.insert(o, with);
  map.insert(o, with);
  map.insert(o, without);  // 2 hits, 1 miss: 0.67 >= 0.6
  EXPECT_EQ(map.state_at(face), Occupancy::Occupied);
  map.insert(o, without);  // 2 hits, 2 misses: 0.5 < 0.6
  EXPECT_EQ(map.state_at(face), Occupancy::Free);
}

TEST(VoxelWindow, BeamsBeyondMaxRangeLeaveNoHitButFreeSpace) {
  VoxelWindowConfig cfg;
  cfg.max_range = 3.0;
  VoxelWindowMap map(cfg);
  const Vec3 o(0.1, 0.1, 1.1);
  map.insert(o, synth::scan(crate_world(), small_lidar(), pose_at(o)));
  EXPECT_EQ(map.state_at(Vec3(5.1, 0.1, 1.1)), Occupancy::Unknown);
  EXPECT_EQ(map.state_at(Vec3(2.1, 0.1, 1.1)), Occupancy::Free);
  EXPECT_EQ(map.state_at(Vec3(3.6, 0.1, 1.1)), Occupancy::Unknown);
  EXPECT_EQ(map.occupied_count(), 0u);
}

TEST(VoxelWindow, RetainedVoxelIsNeverCountedFreeInTheSameScan) {
  // A ray grazing a retained voxel on its way elsewhere must not count it free.
  VoxelWindowMap map{VoxelWindowConfig()};
  const Vec3 o(0.1, 0.1, 0.1);
  std::vector<Vec3f> pts = {Vec3f(2.1f, 0.1f, 0.1f), Vec3f(8.1f, 0.1f, 0.1f)};
  map.insert(o, pts);
  int h, m;
  map.counts(map.key_of(Vec3(2.1, 0.1, 0.1)), &h, &m);
  EXPECT_EQ(h, 1);
  EXPECT_EQ(m, 0);
  map.counts(map.key_of(Vec3(1.1, 0.1, 0.1)), &h, &m);
  EXPECT_EQ(h, 0);
  EXPECT_EQ(m, 1);  // passed by two rays, counted once
}

TEST(VoxelWindow, FreeVoxelsOfOneRayAreExactlyTheDdaTraversal) {
  // The map's inlined ray tracer must walk the same voxels as dda_traverse.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int c = 0; c < 200; ++c) {
    VoxelWindowMap map{VoxelWindowConfig()};
    const Vec3 o(u(rng) * 0.1, u(rng) * 0.1, 1.0 + u(rng) * 0.02);
    const Vec3 p(u(rng), u(rng), u(rng) * 0.3);
    map.insert(o, {p.cast<float>()});
    const VoxelKey target = map.key_of(p.cast<float>().cast<double>());
    std::map<KeyTuple, Occupancy> expected;
    expected[{target.x(), target.y(), target.z()}] = Occupancy::Occupied;
    dda_traverse(o / 0.25, (target.cast<double>().array() + 0.5).matrix(), target, [&](int x, int y, int z, int) {
      expected[{x, y, z}] = Occupancy::Free;
      return true;
    });
    std::map<KeyTuple, Occupancy> got;
    for (const auto& kv : map.observed_voxels()) got[{kv.first.x(), kv.first.y(), kv.first.z()}] = kv.second;
    ASSERT_TRUE(got == expected) << "case " << c << ": " << got.size() << " voxels vs " << expected.size();
  }
}

TEST(VoxelWindow, NanOriginIsRejectedAndTheMapUnchanged) {
  VoxelWindowMap map{VoxelWindowConfig()};
  const Vec3 o(0.1, 0.1, 1.1);
  const auto pts = synth::scan(crate_world(), small_lidar(), pose_at(o));
  map.insert(o, pts);
  const auto before = all_counts(map);
  const std::string msg = expect_invalid([&] { map.insert(Vec3(0.0, std::nan(""), 1.0), pts); });
  EXPECT_NE(msg.find("origin"), std::string::npos) << msg;
  EXPECT_EQ(map.window_size(), 1u);
  EXPECT_TRUE(all_counts(map) == before);
}

TEST(VoxelWindow, NonFinitePointIsRejectedAndTheMapUnchanged) {
  VoxelWindowMap map{VoxelWindowConfig()};
  const Vec3 o(0.1, 0.1, 1.1);
  auto pts = synth::scan(crate_world(), small_lidar(), pose_at(o));
  map.insert(o, pts);
  const auto before = all_counts(map);
  pts[pts.size() / 2].y() = std::numeric_limits<float>::quiet_NaN();
  std::string msg = expect_invalid([&] { map.insert(o, pts); });
  EXPECT_NE(msg.find("point " + std::to_string(pts.size() / 2)), std::string::npos) << msg;
  pts[pts.size() / 2].y() = std::numeric_limits<float>::infinity();
  msg = expect_invalid([&] { map.insert(o, pts); });
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
  EXPECT_EQ(map.window_size(), 1u);
  EXPECT_TRUE(all_counts(map) == before);
}

TEST(VoxelWindow, EmptyScanIsRejectedAndTheMapUnchanged) {
  VoxelWindowMap map{VoxelWindowConfig()};
  const Vec3 o(0.1, 0.1, 1.1);
  map.insert(o, synth::scan(crate_world(), small_lidar(), pose_at(o)));
  const auto before = all_counts(map);
  const std::string msg = expect_invalid([&] { map.insert(o, {}); });
  EXPECT_NE(msg.find("empty"), std::string::npos) << msg;
  EXPECT_EQ(map.window_size(), 1u);
  EXPECT_TRUE(all_counts(map) == before);
}

TEST(VoxelWindow, AbsurdOriginIsRejected) {
  VoxelWindowMap map{VoxelWindowConfig()};
  const std::string msg = expect_invalid([&] { map.insert(Vec3(1e9, 0, 0), {Vec3f(0, 0, 0)}); });
  EXPECT_NE(msg.find("farther"), std::string::npos) << msg;
  EXPECT_EQ(map.window_size(), 0u);
}

TEST(VoxelWindow, BadConfigNamesTheField) {
  auto bad = [](auto edit, const std::string& field) {
    VoxelWindowConfig c;
    edit(c);
    const std::string msg = expect_invalid([&] { VoxelWindowMap m(c); });
    EXPECT_NE(msg.find(field), std::string::npos) << msg;
  };
  bad([](VoxelWindowConfig& c) { c.resolution = 0.0; }, "resolution");
  bad([](VoxelWindowConfig& c) { c.window_scans = 0; }, "window_scans");
  bad([](VoxelWindowConfig& c) { c.window_scans = 300; }, "window_scans");
  bad([](VoxelWindowConfig& c) { c.window_scans = kMaxWindowScans + 1; }, "window_scans");
  bad([](VoxelWindowConfig& c) { c.max_range = -1.0; }, "max_range");
  bad([](VoxelWindowConfig& c) { c.extent = Vec3(5000, 5000, 5000); }, "extent");
  bad([](VoxelWindowConfig& c) { c.extent = Vec3(0.1, 64, 16); }, "extent");
  bad([](VoxelWindowConfig& c) { c.min_hits = 31; }, "min_hits");
  bad([](VoxelWindowConfig& c) { c.occupied_ratio = 0.0; }, "occupied_ratio");
}

TEST(VoxelWindow, LocalMapFollowsTheVehicleWithBoundedMemory) {
  // A 2 km flight along a corridor of crates: memory must not grow with distance.
  VoxelWindowConfig cfg;
  cfg.extent = Vec3(32, 32, 8);
  VoxelWindowMap map(cfg);
  BoxWorld corridor;
  for (int i = 0; i < 400; ++i) {
    corridor.solids.push_back(make_box(Vec3(5.0 * i, 4.0, 0.0), Vec3(5.0 * i + 1.0, 5.0, 3.0)));
    corridor.solids.push_back(make_box(Vec3(5.0 * i, -5.0, 0.0), Vec3(5.0 * i + 1.0, -4.0, 3.0)));
  }
  LidarModel lidar;
  lidar.rings = 32;
  lidar.columns = 256;
  lidar.max_range = 20.0;
  size_t memory_at_100m = 0, recentres = 0;
  for (int i = 0; i <= 1000; ++i) {
    const Vec3 o(2.0 * i, 0.1, 1.5);
    // Only the nearby crates matter; keep the ray caster cheap.
    BoxWorld near;
    for (const Box& b : corridor.solids)
      if (std::abs(b.min.x() - o.x()) < 25.0) near.solids.push_back(b);
    map.insert(o, synth::scan(near, lidar, pose_at(o)));
    recentres += map.last_stats().recentred;
    ASSERT_TRUE(map.region().contains(o)) << i;
    if (i == 50) memory_at_100m = map.memory_bytes();
  }
  EXPECT_GT(recentres, 100u);
  EXPECT_LT(map.memory_bytes(), memory_at_100m * 3 / 2);
  const Box r = map.region();
  for (const Vec3f& c : map.occupied_centres()) ASSERT_TRUE(r.contains(c.cast<double>()));
  EXPECT_GT(map.occupied_count(), 0u);
  EXPECT_LE(map.observed_count(), 128u * 128u * 32u);
}

TEST(VoxelWindow, RecentringKeepsTheCountsConsistent) {
  // Fly across several box shifts, then hover N scans: every older scan has
  // expired, so the map must equal a fresh one fed only the hover scans.
  VoxelWindowConfig cfg;
  cfg.extent = Vec3(32, 32, 8);
  VoxelWindowMap map(cfg), fresh(cfg);
  const BoxWorld hall = synth::make_hall();
  for (int i = 0; i < 40; ++i) {
    const Vec3 o(-12.0 + 0.6 * i, -6.0 + 0.3 * i, 1.5 + 0.02 * i);
    map.insert(o, synth::scan(hall, small_lidar(), pose_at(o, 0.1 * i), i));
  }
  const Vec3 hover(12.3, 6.1, 2.3);
  for (int i = 0; i < cfg.window_scans; ++i) {
    const auto pts = synth::scan(hall, small_lidar(), pose_at(hover, 0.2 * i), 100 + i);
    map.insert(hover, pts);
    fresh.insert(hover, pts);
  }
  const Box a = map.region(), b = fresh.region();
  auto inside_both = [&](const KeyTuple& k) {
    const Vec3 c = (Vec3(std::get<0>(k), std::get<1>(k), std::get<2>(k)).array() + 0.5) * 0.25;
    return a.contains(c) && b.contains(c);
  };
  const auto ca = all_counts(map), cb = all_counts(fresh);
  size_t compared = 0;
  for (const auto& kv : ca)
    if (inside_both(kv.first)) {
      auto it = cb.find(kv.first);
      ASSERT_NE(it, cb.end());
      ASSERT_EQ(kv.second, it->second);
      ++compared;
    }
  for (const auto& kv : cb)
    if (inside_both(kv.first)) {
      ASSERT_TRUE(ca.count(kv.first));
    }
  EXPECT_GT(compared, 10000u);
}

}  // namespace
