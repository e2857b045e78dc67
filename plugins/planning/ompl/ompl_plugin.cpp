// Adapter: registers the OMPL baselines (kestrel::ompl_planning) in the `planning` slot.
#include <algorithm>
#include <cmath>
#include <mutex>

#include "kestrel/ompl_planning/ompl_planner.hpp"
#include "kestrel/slots/planning.hpp"

namespace {

using kestrel::ompl_planning::OmplConfig;
using kestrel::ompl_planning::OmplStatus;

kestrel::ParamSchema ompl_schema() {
  const OmplConfig d;
  kestrel::ParamSchema s;
  s.add_enum("planner", "rrtconnect", {"rrtconnect", "rrtstar", "informed_rrtstar", "bitstar", "sst"},
             "OMPL planner: geometric (simplified, then flown through its corners) or kinodynamic (SST on the double integrator)")
      .add_double("d_min", d.d_min, "m", 0.0, 20.0, "clearance: states closer to an obstacle are invalid")
      .add_double("v_max", d.v_max, "m/s", 0.05, 20.0, "speed limit of the time parameterisation / state bounds")
      .add_double("a_max", d.a_max, "m/s^2", 0.1, 20.0, "per-axis acceleration limit")
      .add_double("check_resolution", d.check_resolution, "m", 0.01, 0.25, "motion validity checking step")
      .add_double("bounds_margin", d.bounds_margin, "m", 0.5, 1000.0, "without a finite geofence: box around start and goal")
      .add_double("simplify_fraction", d.simplify_fraction, "", 0.0, 0.9, "share of the budget for path simplification")
      .add_double("corner_margin", d.corner_margin, "m", 0.0, 2.0,
                  "geometric: the path keeps d_min plus this from obstacles, room to fly its corners without stopping")
      .add_double("goal_tolerance", d.goal_tolerance, "m", 0.01, 5.0, "kinodynamic: the goal region's distance to the goal")
      .add_double("goal_velocity_tolerance", d.goal_velocity_tolerance, "m/s", 0.01, 5.0,
                  "kinodynamic: the goal region's speed bound (from there it brakes and hops onto the goal)")
      .add_double("propagation_step", d.propagation_step, "s", 0.01, 0.25, "kinodynamic: propagation and checking step")
      .add_double("time_limit", d.time_limit, "s", 0.0, 1e4, "cap on each plan's compute time (0: the request's budget)")
      .add_int("seed", 1, "", 0, 4294967295.0, "OMPL random seed (xor the run's seed)")
      .add_double("iterations_per_second", 20000, "1/s", 1, 1e9,
                  "fixed-charge (bit-exact) runs: the budget in planner iterations per second of the time budget "
                  "(time_limit caps it the same way), instead of the clock");
  return s;
}

class OmplPlugin final : public kestrel::Planner {
 public:
  void configure(const kestrel::Params& p, kestrel::Context& ctx) override {
    OmplConfig c;
    c.algorithm = kestrel::ompl_planning::parse_algorithm(p.get_string("planner"));
    c.d_min = p.get_double("d_min");
    c.v_max = p.get_double("v_max");
    c.a_max = p.get_double("a_max");
    c.check_resolution = p.get_double("check_resolution");
    c.bounds_margin = p.get_double("bounds_margin");
    c.simplify_fraction = p.get_double("simplify_fraction");
    c.corner_margin = p.get_double("corner_margin");
    c.goal_tolerance = p.get_double("goal_tolerance");
    c.goal_velocity_tolerance = p.get_double("goal_velocity_tolerance");
    c.propagation_step = p.get_double("propagation_step");
    c.time_limit = p.get_double("time_limit");
    iterations_per_s_ = p.get_double("iterations_per_second");
    cfg_time_limit_ = c.time_limit;
    c.seed = static_cast<uint32_t>(static_cast<uint64_t>(p.get_int("seed")) ^ ctx.seed());
    if (c.seed == 0) c.seed = 1;
    planner_ = std::make_unique<kestrel::ompl_planning::OmplPlanner>(c);
  }

  kestrel::PlanResult plan(const kestrel::PlanRequest& r) override {
    kestrel::PlanResult out;
    if (!planner_) {
      out.status = kestrel::PlanStatus::Error;
      out.reason = "ompl planner used before configure()";
      return out;
    }
    kestrel::ompl_planning::OmplRequest q;
    q.start_time = r.start_time;
    q.start_position = r.start.p;
    q.start_velocity = r.start.v;
    q.goal = r.goal;
    q.map = r.map.get();
    q.bounds = r.bounds;
    q.time_budget = r.time_budget;
    if (r.deterministic) {
      const double seconds = cfg_time_limit_ > 0.0 ? std::min(r.time_budget, cfg_time_limit_) : r.time_budget;
      q.iteration_budget = std::max<int64_t>(1, std::llround(seconds * iterations_per_s_));
    }
    std::lock_guard<std::mutex> lock(mu_);  // OMPL's seeding is global: one plan at a time
    const auto res = planner_->plan(q);
    switch (res.status) {
      case OmplStatus::Exact: out.status = kestrel::PlanStatus::ExactSolution; break;
      case OmplStatus::Approximate: out.status = kestrel::PlanStatus::ApproximateSolution; break;
      case OmplStatus::InvalidStart: out.status = kestrel::PlanStatus::InvalidStart; break;
      case OmplStatus::InvalidGoal: out.status = kestrel::PlanStatus::InvalidGoal; break;
      case OmplStatus::Timeout: out.status = kestrel::PlanStatus::Timeout; break;
    }
    out.reason = res.reason;
    if (kestrel::usable(out.status)) out.trajectory = res.trajectory;
    out.stats.plan_time_s = res.plan_time_s;
    out.stats.expansions = res.iterations;
    out.stats.cost = res.path_length;
    return out;
  }

 private:
  std::unique_ptr<kestrel::ompl_planning::OmplPlanner> planner_;
  std::mutex mu_;
  double iterations_per_s_ = 20000, cfg_time_limit_ = 0;
};

}  // namespace

KESTREL_PLUGIN(planning, ompl, "1.0.0", "OMPL baselines: RRTConnect/RRT*/InformedRRT*/BIT* flown through their corners, SST",
               OmplPlugin, ompl_schema)
