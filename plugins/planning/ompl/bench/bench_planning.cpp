// bench_planning: the ICRA 2021 protocol as far as it goes here. A seeded
// 128 m x 128 m x 10 m city, 1.5 m clearance, goals from the map centre at 2 m.
//  - FirstPlan/<planner>: one plan per task (budget 2 s), uniform lattice,
//    multiresolution lattice (Level-A*) and OMPL RRTConnect on the same tasks.
//  - Replan128/multires: receding horizon from the state 1 s ahead until the goal
//    is reached; mean over tasks of the maximum replanning time (the paper's figure).
//    At 1 m/s (the ICUAS flights) and at the protocol's 4 m/s (icra_protocol.yaml's flown planner).
//  - ReferenceGap: that 4 m/s loop's flown trajectories against the optimal
//    reference search on the same lattice (cost and duration ratios).
//  - ReplanWorld/<world>/<lattice>: the same loop in the doorway and passage worlds
//    at v_max = 1 m/s; median replanning time.
// Counters carry the correctness columns (success rate, expansions, durations).
// Tasks: KESTREL_BENCH_TASKS (default 10). Run with --benchmark_repetitions=N and quote medians.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <time.h>

#include "kestrel/lattice/lattice_planner.hpp"
#include "kestrel/ompl_planning/ompl_planner.hpp"
#include "support/checks.hpp"
#include "support/worlds.hpp"

using namespace kestrel;

namespace {

int tasks_count() {
  const char* e = std::getenv("KESTREL_BENCH_TASKS");
  return e ? std::max(1, std::atoi(e)) : 10;
}

const ObstacleMapPtr& city() {
  static const ObstacleMapPtr m = planning_test::city_world(2021, 60, 128.0);
  return m;
}

// Goals from the centre at 2 m height, clear of obstacles, 20-60 m away (seeded).
const std::vector<Vec3>& goals() {
  static const std::vector<Vec3> g = [] {
    std::vector<Vec3> out;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-60, 60);
    while (static_cast<int>(out.size()) < tasks_count()) {
      const Vec3 p(u(rng), u(rng), 2.0);
      if (p.head<2>().norm() < 20 || city()->distance(p) < 2.0) continue;
      out.push_back(p);
    }
    return out;
  }();
  return g;
}

lattice::LatticeConfig lattice_cfg(bool multires, double d_min, double d_max, double v_max = 1.0) {
  lattice::LatticeConfig c;
  c.multiresolution = multires;
  c.search = multires ? lattice::SearchAlgorithm::LevelAStar : lattice::SearchAlgorithm::AStar;
  c.d_min = d_min;
  c.d_max = d_max;
  c.v_max = v_max;
  return c;
}

// configs/compare/icra_protocol.yaml's flown planner: 4 m/s, w = 1.5, keeps the previous plan.
lattice::LatticeConfig icra_flown() {
  lattice::LatticeConfig c = lattice_cfg(true, 1.5, 3.0, 4.0);
  c.heuristic_weight = 1.5;
  return c;
}

// The flown planner with the three knobs that trade optimality for search
// time set from a benchmark's arguments: {10 w, 10 level_weight, level_cells}
// (ReferenceGapSweep, Replan128Sweep).
lattice::LatticeConfig icra_flown_with(const benchmark::State& st) {
  lattice::LatticeConfig c = icra_flown();
  c.heuristic_weight = 0.1 * static_cast<double>(st.range(0));
  c.level_weight = 0.1 * static_cast<double>(st.range(1));
  c.level_cells = static_cast<int>(st.range(2));
  return c;
}

// Thread CPU seconds: the machine is shared, so wall-clock plan times (plan_time_s) are inflated by load.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

