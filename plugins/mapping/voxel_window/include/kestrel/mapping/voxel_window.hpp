#pragma once
// The paper's occupancy map (3.D): each scan's points are binned into 25 cm
// voxels, a 3D DDA ray is traced from the sensor origin to every retained
// voxel, each voxel passed that is not itself retained counts once towards
// free and every retained voxel once towards occupied. Only the last N = 30
// scans count, so drift and moving objects leave no stale voxels. (With
// remember_unobserved, an occupied voxel that no scan of the window observes
// keeps its decision until one does: what the LiDAR cannot see, it cannot see
// change.)
//
// The window is kept per voxel as a bit history (window_history.hpp): one
// bit per scan for "hit" and one for "observed", aged lazily when the voxel
// is next touched. Dropping the oldest scan therefore costs nothing per
// voxel, and memory is fixed (9 bytes and a bit a voxel) instead of growing
// with the scans' voxel lists. The map is egocentric: a fixed-size
// ring-buffer box that follows the vehicle.
//
// Plain class, free of the plugin machinery; not thread-safe (one writer).
#include <cstdint>
#include <utility>
#include <vector>

#include "kestrel/mapping/huge_array.hpp"
#include "kestrel/mapping/local_grid.hpp"
#include "kestrel/mapping/slot_index.hpp"
#include "kestrel/mapping/window_history.hpp"
#include "kestrel/types.hpp"

namespace kestrel {
namespace mapping {

/// Parameters of the windowed voxel map. validate() is the one place they are checked.
struct VoxelWindowConfig {
  double resolution = 0.25;  ///< voxel edge, m (paper: 25 cm)
  int window_scans = 30;     ///< scans whose measurements count (paper: N = 30), at most kMaxWindowScans
  double max_range = 50.0;   ///< beams longer than this are traced only up to it and leave no hit, m
  /// Local map size, m, per axis; rounded up to a power-of-two number of voxels.
  Vec3 extent = Vec3(64.0, 64.0, 16.0);
  int min_hits = 1;             ///< a voxel needs at least this many hits in the window to be occupied
  /// ... and hits / (hits + misses) at least this. The paper gives no value;
  /// 0.32 is the decision of OctoMap's default sensor model (hit 0.7, miss
  /// 0.4: occupied once the hits' log-odds outweigh the misses'), which keeps
  /// grazing-incidence floor voxels, hit in only some scans, occupied.
  double occupied_ratio = 0.32;
  /// An occupied voxel that no scan of the window observes keeps its decision
  /// until a scan sees it again (one that then passes through it frees it).
  /// The window is there to forget what the LiDAR sees has changed; a voxel it
  /// cannot see, such as the top of a 10 m wall once the vehicle is close and
  /// the top is above the 45° field of view, would otherwise be forgotten and
  /// planned through. false: the paper's plain window.
  bool remember_unobserved = true;

  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

enum class Occupancy : uint8_t { Unknown, Free, Occupied };

/// Figures of the last insert, for reports and benchmarks.
struct InsertStats {
  size_t points = 0;         ///< points in the scan
  size_t retained = 0;       ///< distinct hit voxels inside the local map
  size_t rays = 0;           ///< rays traced (one per distinct target voxel)
  size_t free_voxels = 0;    ///< distinct voxels counted free
  size_t traversed = 0;      ///< voxel visits by all rays
  bool recentred = false;    ///< the local map moved with the vehicle
};

class VoxelWindowMap {
 public:
  explicit VoxelWindowMap(const VoxelWindowConfig& config);

  /// Integrates one scan (end points and sensor origin in the map frame) and
  /// drops the scan that falls out of the window. Throws std::invalid_argument
  /// for a non-finite or absurd origin, a non-finite point, or an empty scan;
  /// the map is then unchanged.
  void insert(const Vec3& origin, const std::vector<Vec3f>& points);

  /// Centres of the occupied voxels, in the map frame.
  std::vector<Vec3f> occupied_centres() const;

  /// Decision for one voxel; Unknown outside the local map or when no scan in
  /// the window observed it.
  Occupancy state(const VoxelKey& key) const;
  Occupancy state_at(const Vec3& p) const { return state(key_of(p)); }
  /// Every voxel observed in the window with its decision (scans the whole grid: for tools and tests).
  std::vector<std::pair<VoxelKey, Occupancy>> observed_voxels() const;
  /// Hits and misses of a voxel in the window (0, 0 outside the local map).
  void counts(const VoxelKey& key, int* hits, int* misses) const;

