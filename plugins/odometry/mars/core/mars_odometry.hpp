#pragma once
// MARS-style LiDAR odometry (paper 3.C; Quenzel & Behnke, IROS 2021): scans
// become multi-resolution surfel maps, a sliding window of the newest scans
// is registered together against a keyframe-based local surfel map, and
// the sensor trajectory inside the window is a continuous-time B-spline so
// every point is placed at its own time (no separate deskewing step).
// Plain class: no plugins, clock or YAML.
#include <algorithm>
#include <deque>
#include <future>
#include <optional>
#include <vector>

#include "coarse_align.hpp"
#include "kestrel/types.hpp"
#include "mars_config.hpp"
#include "registration.hpp"
#include "spline.hpp"
#include "surfel_map.hpp"
#include "sweep_stream.hpp"

namespace kestrel::mars {

class MarsOdometry {
 public:
  /// T_base_lidar: the LiDAR's pose in base_link. Throws on an invalid config.
  MarsOdometry(const MarsConfig& cfg, const Iso3& T_base_lidar);

  /// Keeps the recent attitudes: the first scan's orientation is gravity
  /// aligned from them, and each later scan gets a roll/pitch prior from the
  /// samples inside its sweep (MarsConfig::imu_tilt_std).
  void add_imu(const ImuSample& imu);

  /// The estimator's latest state, base_link relative to the first scan's
  /// (the frame of process()'s estimates): the prediction a degenerate
  /// direction is held to (MarsConfig::degenerate_prior).
  void set_state_prior(const VehicleState& state);

  /// The next sweep as it is fired (any thread, returns at once): its
  /// finished segments' surfels are built in the background, and process()
  /// builds only the rest. The estimate is the same with or without.
  /// False: not taken in (see SweepStream::offer).
  bool offer(const ScanProgress& progress) { return stream_.offer(progress); }
  SweepStream& stream() { return stream_; }
  const SweepStream& stream() const { return stream_; }

  /// Registers one sweep; returns base_link at scan.end_time() relative to
  /// base_link at the first scan (identity there), as the slot's contract
  /// asks. Internally the map frame is gravity aligned by the IMU's attitude.
  /// Throws std::invalid_argument for bad input (see odom::check_scan).
  OdometryEstimate process(const Scan& scan);

  /// The last scan's points moved to its end time, in base_link. `scan` is
  /// the one last given to process(): only its sensor poses are kept, since
  /// in flight no one asks and a pass over every point per sweep is saved.
  /// Throws std::invalid_argument for any other scan.
  std::vector<Vec3f> deskewed_last_scan(const Scan& scan) const;
  /// The spline (sensor = LiDAR frame in map).
  const UniformSpline& spline() const { return spline_; }
  /// The local map, once the last keyframe is in it.
  const LocalSurfelMap& local_map() const {
    finish_map_update();
    return map_;
  }
  const RegistrationResult& last_registration() const { return last_reg_; }
  /// The coarse alignment of the last sweep (identity: the prediction was in the rounds' basin).
  const CoarseAlignment& last_coarse() const { return last_coarse_; }
  /// Sweeps whose prediction the coarse alignment found beyond the motion
  /// model: the trajectory restarted there (restart_at).
  int coarse_corrections() const { return coarse_corrections_; }
  /// Sweeps whose prediction the quick look found suspect (the full alignment ran).
  int coarse_checks() const { return coarse_checks_; }
  /// How far the last sweep's registration moved its predicted end pose
  /// (m, rad): the prediction's error, as far as the data tell.
  std::pair<double, double> last_prediction_error() const { return last_prediction_error_; }
  /// Returns the input filter dropped, over all sweeps.
  const odom::FilterCounts& filtered() const { return filtered_; }
  int keyframes_added() const { return keyframes_added_; }

