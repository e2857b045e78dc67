#pragma once
// What the executive tells observers of a flight (the live operator console,
// the MCAP log), and what an operator can tell the mission back.
//
// Observers are called on the flight loop's thread, so they must be cheap and
// must never block: anything slow (encoding, sockets, disk) belongs on a
// thread of the observer's own. Arguments are shared or small, so keeping a
// copy is cheap. Nothing here may change what the vehicle does: a flight with
// observers is bit-for-bit the flight without them.
#include <deque>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "kestrel/context.hpp"
#include "kestrel/obstacle_map.hpp"
#include "kestrel/types.hpp"

namespace kestrel {

/// Fixed facts of a flight, told once before the first tick.
struct FlightInfo {
  std::string mission;
  Pose initial_pose;                  ///< base_link in map at start
  Iso3 T_base_lidar = Iso3::Identity();  ///< the LiDAR's mounting (base_link -> lidar)
  Box geofence;                       ///< the supervisor's geofence (map)
};

class FlightObserver {
 public:
  virtual ~FlightObserver() = default;
  virtual void on_start(const FlightInfo& /*info*/) {}
  /// One LiDAR sweep as delivered (LiDAR frame), at executive time t.
  virtual void on_scan(double /*t*/, const ScanPtr& /*scan*/) {}
  /// A new obstacle-map snapshot became the planner's map.
  virtual void on_map(double /*t*/, const ObstacleMapPtr& /*map*/) {}
  /// The trajectory the tracker now follows, sampled (empty: none, holding).
  virtual void on_plan(double /*t*/, const std::vector<Vec3>& /*path*/) {}
  /// The estimator's state (base_link in map) at the estimator rate.
  virtual void on_state(double /*t*/, const VehicleState& /*state*/) {}
  /// The waypoint sent to the controller, and the mission phase and safety mode.
  virtual void on_waypoint(double /*t*/, const Waypoint& /*wp*/, const std::string& /*phase*/,
                           const std::string& /*mode*/) {}
  /// Failsafe transitions, plugin faults, operator replies: one log line each.
  virtual void on_event(double /*t*/, LogLevel /*level*/, const std::string& /*source*/,
                        const std::string& /*msg*/) {}
  /// The flight ended: the loop has stopped, the plugins are still loaded.
  /// An observer must let go of every scan and map it holds before it returns
  /// (they may live in plugin code); it may block to do so.
  virtual void on_end(double /*t*/) {}
};

/// An operator's request to the mission. Goals are validated by the executive
/// (finite, in the geofence, not in an obstacle) before the mission sees them.
struct OperatorCommand {
  /// Invalid: the console could not read the request; the executive answers it (with `problem`).
  enum Kind { Goal, Hold, Land, Invalid } kind = Goal;
  Vec3 position = Vec3::Zero();                          ///< Goal: target in map
  double yaw = std::numeric_limits<double>::quiet_NaN();  ///< Goal: NaN keeps the heading
  bool keep_altitude = false;  ///< Goal: fly at the current altitude (a pose clicked on a viewer's ground plane)
  std::string problem;         ///< Invalid: why
  std::string origin;          ///< who sent it, for the log
};

/// The queue between an operator (any thread) and the mission runner (the
/// flight loop, which polls it each mission step). Bounded: an operator who
/// floods it loses the oldest requests, never blocks the flight.
class OperatorCommands {
 public:
  static constexpr size_t kCapacity = 16;
  void push(OperatorCommand c) {
    std::lock_guard<std::mutex> lock(mu_);
    if (q_.size() >= kCapacity) q_.pop_front();
    q_.push_back(std::move(c));
  }
  std::vector<OperatorCommand> take() {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<OperatorCommand> out(q_.begin(), q_.end());
    q_.clear();
    return out;
  }

 private:
  std::mutex mu_;
  std::deque<OperatorCommand> q_;
};

}  // namespace kestrel
