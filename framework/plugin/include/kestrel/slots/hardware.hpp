#pragma once
#include <limits>
#include <string>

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

/// What a vehicle's flight controller reports (issue 25). Simulated hardware
/// and replays have none: `reported` stays false and the executive flies as
/// it always did.
struct FlightControllerStatus {
  bool reported = false;     ///< the hardware has a flight controller that reports
  bool connected = false;    ///< it has been heard from (before: the executive waits, its flight clock not started)
  bool link_ok = true;       ///< its heartbeats arrive
  bool in_control = false;   ///< the executive's commands fly the vehicle (guided mode, armed)
  bool armed = false;
  bool yielded = false;      ///< a pilot or the autopilot took the vehicle: the executive stops flying it, for good
  bool battery_low = false;  ///< below the hardware's landing threshold
  double battery_voltage = std::numeric_limits<double>::quiet_NaN();  ///< V
  double battery_remaining = -1;  ///< 0..1, -1 unknown
  double clock_offset = 0;   ///< s, the flight controller's clock minus the host's (0 until synchronised)
  std::string mode;          ///< the flight controller's mode, by its own name
  std::string phase;         ///< the hardware's hand-over phase ("arming", "in control"), for messages
  std::string error;         ///< non-empty: the vehicle cannot be flown (a refused arming): the flight ends
  std::string reason;        ///< why it yielded, or why the link is down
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
  /// The flight controller's state, read by the loop after each advance().
  /// Before the flight clock starts the executive calls advance(0) (its
  /// samples discarded) until the status is `connected` or has an `error`.
  /// The executive starts the mission once `in_control`, commands armed
  /// before that to ask for it, yields for good on `yielded`, lands on a
  /// lost link or a low battery and ends the flight on `error`.
  virtual FlightControllerStatus flight_controller() const { return {}; }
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
