#pragma once
// The replanning protocol of Schleich & Behnke (ICRA 2021) run on any
// planning plugin: plan from the start, then replan from the state
// `replan_ahead` seconds along the current trajectory until the goal is
// reached; the maximum replanning time per task is the figure of merit.
#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include "kestrel/slots/planning.hpp"

namespace kestrel::cli {

struct TaskResult {
  bool success = false;
  std::string failure;
  /// The last plan's status: why a failed task failed (ExactSolution for a
  /// reached goal; a task that ran out of replans ends on a usable status).
  PlanStatus last_status = PlanStatus::ExactSolution;
  int plans = 0;
  double max_plan_time_s = 0;
  std::vector<double> plan_times_s;
  /// CPU time of each plan (the process's, all threads: a planner may plan
  /// on worker threads): beside the wall time, which a busy machine inflates.
  std::vector<double> plan_cpu_times_s;
  double path_length_m = 0;      ///< of the flown trajectory
  int64_t expansions = 0;        ///< summed over the task's plans
  double duration_s = 0;         ///< flown trajectory
  double control_cost = 0;       ///< integral of |u|^2
  double min_clearance_m = 0;    ///< to obstacle centres, along the flown trajectory
  double max_speed = 0;

  double total_plan_time_s() const { return sum(plan_times_s); }
  double total_plan_cpu_s() const { return sum(plan_cpu_times_s); }
  double max_plan_cpu_s() const {
    return plan_cpu_times_s.empty() ? 0.0 : *std::max_element(plan_cpu_times_s.begin(), plan_cpu_times_s.end());
  }

 private:
  static double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }
};

struct ProtocolSettings {
  double replan_ahead = 1.0, budget = 1.0, goal_tolerance = 0.5;
  int max_replans = 300;
  bool fixed_charge = false;  ///< PlanRequest::deterministic: budgets in work, not wall-clock time
};

/// One task of a compare: a planner variant on a problem at a seed and goal.
struct CompareTask {
  std::string planner, problem;
  uint64_t seed = 0;
  int goal = 0;
  TaskResult r;
};

TaskResult run_task(Planner& planner, const ObstacleMapPtr& map, const Box& bounds, const Vec3& start,
                    const Vec3& goal, const ProtocolSettings& s);

}  // namespace kestrel::cli
