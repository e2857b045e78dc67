#pragma once
#include "kestrel/plugin.hpp"
#include "kestrel/trajectory.hpp"

namespace kestrel {

enum class TrackingStatus {
  Idle,             ///< no trajectory
  Tracking,         ///< waypoints advance along the trajectory
  Waiting,          ///< case 1: behind the waypoint but on the path; waypoint held
  ReplanRequested,  ///< case 2: off the path by more than d_replan; plan anew from the current state
  Finished,         ///< the last waypoint (trajectory end) is published
};
const char* to_string(TrackingStatus s);

struct TrackingOutput {
  TrackingStatus status = TrackingStatus::Idle;
  Waypoint waypoint;            ///< the controller's goal
  double trajectory_time = 0;   ///< absolute trajectory time of the waypoint
};

/// Slot `tracking`: samples waypoints on the planned trajectory (paper 3.G).
class KESTREL_API Tracker : public Plugin {
 public:
  ~Tracker() override;
  /// Replaces the trajectory. The waypoint time continues where it is if the
  /// new trajectory contains it (a replan splices onto the kept prefix).
  virtual void set_trajectory(const Trajectory& trajectory, double yaw) = 0;
  /// One tracking step at time t for the current vehicle state. Idle without
  /// a trajectory; otherwise the waypoint is the trajectory's point at
  /// trajectory_time, also for a non-finite state (no exception).
  virtual TrackingOutput step(const VehicleState& state, double t) = 0;
  /// Forgets the trajectory (on hold / land).
  virtual void clear() = 0;
};

}  // namespace kestrel