struct Stats {
  std::vector<double> times, cpu, expansions, durations;
  int success = 0, total = 0, infeasible = 0;
  void report(benchmark::State& st) const {
    st.counters["success_rate"] = total ? static_cast<double>(success) / total : 0.0;
    st.counters["infeasible"] = infeasible;
    st.counters["time_median_ms"] = 1e3 * quantile(times, 0.5);
    st.counters["time_p95_ms"] = 1e3 * quantile(times, 0.95);
    st.counters["time_max_ms"] = 1e3 * quantile(times, 1.0);
    st.counters["cpu_median_ms"] = 1e3 * quantile(cpu, 0.5);
    st.counters["cpu_p95_ms"] = 1e3 * quantile(cpu, 0.95);
    st.counters["cpu_max_ms"] = 1e3 * quantile(cpu, 1.0);
    st.counters["expansions_median"] = quantile(expansions, 0.5);
    st.counters["duration_median_s"] = quantile(durations, 0.5);
  }
};

planning_test::Limits limits(double d_min, bool euclidean) {
  planning_test::Limits l;
  l.d_min = d_min;
  l.euclidean_v = euclidean;
  return l;
}

void BM_FirstPlanLattice(benchmark::State& st) {
  const bool multires = st.range(0) != 0;
  const lattice::LatticePlanner p(lattice_cfg(multires, 1.5, 3.0));
  Stats s;
  for (auto _ : st) {
    for (const Vec3& g : goals()) {
      lattice::LatticeRequest r;
      r.map = city().get();
      r.start_position = Vec3(0, 0, 2);
      r.goal = g;
      r.time_budget = 2.0;
      const double c0 = cpu_now();
      const auto res = p.plan(r);
      s.cpu.push_back(cpu_now() - c0);
      ++s.total;
      s.times.push_back(res.plan_time_s);
      s.expansions.push_back(static_cast<double>(res.expansions));
      if (res.status == lattice::LatticeStatus::Exact) {
        ++s.success;
        s.durations.push_back(res.trajectory.duration());
        if (!planning_test::check_trajectory(res.trajectory, limits(1.5, false), *city()).empty()) ++s.infeasible;
      }
    }
  }
  s.report(st);
}

void BM_FirstPlanOmpl(benchmark::State& st) {
  ompl_planning::OmplConfig c;
  c.d_min = 1.5;
  const ompl_planning::OmplPlanner p(c);
  Stats s;
  for (auto _ : st) {
    for (const Vec3& g : goals()) {
      ompl_planning::OmplRequest r;
      r.map = city().get();
      r.start_position = Vec3(0, 0, 2);
      r.goal = g;
      r.time_budget = 2.0;
      r.bounds = Box{Vec3(-64, -64, 0.5), Vec3(64, 64, 10)};
      const double c0 = cpu_now();
      const auto res = p.plan(r);
      s.cpu.push_back(cpu_now() - c0);
      ++s.total;
      s.times.push_back(res.plan_time_s);
      s.expansions.push_back(static_cast<double>(res.iterations));
      if (res.status == ompl_planning::OmplStatus::Exact) {
        ++s.success;
        s.durations.push_back(res.trajectory.duration());
        if (!planning_test::check_trajectory(res.trajectory, limits(1.5, true), *city()).empty()) ++s.infeasible;
      }
    }
  }
  s.report(st);
}

// The paper's loop: replan every second from the state 1 s ahead; returns the
// per-plan times; success when the spliced trajectory ends at the goal.
bool receding_horizon(const lattice::LatticePlanner& p, const ObstacleMap& map, const Vec3& start, const Vec3& goal,
                      double budget, Stats* s, double* max_time, double* max_cpu, double* duration,
                      Trajectory* flown = nullptr) {
  std::vector<double>* times = &s->times;
  lattice::LatticeRequest r;
  r.map = &map;
  r.start_position = start;
  r.goal = goal;
  r.time_budget = budget;
  double c0 = cpu_now();
  auto res = p.plan(r);
  s->cpu.push_back(cpu_now() - c0);
  s->expansions.push_back(static_cast<double>(res.expansions));
  times->push_back(res.plan_time_s);
  *max_time = res.plan_time_s;
  *max_cpu = s->cpu.back();
  if (res.trajectory.empty()) return false;
  Trajectory traj = res.trajectory;
  Trajectory previous = res.trajectory;  // handed to the next replan, as the plugin does
  for (double now = 0.0; now + 1.0 < traj.end_time() && now < 400.0; now += 1.0) {
    const KinematicState ks = traj.sample(now + 1.0);
    r.start_time = now + 1.0;
    r.start_position = ks.p;
    r.start_velocity = ks.v;
    r.previous = &previous;
    c0 = cpu_now();
    res = p.plan(r);
    s->cpu.push_back(cpu_now() - c0);
    s->expansions.push_back(static_cast<double>(res.expansions));
    times->push_back(res.plan_time_s);
    *max_time = std::max(*max_time, res.plan_time_s);
    *max_cpu = std::max(*max_cpu, s->cpu.back());
    if (!res.trajectory.empty()) {
      traj = traj.spliced(res.trajectory);
      previous = res.trajectory;
    }
  }
  *duration = traj.duration();
  if (flown != nullptr) *flown = traj;
  return (traj.sample(traj.end_time()).p - goal).norm() < 0.5;
}

