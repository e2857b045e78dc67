#pragma once
// The mission as a state machine over its tasks (takeoff, goto, hover, rotate,
// land). Each tick it says what the vehicle should do; the executive turns
// that into plans, waypoints and commands.
#include <string>
#include <vector>

#include "kestrel/config.hpp"
#include "kestrel/context.hpp"
#include "kestrel/slots/tracking.hpp"

namespace kestrel {

struct MissionIntent {
  enum Kind { HoldAt, FollowPlan, Land, Done, Failed } kind = HoldAt;
  Waypoint waypoint;         ///< HoldAt: the waypoint to fly to
  Vec3 goal = Vec3::Zero();  ///< FollowPlan: the goal to plan to
  double yaw = 0;            ///< FollowPlan: yaw to hold while flying
  bool new_goal = false;     ///< FollowPlan: this tick started the task (plan now)
};

class MissionRunner {
 public:
  MissionRunner(const MissionConfig& cfg, const Pose& start);
  /// `landed` is the executive's on-ground detection.
  MissionIntent update(double t, const VehicleState& est, const TrackingOutput& track, bool landed);
  /// Replaces the remaining mission with one goto (the operator's goal).
  void insert_goal(const Vec3& goal, double yaw);
  // Operator console (issue 9).
  /// The operator's hold: hover at p until the operator's next goal (the current task is abandoned).
  void insert_hold(const Vec3& p, double yaw);
  /// The operator's land: land where the vehicle is; the rest of the mission is dropped.
  void land_now();
  std::string phase() const;
  bool finished() const { return index_ >= tasks_.size() || failed_; }
  bool failed() const { return failed_; }
  const std::string& failure() const { return failure_; }
  const Json& results() const { return results_; }

 private:
  void start_task(double t, const VehicleState& est);
  /// Makes `t` the current task; a started task is abandoned (recorded with `why`).
  void insert_now(const MissionTask& t, const std::string& why);
  void finish_task(double t, bool ok, const std::string& why);

  std::vector<MissionTask> tasks_;
  size_t index_ = 0;
  bool started_ = false;
  double task_t0_ = 0;
  Pose start_;
  Vec3 hold_p_;       ///< where HoldAt tasks hold (the last target)
  double hold_yaw_;
  bool failed_ = false;
  std::string failure_;
  double settled_since_ = -1;
  Json results_ = Json::array();
};

}  // namespace kestrel
