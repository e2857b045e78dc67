#pragma once
// A rotating multi-beam LiDAR, Ouster OS0-128-like by default. All beams of
// one azimuth column fire together; the columns sweep once per period, so a
// scan taken while the vehicle moves is distorted exactly like a real one.
#include <cmath>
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
  /// More of the airframe in base_link (props, arms, legs, payload), masked or
  /// returned like the body. Empty by default; airframe_m210() gives the paper's.
  std::vector<Box> airframe_parts;

  // The artefacts of a real sensor (issue 23). The defaults are the ideal
  // sensor; each comment gives an Ouster OS0-128's value.
  /// Beams blocked by the airframe return its range (a real sensor sees its
  /// props and legs) instead of nothing. OS0 on a multirotor: true.
  bool airframe_returns = false;
  /// m per m: growth of the range noise's 1-sigma with range. OS0: 0.0005 (1.5 cm + 2.5 cm at 50 m).
  double range_noise_per_m = 0.0;
  /// rad: full angle of the beam. Its footprint, r * divergence wide, spreads the
  /// range by r * divergence / 2 * tan(incidence) on an oblique surface. OS0: 0.0061 (0.35 deg).
  double beam_divergence = 0.0;
  /// Probability that a beam whose neighbour (the next ring, the previous
  /// column) ranges mixed_pixel_edge farther or nearer than a continuous
  /// surface at its incidence would returns in between: its footprint
  /// straddles the edge. OS0: 0.5.
  double mixed_pixel_prob = 0.0;
  double mixed_pixel_edge = 0.3;  ///< m
  /// m: range at which a surface of reflectivity 1 at normal incidence is
  /// detected half the time (0: no range limit but max_range). The limit
  /// scales with sqrt(reflectivity * cos(incidence)). OS0: 55 (35 m at 10 %).
  double detection_range = 0.0;
  double reflectivity = 0.5;  ///< of every surface (worlds carry none yet)
  /// rad: 1-sigma of each beam's elevation and azimuth offset from its
  /// nominal direction (intrinsic calibration error): rays are cast along the
  /// true direction, points reported along the nominal one. OS0 as shipped: 0.0005.
  double calibration_error = 0.0;
  uint64_t calibration_seed = 1;  ///< which sensor: the offsets are drawn once from it
  /// s: 1-sigma error of a sweep's time stamp (the host stamps it, not the
  /// sensor's clock). OS0 with PTP: 1e-5; stamped on arrival by a busy host: 0.002.
  double stamp_jitter = 0.0;
  /// Probability that a packet of 16 columns is lost on the link (its columns have no points). OS0 on a busy link: 0.001.
  double packet_loss = 0.0;
  /// Probability that a whole sweep is lost (the driver drops it). 0.002.
  double sweep_loss = 0.0;
  static constexpr int kColumnsPerPacket = 16;  ///< as the Ouster sensors send them

  double period() const { return 1.0 / rate_hz; }
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The paper's DJI Matrice 210 v2 around its LiDAR (base_link): four arms with
/// their props and two landing legs, beside the central body.
std::vector<Box> airframe_m210();

/// A beam's range and incidence cosine, kept for the next column's mixed-pixel test.
struct PreviousHit {
  float range = INFINITY;
  float cosi = 1.f;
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
  /// Range to the airframe along a blocked beam (with airframe_returns), else -1.
  double airframe_range(int ring, int column) const;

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
    /// The whole sweep is lost (sweep_loss): it fires nothing and must not be delivered.
    bool lost() const { return lost_; }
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
    NoiseStream artefacts_;          ///< a second stream: artefacts never shift the classic one
    std::vector<PreviousHit> last_hit_;  ///< per ring, the previous column's hit (mixed pixels)
    double t_start_ = 0.0;           ///< the true start; scan_->stamp carries the jitter
    bool lost_ = false;
    bool packet_lost_ = false;       ///< the packet of next_column_
    int next_column_ = 0;
  };

 private:
  /// Casts column c of a sweep into scan.
  void fire_column(int c, const World& world, const Iso3& T, double t_start, NoiseStream& noise,
                   NoiseStream& artefacts, std::vector<PreviousHit>& last_hit, Scan& scan) const;
  /// Smoke along a column's beams: early returns replace ranges[k] (cosi[k] = -1 marks them),
  /// transmission[k] is the two-way power share that reaches a target behind it.
  void smoke_column(const std::vector<SmokeSpec>& smoke, const Vec3f& origin, const Vec3f* dirs, int n,
                    NoiseStream& artefacts, float* ranges, float* cosi, float* transmission) const;
  /// Glass panes along a column's beams: a share `reflectance` returns from the pane, the rest passes.
  void glass_column(const std::vector<GlassSpec>& glass, const Vec3& origin, const Vec3f* dirs, int n,
                    NoiseStream& artefacts, float* ranges, float* cosi) const;
  /// Airframe returns of column c (beams the airframe blocks), if they are on.
  void airframe_column(int c, float tc, NoiseStream& artefacts, Scan& scan) const;
  bool artefacts_on() const;

  LidarConfig config_;
  std::vector<Vec3f> dirs_;      ///< unit beam directions as reported, column-major
  std::vector<Vec3f> cast_dirs_; ///< as cast (calibration error); empty: the same as dirs_
  std::vector<uint8_t> masked_;  ///< per beam, column-major
  std::vector<float> airframe_range_;  ///< per beam: range to the airframe (masked beams)
};

}  // namespace kestrel::sim
