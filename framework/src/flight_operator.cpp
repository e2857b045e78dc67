// The flight loop's side of the operator console (issue 9): telling the
// observers what happens, and turning the operator's commands into mission
// changes after checking them. A goal the executive cannot fly safely is
// answered with a log line saying why, and the mission goes on unchanged.
#include <cmath>
#include <sstream>

#include "flight_loop.hpp"
#include "flight_records.hpp"

namespace kestrel {
namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(2);
  os << std::fixed << v;
  return os.str();
}
std::string fmt(const Vec3& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + ")"; }

/// Why an operator goal cannot be flown, or "" if it can. An obstacle counts
/// when an occupied voxel's centre is within one voxel of the goal (the goal
/// would be inside or touching it).
std::string goal_problem(const OperatorCommand& c, const Box& fence, const ObstacleMap& map) {
  if (!c.position.allFinite()) return "goal rejected: position is not finite";
  if (!std::isnan(c.yaw) && !std::isfinite(c.yaw)) return "goal rejected: yaw is not finite";
  if (!fence.contains(c.position))
    return "goal rejected: " + fmt(c.position) + " is outside the geofence " + fmt(fence.min) + " - " + fmt(fence.max);
  const double d = map.distance(c.position);
  if (d < map.resolution())
    return "goal rejected: " + fmt(c.position) + " is inside an obstacle of the current map (an occupied voxel " +
           fmt(d) + " m away)";
  return "";
}

}  // namespace

void FlightLoop::observe_start() {
  FlightInfo info;
  info.mission = cfg_.mission.name;
  info.initial_pose = initial_;
  info.T_base_lidar = T_base_lidar_;
  info.geofence = sup_.geofence();
  observe([&](FlightObserver& o) { o.on_start(info); });
}

void FlightLoop::observe_tick(double t) {
  if (opts_.observers.empty()) return;
  if (path_.empty() && !observed_path_empty_) {
    observe([&](FlightObserver& o) { o.on_plan(t, path_); });
    observed_path_empty_ = true;
  }
  const std::string phase = mission_.phase(), mode = to_string(modes_.mode());
  observe([&](FlightObserver& o) { o.on_waypoint(t, waypoint_, phase, mode); });
}

void FlightLoop::apply_operator(double t) {
  if (!opts_.commands) return;
  for (const OperatorCommand& c : opts_.commands->take()) {
    std::string reply;
    LogLevel level = LogLevel::Info;
    const bool failsafe = !nominal(modes_.mode());
    if (failsafe && c.kind != OperatorCommand::Invalid) {
      // The supervisor has the vehicle: the operator may make it safer (land
      // now), not send it anywhere.
      if (c.kind == OperatorCommand::Land) {
        sup_.request_land(t, "operator: land");
        mission_.land_now();
        reply = "land: the supervisor lands here (it was in " + std::string(to_string(modes_.mode())) + ")";
      } else if (c.kind == OperatorCommand::Hold) {
        reply = std::string("hold: the supervisor is already in ") + to_string(modes_.mode());
      } else {
        reply = std::string("goal rejected: the supervisor is in ") + to_string(modes_.mode()) +
                "; goals are taken again once it is nominal";
        level = LogLevel::Warn;
      }
    } else if (c.kind == OperatorCommand::Invalid) {
      reply = c.problem;
      level = LogLevel::Warn;
    } else if (c.kind == OperatorCommand::Goal) {
      OperatorCommand goal = c;
      if (goal.keep_altitude) goal.position.z() = state_.position.z();
      reply = goal_problem(goal, sup_.planning_bounds(state_.position), *map_);
      if (reply.empty()) {
        mission_.insert_goal(goal.position, goal.yaw);
        reply = "goal accepted: flying to " + fmt(goal.position);
      } else {
        level = LogLevel::Warn;
      }
    } else if (c.kind == OperatorCommand::Hold) {
      mission_.insert_hold(state_.position, state_.yaw());
      reply = "hold: hovering at " + fmt(state_.position) + " until the next goal";
    } else {
      mission_.land_now();
      reply = "land: landing here; the rest of the mission is dropped";
    }
    if (!c.origin.empty()) reply += " (from " + c.origin + ")";
    record_log(rec_, t, to_string(level), "operator", reply);
    observe([&](FlightObserver& o) { o.on_event(t, level, "operator", reply); });
  }
}

}  // namespace kestrel
