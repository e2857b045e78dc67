// Test planner `careless`: breaks the planning slot's contract on purpose, so
// that tests/plugins/check_careless_conformance.cmake can show the
// conformance suite failing on exactly the points it breaks, each failure
// naming its point. It flies straight at the goal, bang-bang:
// - its version "1.0" is not semantic            -> plugin.descriptor.valid
// - its report holds a NaN                       -> plugin.report.json
// - it ignores the map                           -> goal_in_obstacle, keeps_d_min
// - it ignores the bounds                        -> goal_outside_bounds
// - it throws on NaN instead of a status         -> nan_request
// - it burns twice its budget of CPU             -> time_budget.within_1_5x
// - each plan is a little slower than the last   -> fixed_charge.deterministic
// Everything else it does right, and those points must hold.
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>

#include "kestrel/slots/planning.hpp"

namespace {

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

class Careless final : public kestrel::Planner {
 public:
  void configure(const kestrel::Params& p, kestrel::Context&) override { a_ = p.get_double("a_max"); }
  kestrel::Json report() const override {
    return {{"plans", plans_}, {"median_time_s", std::numeric_limits<double>::quiet_NaN()}};
  }
  kestrel::PlanResult plan(const kestrel::PlanRequest& rq) override {
    if (!rq.start.p.allFinite() || !rq.start.v.allFinite() || !rq.goal.allFinite())
      throw std::invalid_argument("careless: NaN in the request");
    if (!rq.deterministic) {  // spins on past its budget
      const double until = cpu_now() + 2.0 * rq.time_budget;
      volatile double sink = 0;
      while (cpu_now() < until) sink = sink + 1.0;
    }
    ++plans_;
    const double slower = 1.0 + 1e-6 * static_cast<double>(plans_);
    kestrel::PlanResult r;
    r.trajectory = kestrel::Trajectory(rq.start_time);
    kestrel::Vec3 p = rq.start.p;
    const kestrel::Vec3 v = rq.start.v;
    if (v.norm() > 1e-9) {  // brake to rest first
      const double T = v.norm() / a_;
      r.trajectory.append({T, p, v, -v / T});
      p = r.trajectory.segments().back().end().p;
    }
    const kestrel::Vec3 d = rq.goal - p;
    const double L = d.norm();
    if (L > 1e-9) {  // half the way accelerating, half braking
      const double th = std::sqrt(L / a_) * slower;
      const kestrel::Vec3 u = d / (th * th);
      r.trajectory.append({th, p, kestrel::Vec3::Zero(), u});
      r.trajectory.append({th, p + 0.5 * d, u * th, -u});
    } else {
      r.trajectory.append({0.1, p, kestrel::Vec3::Zero(), kestrel::Vec3::Zero()});
    }
    r.status = kestrel::PlanStatus::ExactSolution;
    r.stats.expansions = 1;
    return r;
  }

 private:
  double a_ = 1.0;
  long plans_ = 0;
};

kestrel::ParamSchema schema() {
  return kestrel::ParamSchema().add_double("a_max", 1.0, "m/s^2", 0.1, 10, "acceleration");
}

}  // namespace

KESTREL_PLUGIN(planning, careless, "1.0", "Test planner that breaks the planning contract (conformance tests only)",
               Careless, schema)
