// Adapter: the windowed voxel map (paper 3.D) as the `mapping` slot's default plugin.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "kestrel/mapping/lazy_obstacle_map.hpp"
#include "kestrel/mapping/voxel_window.hpp"
#include "kestrel/plugin.hpp"
#include "kestrel/self_filter.hpp"
#include "kestrel/slots/mapping.hpp"

namespace {

using kestrel::mapping::VoxelWindowConfig;
using kestrel::mapping::VoxelWindowMap;

kestrel::ParamSchema voxel_window_schema() {
  const VoxelWindowConfig d;
  return kestrel::ParamSchema()
      .add_double("resolution", d.resolution, "m", 0.01, 10.0, "voxel edge length (paper: 0.25)")
      .add_int("window_scans", d.window_scans, "", 1, kestrel::mapping::kMaxWindowScans,
               "scans whose measurements count, N (paper: 30)")
      .add_double("max_range", d.max_range, "m", 0.1, 1000.0, "beams are ray-traced up to this range; longer ones leave no hit")
      .add_double("self_filter_radius", 0.0, "m", 0.0, 5.0,
                  "returns this close to the sensor are not inserted: the airframe's own props and legs "
                  "(0: all inserted; 0.7 for the sim's m210 airframe with lidar_airframe_returns)")
      .add_vector("map_extent", {d.extent.x(), d.extent.y(), d.extent.z()}, "m", 3, 0.04, 4096.0,
                  "size of the egocentric local map (x, y, z), rounded up to 2^k voxels")
      .add_int("min_hits", d.min_hits, "", 1, 255, "hits in the window a voxel needs to be occupied")
      .add_double("occupied_ratio", d.occupied_ratio, "", 0.01, 1.0,
                  "hits / (hits + misses) in the window a voxel needs to be occupied")
      .add_bool("remember_unobserved", d.remember_unobserved,
                "an occupied voxel no scan of the window observes stays occupied until a scan sees it again (the "
                "top of a tall wall above the LiDAR's field of view once close); false: the paper's plain window");
}

class VoxelWindowPlugin final : public kestrel::Mapping {
 public:
  void configure(const kestrel::Params& p, kestrel::Context& ctx) override {
    VoxelWindowConfig c;
    c.resolution = p.get_double("resolution");
    c.window_scans = static_cast<int>(p.get_int("window_scans"));
    c.max_range = p.get_double("max_range");
    self_filter_radius_ = p.get_double("self_filter_radius");
    const std::vector<double>& e = p.get_vector("map_extent");
    if (e.size() != 3) throw std::invalid_argument("voxel_window: map_extent needs 3 values");
    c.extent = kestrel::Vec3(e[0], e[1], e[2]);
    c.min_hits = static_cast<int>(p.get_int("min_hits"));
    c.occupied_ratio = p.get_double("occupied_ratio");
    c.remember_unobserved = p.get_bool("remember_unobserved");
    c.validate();
    std::lock_guard<std::mutex> lock(mutex_);
    map_ = std::make_unique<VoxelWindowMap>(c);
    snapshot_ = kestrel::make_empty_obstacle_map(c.resolution);
    ctx.log(kestrel::LogLevel::Info, "voxel_window: " + std::to_string(map_->memory_bytes() >> 20) +
                                         " MiB local map, " + std::to_string(c.window_scans) + "-scan window");
  }

  void insert(const kestrel::RegisteredScan& scan) override {
    if (!map_) throw std::logic_error("voxel_window: insert before configure");
    if (!std::isfinite(scan.t)) throw std::invalid_argument("voxel_window: scan time stamp is not finite");
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> map_lock(map_mutex_);
    map_->insert(scan.origin, kestrel::beyond_self(scan, self_filter_radius_, kept_));  // throws before touching the map on bad input
    // The nearest-obstacle index is built on the snapshot's first distance
    // query (the planner asks at 1 Hz, scans come at 10 Hz).
    kestrel::ObstacleMapPtr next = std::make_shared<kestrel::mapping::LazyObstacleMap>(
        map_->occupied_centres(), map_->config().resolution, scan.t);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const size_t occupied = map_->occupied_count();
    const size_t memory = map_->memory_bytes();
    map_lock.unlock();
    std::lock_guard<std::mutex> lock(mutex_);
    snapshot_ = std::move(next);
    occupied_ = occupied;
    memory_ = memory;
    insert_ms_.push_back(ms);
  }

  kestrel::ObstacleMapPtr obstacles() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return snapshot_ ? snapshot_ : kestrel::make_empty_obstacle_map();
  }

  void counts(size_t* occupied, size_t* free) const override {
    *free = free_count();
    std::lock_guard<std::mutex> lock(mutex_);
    *occupied = occupied_;
  }

  kestrel::Json report() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    kestrel::Json j;
    j["scans"] = insert_ms_.size();
    if (!insert_ms_.empty()) {
      std::vector<double> v = insert_ms_;
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      j["insert_median_ms"] = v[v.size() / 2];
      j["insert_max_ms"] = *std::max_element(insert_ms_.begin(), insert_ms_.end());
    }
    j["occupied_voxels"] = occupied_;
    j["free_voxels"] = free_count();
    j["memory_bytes"] = memory_;
    return j;
  }

 private:
  /// Free voxels, counted when asked (a walk over the occupied ones: not
  /// worth doing for every scan), between inserts.
  size_t free_count() const {
    std::lock_guard<std::mutex> lock(map_mutex_);
    return map_ ? map_->free_count() : 0;
  }

  mutable std::mutex mutex_;      // guards the snapshot and figures read from other threads
  mutable std::mutex map_mutex_;  // held while the map changes, for the figures read from it
  std::unique_ptr<VoxelWindowMap> map_;
  kestrel::ObstacleMapPtr snapshot_;
  size_t occupied_ = 0, memory_ = 0;
  double self_filter_radius_ = 0.0;
  std::vector<kestrel::Vec3f> kept_;  // reused scan to scan
  std::vector<double> insert_ms_;
};

}  // namespace

KESTREL_PLUGIN(mapping, voxel_window, "1.0.0", "Windowed voxel occupancy map with 3D DDA ray tracing (paper 3.D)",
               VoxelWindowPlugin, voxel_window_schema)
