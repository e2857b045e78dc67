#pragma once
#include "kestrel/plugin.hpp"

namespace kestrel {

/// Receives sensor data from the hardware as it is produced.
class SensorSink {
 public:
  virtual ~SensorSink() = default;
  virtual void on_scan(ScanPtr scan) = 0;         ///< delivered at scan->end_time()
  virtual void on_imu(const ImuSample& imu) = 0;  ///< delivered at imu.t
  /// Optional, before on_scan(): the sweep under way, as it is fired (a
  /// simulator or a driver that streams its packets). Only from inside
  /// Hardware::advance(), on its caller's thread. The report must have an
  /// owner, the same seq, stamp, period and storage as the Scan that
  /// follows, growing counts, and points that never change once reported.
  virtual void on_scan_progress(const ScanProgress& /*progress*/) {}
};

/// Slot `hardware`: the vehicle and its sensors (a real MAV, the simulator, a replay).
class KESTREL_API Hardware : public Plugin {
 public:
  ~Hardware() override;
  /// Advances to time t_end: the simulator integrates its dynamics and emits
  /// every sensor sample stamped in (previous t_end, t_end]; real hardware
  /// drains what arrived. Precondition: t_end is non-decreasing.
  virtual void advance(double t_end, SensorSink& sink) = 0;
  /// The latest low-level command; held until the next one.
  virtual void command(const AttitudeCommand& cmd) = 0;
  /// Pose of the LiDAR in base_link.
  virtual Iso3 lidar_extrinsic() const = 0;
  /// Simulated hardware returns its truth; everything else nullptr.
  virtual const GroundTruthSource* ground_truth() const { return nullptr; }
  /// Pose of base_link in `map` at start-up: it defines the map frame. The
  /// simulator returns its world's start pose; a vehicle returns identity or a
  /// surveyed take-off pose. Odometry plugins estimate relative to their own
  /// start; the executive composes the two.
  virtual Pose initial_pose() const { return Pose(); }
  /// True once the hardware has no more data to give (a replay that ended).
  virtual bool finished() const { return false; }
  /// The executive's loop has stalled (its watchdog saw no step for
  /// supervisor.watchdog_timeout, issue 24): fly the vehicle's own failsafe
  /// (level, hover, then land) without the executive and ignore its commands
  /// from now on. Called from the watchdog's thread, once, possibly while
  /// advance() or command() runs on the loop's. Returns false when the
  /// hardware has no failsafe of its own (a replay): the executive logs it.
  virtual bool failsafe(const std::string& why) {
    (void)why;
    return false;
  }
};

}  // namespace kestrel
