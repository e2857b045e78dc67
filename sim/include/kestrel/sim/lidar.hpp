#pragma once
// A rotating multi-beam LiDAR, Ouster OS0-128-like by default. All beams of
// one azimuth column fire together; the columns sweep once per period, so a
// scan taken while the vehicle moves is distorted exactly like a real one.
#include <functional>
#include <random>

#include "kestrel/sim/noise_stream.hpp"
#include "kestrel/sim/world.hpp"

namespace kestrel::sim {

using Rng = std::mt19937_64;

struct LidarConfig {
  int rings = 128;                       ///< beams, ring 0 is the lowest
  int columns = 1024;                    ///< azimuth columns per sweep (512, 1024 or 2048)
  double rate_hz = 10.0;                 ///< sweeps per second
  double fov_down = -45.0 * M_PI / 180;  ///< elevation of ring 0, rad
  double fov_up = 45.0 * M_PI / 180;     ///< elevation of the top ring, rad
  double min_range = 0.3;                ///< m, closer returns are dropped
  double max_range = 50.0;               ///< m, no return beyond
  double range_noise = 0.015;            ///< m, 1-sigma Gaussian range noise
  double dropout = 0.02;                 ///< probability a return is lost
  /// Returns at grazing incidence are lost more often: with |cos| below this
  /// the dropout probability rises linearly to 1 at |cos| = 0.
  double grazing_cos = 0.1;
  /// LiDAR in base_link. Default: slung under the airframe, as on the paper's M210.
  Iso3 extrinsic = Iso3(Eigen::Translation3d(0.05, 0.0, -0.15));
  bool mask_body = true;
  /// The vehicle's own airframe (central body with battery) in base_link:
  /// beams that would hit it never return (the "own body masked").
  Box body{Vec3(-0.25, -0.2, -0.05), Vec3(0.25, 0.2, 0.12)};

  double period() const { return 1.0 / rate_hz; }
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class LidarModel {
 public:
  explicit LidarModel(const LidarConfig& config);

  const LidarConfig& config() const { return config_; }
  /// Elevation of a ring, rad; evenly spaced from fov_down to fov_up.
  double elevation(int ring) const;
  /// Azimuth of a column in the LiDAR frame, rad: the head spins
  /// counter-clockwise (about +z) starting at +x.
  double azimuth(int column) const;
  /// Firing time of a column, seconds after the start of the sweep.
  double column_time(int column) const;
  /// True if the beam (ring, column) is blocked by the vehicle's own body.
  bool masked(int ring, int column) const;

  /// The LiDAR's pose in map at absolute time t.
  using PoseFn = std::function<Iso3(double t)>;

  /// One sweep starting at t_start: points in the LiDAR frame at their own
  /// firing instant, ordered by column then ring (point times non-decreasing).
  /// Misses, dropouts and masked beams produce no point.
  Scan sweep(const World& world, const PoseFn& lidar_pose_at, double t_start, Rng& rng,
             uint64_t seq = 0) const;

  /// A sweep cast column by column as its firing times pass, as the head fires
  /// them. A simulator casts each step's columns as soon as the vehicle's
  /// path up to them is known, so the casting overlaps with whatever the
  /// flight loop runs beside it (the odometry of the previous sweep), instead
  /// of all of it falling at the end of the sweep. The points are exactly
  /// those of sweep() with the same arguments.
  class SweepInProgress {
   public:
    /// Takes the sweep's one draw from rng, as sweep() does.
    SweepInProgress(const LidarModel& model, double t_start, Rng& rng, uint64_t seq);
    SweepInProgress(const SweepInProgress&) = delete;  // two copies would fill one scan
    SweepInProgress& operator=(const SweepInProgress&) = delete;
    /// Fires every column not yet fired whose firing time is before t: the
    /// pose function must already give its final answer there.
    void cast_before(const World& world, const PoseFn& lidar_pose_at, double t);
    bool complete() const { return next_column_ == model_->config_.columns; }
    /// The points fired so far. They stay where they are (the storage is
    /// reserved for a full sweep) and become the finished scan's first points.
    ScanProgress progress() const;
    /// The finished scan; fires what is left first. Its points move out of
    /// the storage progress() pointed into: for sweeps nobody streamed.
    Scan finish(const World& world, const PoseFn& lidar_pose_at);
    /// The same, in the storage progress() pointed into.
    std::shared_ptr<Scan> finish_shared(const World& world, const PoseFn& lidar_pose_at);

   private:
    const LidarModel* model_;
    std::shared_ptr<Scan> scan_;
    NoiseStream noise_;
    int next_column_ = 0;
  };

 private:
  /// Casts column c of a sweep into scan.
  void fire_column(int c, const World& world, const Iso3& T, double t_start, NoiseStream& noise, Scan& scan) const;

  LidarConfig config_;
  std::vector<Vec3f> dirs_;      ///< unit beam directions, column-major
  std::vector<uint8_t> masked_;  ///< per beam, column-major
};

}  // namespace kestrel::sim
