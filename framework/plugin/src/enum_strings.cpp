// Names of the framework's enums, as they appear in logs and summary.json.
#include "kestrel/context.hpp"
#include "kestrel/slots/planning.hpp"
#include "kestrel/slots/tracking.hpp"

namespace kestrel {

const char* to_string(LogLevel l) {
  switch (l) {
    case LogLevel::Debug: return "debug";
    case LogLevel::Info: return "info";
    case LogLevel::Warn: return "warn";
    case LogLevel::Error: return "error";
  }
  return "?";
}

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::ExactSolution: return "exact_solution";
    case PlanStatus::ApproximateSolution: return "approximate_solution";
    case PlanStatus::InvalidStart: return "invalid_start";
    case PlanStatus::InvalidGoal: return "invalid_goal";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::NoSolution: return "no_solution";
    case PlanStatus::Error: return "error";
  }
  return "?";
}

const char* to_string(TrackingStatus s) {
  switch (s) {
    case TrackingStatus::Idle: return "idle";
    case TrackingStatus::Tracking: return "tracking";
    case TrackingStatus::Waiting: return "waiting";
    case TrackingStatus::ReplanRequested: return "replan_requested";
    case TrackingStatus::Finished: return "finished";
  }
  return "?";
}

}  // namespace kestrel