  VoxelKey key_of(const Vec3& p) const;
  Vec3 centre_of(const VoxelKey& key) const { return (key.cast<double>().array() + 0.5) * cfg_.resolution; }

  size_t occupied_count() const { return occupied_.size(); }
  /// Voxels observed by at least one scan of the window.
  size_t observed_count() const { return observed_; }
  /// Observed voxels that are free: occupied ones remembered without an
  /// observation in the window (remember_unobserved) are not among the observed.
  size_t free_count() const;
  /// Scans in the window (at most window_scans).
  size_t window_size() const { return in_window_; }
  /// The local map's box in the map frame, m.
  Box region() const;
  /// Bytes held by the grid's histories and stamps, the expiry schedule and the occupied list.
  size_t memory_bytes() const;
  const InsertStats& last_stats() const { return stats_; }
  const VoxelWindowConfig& config() const { return cfg_; }

 private:
  /// The origin and that there are points; bin_points() checks each point.
  void validate_scan(const Vec3& origin, const std::vector<Vec3f>& points) const;
  /// Where the box's lower corner goes for a vehicle in voxel `vehicle` (changes nothing).
  VoxelKey placement(const VoxelKey& vehicle) const;
  void follow(const VoxelKey& new_lo);
  void shift_to(const VoxelKey& new_lo);
  void clear_all();
  void expire_oldest();
  void refresh_stale_stamps();
  /// Bins the scan for a box at `lo` into the scratch lists; throws on a
  /// non-finite point, before anything of the map has changed.
  void bin_points(const Vec3& origin, const std::vector<Vec3f>& points, const VoxelKey& lo);
  void count_hits();
  void trace_rays(const Vec3& origin);
  void count_misses(size_t fresh);
  /// History of slot s aged to the current scan.
  VoxelHistory current(uint32_t s) const { return history_.aged(hist_[s], history_.age(stamps_[s], now_)); }
  /// Starts loading slot s's history and stamp (for loops over scattered slots).
  void prefetch_slot(uint32_t s) const {
    __builtin_prefetch(&hist_[s], 1);
    __builtin_prefetch(&stamps_[s], 1);
  }
  /// Counts the current scan's measurement (hit or miss) into slot s, which this scan has not touched yet.
  void touch(uint32_t s, bool hit);
  /// Re-decides slot s from its current history and keeps occupied_ in step.
  void decide(uint32_t s, VoxelHistory h);
  /// Occupied, and no scan of the window has observed it since (remember_unobserved).
  bool remembered(VoxelHistory h) const {
    return cfg_.remember_unobserved && WindowHistory::listed(h) && WindowHistory::observations(h) == 0;
  }
  void list(uint32_t s);
  void unlist(uint32_t s);

  VoxelWindowConfig cfg_;
  double inv_res_;
  LocalGrid grid_;
  WindowHistory history_;
  bool placed_ = false;
  uint32_t now_ = 0;       // index of the current scan; stamps hold its low 8 bits
  size_t in_window_ = 0;   // scans in the window
  HugeArray<VoxelHistory> hist_;  // per slot
  HugeArray<uint8_t> stamps_;     // per slot: low 8 bits of the scan that last touched it
  HugeArray<uint32_t> visited_;   // per slot, one bit: retained or passed in the current scan (see ray_tracer.hpp)
  size_t sweep_next_ = 0;         // next slot refresh_stale_stamps() looks at
  // expiry_[t % N]: slots whose measurement of scan t matters once it expires
  // (the voxel held a hit then, or got its first hit later); they are
  // re-decided when scan t leaves the window, the only moment an untouched
  // voxel's decision can change.
  std::vector<std::vector<uint32_t>> expiry_;
  // last_touch_[b]: observed voxels whose newest measurement is the scan with low bits b.
  uint32_t last_touch_[256] = {};
  std::vector<uint32_t> occupied_;  // slots of occupied voxels
  SlotIndex listed_;                // slot -> its index in occupied_
  size_t observed_ = 0;
  // Per-insert scratch, kept to avoid reallocating every scan.
  std::vector<VoxelKey> hit_keys_;    // retained voxels of this scan ...
  std::vector<uint32_t> hit_slots_;   // ... and their slots
  std::vector<uint64_t> far_keys_;
  std::vector<uint32_t> fresh_slots_;  // voxels the rays counted free this scan
  InsertStats stats_;
};

}  // namespace mapping
}  // namespace kestrel
