// One suite over every planning plugin (uniform lattice, multiresolution
// lattice, OMPL), loaded from their shared libraries through the framework's
// loader, after ompl's tests/geometric/2d/2denvs.cpp: same worlds, same
// invariants, including a must-terminate case.
#include <gtest/gtest.h>

#include <functional>

#include "kestrel/testing/load_plugin.hpp"
#include "kestrel/testing/recording_context.hpp"
#include "kestrel/slots/planning.hpp"
#include "support/checks.hpp"
#include "support/worlds.hpp"

using namespace kestrel;

namespace {

// The shared test context (kestrel/testing/recording_context.hpp).
using TestContext = kestrel::testing::RecordingContext;

struct PlannerCase {
  const char* label;
  const char* plugin;  ///< the planning plugin's name
  std::vector<std::pair<std::string, ParamValue>> params;
};

// Loads the plugin and builds a configured planner. The loader throws if the
// library is missing or fails its checks (ABI version, slot, a Planner).
std::shared_ptr<Planner> make_planner(const PlannerCase& c) {
  const auto [planner, info] = kestrel::testing::load_plugin<Planner>("planning", c.plugin);
  Params p = Params::defaults(*info.schema);
  for (const auto& [k, v] : c.params) p.set(k, v);
  static TestContext ctx(42);
  planner->configure(p, ctx);
  return planner;
}

const std::vector<PlannerCase>& cases() {
  static const std::vector<PlannerCase> c{
      {"LatticeUniform", "lattice", {{"lattice", std::string("uniform")}}},
      {"LatticeMultires", "lattice", {{"lattice", std::string("multiresolution")}}},
      {"OmplRRTConnect", "ompl", {{"planner", std::string("rrtconnect")}}},
  };
  return c;
}

class EveryPlanner : public ::testing::TestWithParam<size_t> {
 protected:
  void SetUp() override { planner_ = make_planner(cases()[GetParam()]); }
  PlanRequest request(ObstacleMapPtr map, const Vec3& s, const Vec3& g, double budget) const {
    PlanRequest r;
    r.map = std::move(map);
    r.start.p = s;
    r.goal = g;
    r.time_budget = budget;
    r.start_time = 1.0;
    return r;
  }
  planning_test::Limits limits() const {
    planning_test::Limits l;  // the shared defaults: d_min 1 m, v_max 1 m/s, a_max 2 m/s^2 per axis
    return l;
  }
  std::shared_ptr<Planner> planner_;
};

}  // namespace

TEST_P(EveryPlanner, DoorwayWorld) {
  const PlanRequest r = request(planning_test::doorway_world(), Vec3(-6, -4, 1.5), Vec3(6, 4, 1.5), 5.0);
  const PlanResult res = planner_->plan(r);
  ASSERT_EQ(res.status, PlanStatus::ExactSolution) << res.reason;
  EXPECT_DOUBLE_EQ(res.trajectory.start_time(), 1.0);
  EXPECT_EQ(planning_test::check_trajectory(res.trajectory, limits(), *r.map, &r.start.p), "");
  EXPECT_GT(res.stats.plan_time_s, 0.0);
  EXPECT_GT(res.stats.expansions, 0);
}

TEST_P(EveryPlanner, PassageWorld) {
  const PlanRequest r = request(planning_test::passage_world(), Vec3(-12, 3, 2), Vec3(12, -1, 2), 5.0);
  const PlanResult res = planner_->plan(r);
  ASSERT_EQ(res.status, PlanStatus::ExactSolution) << res.reason;
  EXPECT_EQ(planning_test::check_trajectory(res.trajectory, limits(), *r.map, &r.start.p), "");
  EXPECT_LT((res.trajectory.sample(res.trajectory.end_time()).p - r.goal).norm(), 0.6);
}

TEST_P(EveryPlanner, UnreachableGoalMustTerminate) {
  const Vec3 goal(6, 0, 3);
  const PlanRequest r = request(planning_test::sealed_goal_world(goal), Vec3(-4, 0, 3), goal, 0.3);
  const PlanResult res = planner_->plan(r);
  EXPECT_NE(res.status, PlanStatus::ExactSolution);
  EXPECT_LT(res.stats.plan_time_s, 5.0);
  if (usable(res.status)) {
    EXPECT_EQ(planning_test::check_trajectory(res.trajectory, limits(), *r.map, &r.start.p), "");
  } else {
    EXPECT_TRUE(res.trajectory.empty());
  }
}

TEST_P(EveryPlanner, GoalInsideAnObstacleIsInvalidGoal) {
  const PlanRequest r = request(planning_test::doorway_world(), Vec3(-6, 0, 1.5), Vec3(0, 5, 1.5), 1.0);
  const PlanResult res = planner_->plan(r);
  EXPECT_EQ(res.status, PlanStatus::InvalidGoal);
  EXPECT_FALSE(res.reason.empty());
}

TEST_P(EveryPlanner, NonFiniteStartIsInvalidStart) {
  PlanRequest r = request(make_empty_obstacle_map(), Vec3(0, 0, 1), Vec3(2, 0, 1), 1.0);
  r.start.p.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(planner_->plan(r).status, PlanStatus::InvalidStart);
}

INSTANTIATE_TEST_SUITE_P(Planning, EveryPlanner, ::testing::Range<size_t>(0, 3),
                         [](const auto& info) { return std::string(cases()[info.param].label); });
