#pragma once
// The mission as a state machine over its tasks (takeoff, goto, hover, rotate,
// land). Each tick it says what the vehicle should do; the executive turns
// that into plans, waypoints and commands.
#include <optional>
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
  /// The goal the current goto asked for (its `position`) and how far it may
  /// move (its `relax`, goal_relaxation.hpp); nullopt for any other task, a
  /// direct goto, or a relax of 0.
  struct Relaxable {
    size_t task;                ///< index of the goto
    Vec3 requested;
    double radius;
    std::optional<Vec3> moved;  ///< where move_goal() sent it, if anywhere
  };
  std::optional<Relaxable> relaxable_goal() const;
  /// The current goto flies to `to` instead, and is reached there; `why` says
  /// why its own goal could not be planned to. Its result names the move.
  void move_goal(const Vec3& to, const std::string& why);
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
  /// The just finished goto's result names its move (move_goal), if any.
  void note_move(const Vec3& requested);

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
  std::optional<Vec3> moved_goal_;  ///< move_goal(): where the current goto flies instead
  std::string moved_why_;
  Json results_ = Json::array();
};

}  // namespace kestrel