void replan128(benchmark::State& st, const lattice::LatticeConfig& c) {
  const lattice::LatticePlanner p(c);
  Stats s;
  std::vector<double> max_times, max_cpu;
  for (auto _ : st) {
    for (const Vec3& g : goals()) {
      double mx = 0, mc = 0, dur = 0;
      ++s.total;
      if (receding_horizon(p, *city(), Vec3(0, 0, 2), g, 1.0, &s, &mx, &mc, &dur)) {
        ++s.success;
        s.durations.push_back(dur);
      }
      max_times.push_back(mx);
      max_cpu.push_back(mc);
    }
  }
  s.report(st);
  double mean = 0, mean_cpu = 0;
  for (double m : max_times) mean += m;
  for (double m : max_cpu) mean_cpu += m;
  st.counters["mean_max_replan_ms"] = 1e3 * mean / std::max<size_t>(1, max_times.size());
  st.counters["mean_max_replan_cpu_ms"] = 1e3 * mean_cpu / std::max<size_t>(1, max_cpu.size());
}

void BM_Replan128(benchmark::State& st) {
  const bool multires = st.range(0) != 0;
  const double v_max = static_cast<double>(st.range(1));
  replan128(st, v_max > 1.0 ? icra_flown() : lattice_cfg(multires, 1.5, 3.0, v_max));
}

void BM_Replan128Sweep(benchmark::State& st) { replan128(st, icra_flown_with(st)); }

// The flown planner's receding-horizon trajectories against the optimum on
// the same lattice (the reference search: uniform, plain A*, w = 1, no budget),
// in the planner's own cost terms and in duration: means of the ratios over
// the goals (the target: within 5 %). The reference takes tens of
// seconds per goal at 4 m/s.
// Goals 12-25 m from the centre: beyond, the reference at 4 m/s needs more
// than 10 GB of states and edges (its searched volume grows with the cube of
// the distance).
const std::vector<Vec3>& near_goals() {
  static const std::vector<Vec3> near = [] {
    std::vector<Vec3> out;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-25, 25);
    while (static_cast<int>(out.size()) < tasks_count()) {
      const Vec3 p(u(rng), u(rng), 2.0);
      if (p.head<2>().norm() < 12 || p.head<2>().norm() > 25 || city()->distance(p) < 2.0) continue;
      out.push_back(p);
    }
    return out;
  }();
  return near;
}

// The reference's optimum per near goal, and its CPU seconds, searched once
// per process: the sweep's configurations share the lattice, so they share it.
struct ReferencePlan {
  lattice::LatticeResult result;
  double cpu_s = 0;
};
const std::vector<ReferencePlan>& reference_plans() {
  static const std::vector<ReferencePlan> plans = [] {
    const lattice::LatticePlanner reference(icra_flown().reference_search());
    std::vector<ReferencePlan> out;
    for (const Vec3& g : near_goals()) {
      lattice::LatticeRequest r;
      r.map = city().get();
      r.start_position = Vec3(0, 0, 2);
      r.goal = g;
      const double c0 = cpu_now();
      ReferencePlan rp;
      rp.result = reference.plan(r);
      rp.cpu_s = cpu_now() - c0;
      out.push_back(std::move(rp));
    }
    return out;
  }();
  return plans;
}

