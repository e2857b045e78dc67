// The map's two paths: on a CPU with AVX-512 VoxelWindowMap bins points and
// walks rays in vector lanes; everywhere else (the ARM vehicle computer) it
// takes the portable scalar code. Both must give the same counts for every
// voxel, across box moves and with beams beyond the maximum range and
// outside the box, so the portable path is checked here even on a CPU that
// would never choose it.
// Also: binning checks the points before the box follows the vehicle, so a
// bad point in a scan that would move the box leaves the map as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "kestrel/mapping/voxel_window.hpp"
#include "ray_tracer.hpp"
#include "synthetic_lidar.hpp"

namespace {

using namespace kestrel;
using namespace kestrel::mapping;

// Every observed voxel with its hits and misses, sorted by key.
std::vector<std::tuple<int, int, int, int, int>> all_counts(const VoxelWindowMap& map) {
  std::vector<std::tuple<int, int, int, int, int>> out;
  for (const auto& kv : map.observed_voxels()) {
    int hits = 0, misses = 0;
    map.counts(kv.first, &hits, &misses);
    out.emplace_back(kv.first.x(), kv.first.y(), kv.first.z(), hits, misses);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Restores the vector paths however the test ends.
struct PortablePaths {
  PortablePaths() { set_vector_paths(false); }
  ~PortablePaths() { set_vector_paths(true); }
};

VoxelWindowConfig small_box() {
  VoxelWindowConfig cfg;
  cfg.extent = Vec3(32, 32, 8);  // the flight moves the box, and many beams end outside it
  cfg.max_range = 14.0;          // the hall's far walls lie beyond it: clipped beams
  cfg.window_scans = 8;
  return cfg;
}

TEST(WalkPaths, PortablePathIsChosenWhenVectorPathsAreOff) {
  const PortablePaths portable;
  EXPECT_FALSE(avx512_available());
}

TEST(WalkPaths, PortableAndVectorPathsGiveTheSameCountsScanAfterScan) {
  const VoxelWindowConfig cfg = small_box();
  VoxelWindowMap vector_map(cfg), portable_map(cfg);
  const synth::BoxWorld hall = synth::make_hall();
  synth::LidarModel lidar;
  lidar.rings = 32;
  lidar.columns = 512;
  lidar.noise_sigma = 0.02;
  size_t recentres = 0, free_voxels = 0, far_rays = 0;  // far: to targets beyond the range or the box
  for (int i = 0; i < 20; ++i) {
    const Vec3 o(-12.0 + 1.0 * i, -5.0 + 0.4 * i, 1.5 + 0.05 * i);
    auto pts = synth::scan(hall, lidar, synth::pose_at(o, 0.07 * i), 80 + i);
    pts.resize(pts.size() - static_cast<size_t>(i % 8));  // points left over after blocks of eight, too
    vector_map.insert(o, pts);
    {
      const PortablePaths portable;
      portable_map.insert(o, pts);
    }
    const InsertStats &v = vector_map.last_stats(), &p = portable_map.last_stats();
    ASSERT_EQ(p.free_voxels, v.free_voxels) << "scan " << i;
    ASSERT_EQ(p.traversed, v.traversed) << "scan " << i;
    ASSERT_EQ(p.rays, v.rays) << "scan " << i;
    recentres += v.recentred;
    free_voxels += v.free_voxels;
    far_rays += v.rays - v.retained;
    if (i % 5 == 4) {
      ASSERT_TRUE(all_counts(portable_map) == all_counts(vector_map)) << "scan " << i;
      EXPECT_EQ(portable_map.occupied_count(), vector_map.occupied_count());
    }
  }
  EXPECT_GE(recentres, 2u);
  EXPECT_GT(free_voxels, 100000u);
  EXPECT_GT(far_rays, 1000u);
}

TEST(WalkPaths, BadPointInAScanThatWouldMoveTheBoxLeavesTheMapUnchanged) {
  VoxelWindowMap map(small_box());
  const synth::BoxWorld hall = synth::make_hall();
  synth::LidarModel lidar;
  lidar.rings = 16;
  lidar.columns = 256;
  const Vec3 o(0.0, 0.0, 1.5);
  map.insert(o, synth::scan(hall, lidar, synth::pose_at(o), 1));
  const auto before = all_counts(map);
  const Box region = map.region();
  // 6 m on: more than a quarter of the 32 m box, so this scan would move it.
  const Vec3 far(10.0, 0.0, 1.5);
  auto pts = synth::scan(hall, lidar, synth::pose_at(far), 2);
  pts.back().x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(map.insert(far, pts), std::invalid_argument);
  EXPECT_EQ(map.window_size(), 1u);
  EXPECT_TRUE(map.region().min == region.min && map.region().max == region.max);
  EXPECT_TRUE(all_counts(map) == before);
  // The same scan without the bad point does move it.
  pts.pop_back();
  map.insert(far, pts);
  EXPECT_TRUE(map.last_stats().recentred);
}

}  // namespace
