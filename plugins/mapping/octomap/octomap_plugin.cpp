// Adapter: the OctoMap baseline as a `mapping` plugin, for A/B runs against voxel_window.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "kestrel/obstacle_grid.hpp"
#include "kestrel/mapping/octomap_mapper.hpp"
#include "kestrel/plugin.hpp"
#include "kestrel/self_filter.hpp"
#include "kestrel/slots/mapping.hpp"

namespace {

using kestrel::mapping::OctoMapConfig;
using kestrel::mapping::OctoMapMapper;

kestrel::ParamSchema octomap_schema() {
  const OctoMapConfig d;
  return kestrel::ParamSchema()
      .add_double("resolution", d.resolution, "m", 0.01, 10.0, "leaf edge length (same as voxel_window's)")
      .add_double("max_range", d.max_range, "m", 0.1, 1000.0, "insertPointCloud maximum beam range")
      .add_double("self_filter_radius", 0.0, "m", 0.0, 5.0,
                  "returns this close to the sensor are not inserted: the airframe's own props and legs "
                  "(0: all inserted; 0.7 for the sim's m210 airframe with lidar_airframe_returns)")
      .add_vector("map_extent", {d.extent.x(), d.extent.y(), d.extent.z()}, "m", 3, 0.01, 4096.0,
                  "local region around the vehicle whose occupied leaves are obstacles (x, y, z)")
      .add_double("prob_hit", d.prob_hit, "", 0.5001, 0.9999, "sensor model: occupancy probability of a hit")
      .add_double("prob_miss", d.prob_miss, "", 0.0001, 0.4999, "sensor model: occupancy probability of a miss")
      .add_double("clamp_min", d.clamp_min, "", 0.0001, 0.9999, "lower clamping bound of a leaf's probability")
      .add_double("clamp_max", d.clamp_max, "", 0.0001, 0.9999, "upper clamping bound of a leaf's probability")
      .add_double("occupancy_threshold", d.occupancy_threshold, "", 0.0001, 0.9999,
                  "probability above which a leaf is occupied")
      .add_bool("discretize", d.discretize, "one ray per end voxel instead of per point (insertPointCloud flag)");
}

class OctoMapPlugin final : public kestrel::Mapping {
 public:
  void configure(const kestrel::Params& p, kestrel::Context& ctx) override {
    OctoMapConfig c;
    c.resolution = p.get_double("resolution");
    c.max_range = p.get_double("max_range");
    self_filter_radius_ = p.get_double("self_filter_radius");
    const std::vector<double>& e = p.get_vector("map_extent");
    if (e.size() != 3) throw std::invalid_argument("octomap: map_extent needs 3 values");
    c.extent = kestrel::Vec3(e[0], e[1], e[2]);
    c.prob_hit = p.get_double("prob_hit");
    c.prob_miss = p.get_double("prob_miss");
    c.clamp_min = p.get_double("clamp_min");
    c.clamp_max = p.get_double("clamp_max");
    c.occupancy_threshold = p.get_double("occupancy_threshold");
    c.discretize = p.get_bool("discretize");
    auto map = std::make_unique<OctoMapMapper>(c);  // validates
    std::lock_guard<std::mutex> lock(mutex_);
    map_ = std::move(map);
    snapshot_ = kestrel::make_empty_obstacle_map(c.resolution);
    ctx.log(kestrel::LogLevel::Info, "octomap: baseline at " + std::to_string(c.resolution) + " m");
  }

  void insert(const kestrel::RegisteredScan& scan) override {
    if (!map_) throw std::logic_error("octomap: insert before configure");
    if (!std::isfinite(scan.t)) throw std::invalid_argument("octomap: scan time stamp is not finite");
    const auto t0 = std::chrono::steady_clock::now();
    map_->insert(scan.origin, kestrel::beyond_self(scan, self_filter_radius_, kept_));
    kestrel::ObstacleMapPtr next =
        kestrel::make_grid_obstacle_map(map_->occupied_centres(), map_->config().resolution, scan.t);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lock(mutex_);
    occupied_ = next->centres().size();
    snapshot_ = std::move(next);
    memory_ = map_->memory_bytes();
    insert_ms_.push_back(ms);
  }

  kestrel::ObstacleMapPtr obstacles() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return snapshot_ ? snapshot_ : kestrel::make_empty_obstacle_map();
  }

  void counts(size_t* occupied, size_t* free) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    *occupied = occupied_;
    *free = 0;  // OctoMap's free leaves are pruned into cubes of any size: not counted per voxel
  }

  std::string write_native(const std::string& stem) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!map_) throw std::logic_error("octomap: write_native before configure");
    const std::string path = stem + ".bt";
    if (!map_->write_binary(path)) throw std::runtime_error("octomap: cannot write '" + path + "'");
    return path;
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
    j["memory_bytes"] = memory_;
    return j;
  }

 private:
  mutable std::mutex mutex_;  // guards the snapshot and figures read from other threads
  std::unique_ptr<OctoMapMapper> map_;
  kestrel::ObstacleMapPtr snapshot_;
  size_t occupied_ = 0, memory_ = 0;
  double self_filter_radius_ = 0.0;
  std::vector<kestrel::Vec3f> kept_;  // reused scan to scan
  std::vector<double> insert_ms_;
};

}  // namespace

KESTREL_PLUGIN(mapping, octomap, "1.0.0", "OctoMap occupancy baseline (insertPointCloud) for A/B against voxel_window",
               OctoMapPlugin, octomap_schema)