void reference_gap(benchmark::State& st, const lattice::LatticeConfig& c) {
  const lattice::LatticePlanner flown(c);
  Stats s;
  std::vector<double> cost_ratio, duration_ratio;
  for (auto _ : st) {
    for (size_t i = 0; i < near_goals().size(); ++i) {
      const Vec3& g = near_goals()[i];
      const lattice::LatticeResult& opt = reference_plans()[i].result;
      s.cpu.push_back(reference_plans()[i].cpu_s);
      ++s.total;
      if (opt.status != lattice::LatticeStatus::Exact) continue;  // the reference hit max_nodes
      double mx = 0, mc = 0, dur = 0;
      Trajectory t;
      Stats flown_stats;
      if (!receding_horizon(flown, *city(), Vec3(0, 0, 2), g, 1.0, &flown_stats, &mx, &mc, &dur, &t)) continue;
      ++s.success;
      cost_ratio.push_back(flown.cost_of(t, *city(), Box{}) / opt.cost);
      duration_ratio.push_back(dur / opt.trajectory.duration());
    }
  }
  s.report(st);
  auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x / static_cast<double>(std::max<size_t>(1, v.size()));
    return m;
  };
  st.counters["reference_cpu_median_s"] = quantile(s.cpu, 0.5);
  st.counters["cost_ratio_mean"] = mean(cost_ratio);
  st.counters["cost_ratio_max"] = quantile(cost_ratio, 1.0);
  st.counters["duration_ratio_mean"] = mean(duration_ratio);
  st.counters["duration_ratio_max"] = quantile(duration_ratio, 1.0);
}

void BM_ReferenceGap(benchmark::State& st) { reference_gap(st, icra_flown()); }

void BM_ReferenceGapSweep(benchmark::State& st) { reference_gap(st, icra_flown_with(st)); }

void BM_ReplanWorld(benchmark::State& st) {
  const int world = static_cast<int>(st.range(0));
  const bool multires = st.range(1) != 0;
  const auto map = world == 0 ? planning_test::doorway_world() : planning_test::passage_world();
  const Vec3 start = world == 0 ? Vec3(-6, -4, 1.5) : Vec3(-12, 3, 2);
  const Vec3 goal = world == 0 ? Vec3(6, 4, 1.5) : Vec3(12, -1, 2);
  const lattice::LatticePlanner p(lattice_cfg(multires, 1.0, 2.0));
  Stats s;
  for (auto _ : st) {
    double mx = 0, mc = 0, dur = 0;
    ++s.total;
    if (receding_horizon(p, *map, start, goal, 1.0, &s, &mx, &mc, &dur)) {
      ++s.success;
      s.durations.push_back(dur);
    }
  }
  s.report(st);
}

}  // namespace

BENCHMARK(BM_FirstPlanLattice)->ArgName("multires")->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FirstPlanOmpl)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Replan128)->ArgNames({"multires", "v_max"})->Args({1, 1})->Args({1, 4})->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReferenceGap)->Iterations(1)->Unit(benchmark::kMillisecond);
// What the search's three optimality knobs trade: {10 w, 10 level_weight,
// level_cells}, the flown setting first. Filter with --benchmark_filter=Sweep.
#define KESTREL_OPTIMALITY_SWEEP(b)                                                                                \
  BENCHMARK(b)->ArgNames({"w10", "lw10", "cells"})->Args({15, 15, 16})->Args({10, 15, 16})->Args({12, 15, 16})     \
      ->Args({15, 10, 16})->Args({10, 10, 16})->Args({15, 15, 24})->Args({10, 10, 24})->Args({10, 10, 20})        \
      ->Args({12, 12, 24})->Args({10, 15, 24})->Args({10, 10, 32})->Args({12, 15, 24})->Args({13, 13, 24})        \
      ->Args({12, 12, 20})->Args({12, 12, 28})->Iterations(1)                                                      \
      ->Unit(benchmark::kMillisecond)
KESTREL_OPTIMALITY_SWEEP(BM_ReferenceGapSweep);
KESTREL_OPTIMALITY_SWEEP(BM_Replan128Sweep);
BENCHMARK(BM_ReplanWorld)->ArgNames({"world", "multires"})->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})
    ->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
