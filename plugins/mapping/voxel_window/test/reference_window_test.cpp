// VoxelWindowMap against a plain reference of the paper's rule (3.D), written
// the obvious way: per scan a set of hit voxels and a set of voxels that the
// reference DDA (dda.hpp) passes and that are not hit; the counts of a voxel
// are the number of the last N scans holding it in either set. The map's
// optimised walk, bit histories, expiry queue and ring-buffer box must give
// exactly these counts (hence decisions) for every voxel, scan after scan,
// also across box moves and with beams beyond the maximum range.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <map>
#include <unordered_set>
#include <vector>

#include "kestrel/mapping/dda.hpp"
#include "kestrel/mapping/voxel_window.hpp"
#include "synthetic_lidar.hpp"

namespace {

using namespace kestrel;
using namespace kestrel::mapping;

uint64_t pack(const VoxelKey& k) {
  constexpr int64_t kBias = 1 << 20;
  return (static_cast<uint64_t>(k.x() + kBias) << 42) | (static_cast<uint64_t>(k.y() + kBias) << 21) |
         static_cast<uint64_t>(k.z() + kBias);
}

struct ScanVoxels {
  std::unordered_set<uint64_t> hit;
  std::unordered_set<uint64_t> passed;  // passed by a ray and not hit
};

class ReferenceWindow {
 public:
  explicit ReferenceWindow(const VoxelWindowConfig& c) : cfg_(c) {}

  /// `box` is the local map's region for this scan (where the map under test put it).
  void insert(const Vec3& origin, const std::vector<Vec3f>& points, const Box& box) {
    const double inv = 1.0 / cfg_.resolution;
    auto key_of = [&](const Vec3& p) { return VoxelKey((p * inv).array().floor().cast<int>()); };
    auto inside = [&](const VoxelKey& k) { return box.contains((k.cast<double>().array() + 0.5).matrix() / inv); };
    if (box.min != box_.min || box.max != box_.max) forget_outside(inside);
    box_ = box;
    ScanVoxels s;
    std::vector<VoxelKey> targets;
    for (const Vec3f& pf : points) {
      const Vec3 p = pf.cast<double>(), d = p - origin;
      const double r = d.norm();
      if (r > cfg_.max_range) {
        targets.push_back(key_of(origin + d * (cfg_.max_range / r)));
        continue;
      }
      const VoxelKey k = key_of(p);
      if (inside(k)) s.hit.insert(pack(k));
      targets.push_back(k);
    }
    for (const VoxelKey& k : targets)
      dda_traverse(origin * inv, (k.cast<double>().array() + 0.5).matrix(), k, [&](int x, int y, int z, int) {
        const VoxelKey v(x, y, z);
        if (!inside(v)) return false;
        if (!s.hit.count(pack(v))) s.passed.insert(pack(v));
        return true;
      });
    scans_.push_back(std::move(s));
    if (scans_.size() > static_cast<size_t>(cfg_.window_scans)) scans_.pop_front();
  }

  /// (hits, misses) of every voxel observed in the window, keyed as the map's keys.
  std::map<uint64_t, std::pair<int, int>> counts() const {
    std::map<uint64_t, std::pair<int, int>> out;
    for (const ScanVoxels& s : scans_) {
      for (uint64_t k : s.hit) ++out[k].first;
      for (uint64_t k : s.passed) ++out[k].second;
    }
    return out;
  }

 private:
  // The map forgets voxels that leave its box: so does the reference.
  template <class Inside>
  void forget_outside(const Inside& inside) {
    constexpr int64_t kBias = 1 << 20;
    const uint64_t m = (1u << 21) - 1;
    auto unpack = [&](uint64_t u) {
      return VoxelKey(static_cast<int>((u >> 42) & m) - kBias, static_cast<int>((u >> 21) & m) - kBias,
                      static_cast<int>(u & m) - kBias);
    };
    for (ScanVoxels& s : scans_)
      for (auto* set : {&s.hit, &s.passed})
        for (auto it = set->begin(); it != set->end();) it = inside(unpack(*it)) ? std::next(it) : set->erase(it);
  }

  VoxelWindowConfig cfg_;
  Box box_;
  std::deque<ScanVoxels> scans_;
};

std::map<uint64_t, std::pair<int, int>> map_counts(const VoxelWindowMap& m) {
  std::map<uint64_t, std::pair<int, int>> out;
  for (const auto& kv : m.observed_voxels()) {
    int h, mi;
    m.counts(kv.first, &h, &mi);
    out[pack(kv.first)] = {h, mi};
    // The decision follows the counts as the config says.
    const bool occupied = h >= m.config().min_hits && h >= m.config().occupied_ratio * (h + mi);
    EXPECT_EQ(kv.second, occupied ? Occupancy::Occupied : Occupancy::Free);
  }
  return out;
}

TEST(VoxelWindowReference, CountsEqualThePlainWindowOfDdaWalksScanAfterScan) {
  VoxelWindowConfig cfg;
  cfg.extent = Vec3(32, 32, 8);  // small: the flight moves the box several times
  cfg.max_range = 14.0;          // the hall's far walls lie beyond it: clipped beams
  cfg.window_scans = 8;
  cfg.remember_unobserved = false;  // the reference is the paper's plain window
  VoxelWindowMap map(cfg);
  ReferenceWindow ref(cfg);
  const synth::BoxWorld hall = synth::make_hall();
  synth::LidarModel lidar;
  lidar.rings = 32;
  lidar.columns = 384;
  lidar.noise_sigma = 0.02;
  size_t recentres = 0, compared = 0;
  for (int i = 0; i < 24; ++i) {
    const Vec3 o(-12.0 + 1.0 * i, -5.0 + 0.4 * i, 1.5 + 0.05 * i);
    const auto pts = synth::scan(hall, lidar, synth::pose_at(o, 0.07 * i), 50 + i);
    map.insert(o, pts);
    ref.insert(o, pts, map.region());
    recentres += map.last_stats().recentred;
    if (i % 8 == 7) {
      const auto got = map_counts(map), want = ref.counts();
      ASSERT_EQ(got.size(), want.size()) << "scan " << i;
      ASSERT_TRUE(got == want) << "scan " << i;
      EXPECT_EQ(map.observed_count(), want.size());
      size_t occupied = 0;
      for (const auto& kv : want)
        occupied += kv.second.first >= cfg.min_hits &&
                    kv.second.first >= cfg.occupied_ratio * (kv.second.first + kv.second.second);
      EXPECT_EQ(map.occupied_count(), occupied) << "scan " << i;
      EXPECT_EQ(map.occupied_centres().size(), occupied);
      compared += want.size();
    }
  }
  EXPECT_GE(recentres, 2u);
  EXPECT_GT(compared, 50000u);
}

}  // namespace