 private:
  /// The sweep just registered: the spline as it placed the sweep (later
  /// rounds move it), from which its sensor poses are tabulated when needed.
  struct Sweep {
    UniformSpline spline;
    double stamp = 0.0;
    size_t points = 0;
    double tmax = 0.0;                   ///< the table spans [stamp, stamp + tmax]
    Iso3 T_base_end = Iso3::Identity();  ///< map -> base_link at the sweep's end
  };
  /// The sweep's sensor poses on a fine time table: 1024 samples place a
  /// point within 0.1 ms of its time at any realistic rate.
  struct PoseTable {
    static constexpr int kSize = 1024;
    double tmax = 0.0;
    std::vector<Iso3, Eigen::aligned_allocator<Iso3>> poses;
    PoseTable(const Sweep& sweep, WorkerPool* pool);
    /// A point of the sweep in the map frame, at its own time.
    Eigen::Vector3d in_map(const LidarPoint& lp) const {
      const int k = std::min(kSize - 1, static_cast<int>(lp.time / tmax * kSize));
      return poses[static_cast<size_t>(k)] * Eigen::Vector3d(lp.x, lp.y, lp.z);
    }
  };
  void keep_sweep(const Scan& scan, const Iso3& T_map_lidar_end);
  /// A new trajectory from this sweep on (the newest window scan alone), held at T_map_lidar.
  void restart_at(const Scan& scan, const Iso3& T_map_lidar);
  void maybe_keyframe(const Scan& scan, const Iso3& T_map_lidar_end);
  std::vector<TiltObservation> tilt_during(const Scan& scan) const;
  /// The first sweep's attitude: the IMU's fused one, else roll and pitch from its accelerometer.
  std::optional<Eigen::Matrix3d> initial_attitude() const;
  /// Sets the rotation of every control point whose knot is past t_from from the gyro.
  void predict_rotation(double t_from);
  /// Where the sweep's own pairs move the reported pose along the axes the
  /// prior held (MarsConfig::held_axis_from_scans); appends to note.
  Vec3 held_axis_step(const AxisPrior& prior, std::string* note) const;
  void fill_covariance(const Mat6& info, const Iso3& T_map_lidar_end, OdometryEstimate* est) const;
  /// Standard deviation (m) the strong terms give along localizability direction i.
  double localizability_sigma(const RegistrationResult& r, int i) const;
  /// The translation directions whose localizability is below
  /// degeneracy_ratio of the strongest's (unit, map frame; none: empty).
  WeakAxes unlocalizable(const RegistrationResult& r) const;
  /// Those directions, for the next sweep's registration
  /// (MarsConfig::drop_weak_terms, or an active axis prior; none otherwise).
  WeakAxes weak_axes(const RegistrationResult& r, const AxisPrior& prior) const;
  /// The estimator's position (set_state_prior) at t_end as a prior along
  /// the directions the last sweep left unlocalizable (none: inactive).
  AxisPrior axis_prior(const SplineSample<double>& predicted, double t_end) const;
  /// s: the oldest estimator state axis_prior carries to a sweep's end (the
  /// flight loop's is a few ms old).
  static constexpr double kMaxStateAge = 0.5;
  /// Projector onto the unlocalizable directions (zero: none).
  Mat3 weak_translation(const RegistrationResult& reg) const;
  /// Waits for the keyframe insertion under way (rethrows what it threw).
  void finish_map_update() const;

  MarsConfig cfg_;
  Iso3 T_base_lidar_;
  WorkerPool pool_;  // before the parts that use it
  ScanSurfelBuilder builder_;
  LocalSurfelMap map_;
  UniformSpline spline_;
  std::deque<WindowScan> window_;
  std::optional<double> last_stamp_;
  std::deque<ImuSample> imu_;     ///< the last second or so, in time order
  bool gravity_aligned_ = false;   ///< the map frame was levelled by the IMU (tilt priors apply)
  Iso3 last_keyframe_ = Iso3::Identity();
  Iso3 T_start_map_ = Iso3::Identity();  ///< inverse of the first base pose in the internal map
  std::optional<VehicleState> prior_;    ///< the estimator's latest state (set_state_prior)
  Sweep sweep_;
  RegistrationResult last_reg_;
  CoarseAlignment last_coarse_;
  int coarse_corrections_ = 0;
  int coarse_checks_ = 0;
  odom::FilterCounts filtered_;
  std::pair<double, double> last_prediction_error_{0.0, 0.0};
  int keyframes_added_ = 0;
  SweepStream stream_;  // after the builder it uses
  /// A keyframe goes into the map after process() has returned its estimate,
  /// while the flight loop uses it: only the next registration needs the map.
  /// Declared last, so that it is joined before the members it uses go.
  mutable std::future<void> map_update_;
};

}  // namespace kestrel::mars
