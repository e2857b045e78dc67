// The OMPL baselines' core: time parameterisation, geometric and kinodynamic planning.
#include <gtest/gtest.h>

#include <limits>

#include "kestrel/ompl_planning/ompl_planner.hpp"
#include "support/checks.hpp"
#include "support/worlds.hpp"

using namespace kestrel;
using namespace kestrel::ompl_planning;

namespace {
planning_test::Limits limits(const OmplConfig& c, bool kino) {
  planning_test::Limits l;
  l.v_max = c.v_max;
  l.euclidean_v = !kino;  // geometric legs bound the speed; the double integrator bounds each axis
  l.u_max = c.a_max;
  l.d_min = c.d_min;
  return l;
}
OmplRequest request(const ObstacleMap& m, const Vec3& s, const Vec3& g, double budget) {
  OmplRequest r;
  r.map = &m;
  r.start_position = s;
  r.goal = g;
  r.time_budget = budget;
  r.start_time = 2.0;
  return r;
}
}  // namespace

TEST(TimeParameterisation, StopsAtCornersWithinLimits) {
  const std::vector<Vec3> wp{Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 0.2, 0), Vec3(1, 4, 2)};
  const Trajectory t = time_parameterise(wp, 1.0, 2.0, 5.0);
  const auto map = make_empty_obstacle_map();
  planning_test::Limits l;
  l.euclidean_v = true;
  l.d_min = 0.0;
  EXPECT_EQ(planning_test::check_trajectory(t, l, *map, &wp.front()), "");
  EXPECT_LT((t.sample(t.end_time()).p - wp.back()).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(t.start_time(), 5.0);
  // 3 m leg at 1 m/s with 0.5 s ramps: 3.5 s.
  double leg = 0;
  for (int i = 0; i < 3; ++i) leg += t.segments()[static_cast<size_t>(i)].duration;
  EXPECT_NEAR(leg, 3.5, 1e-9);
}

TEST(OmplConfig, RejectsBadValues) {
  OmplConfig c;
  c.check_resolution = 0.5;  // coarser than the 25 cm voxels
  EXPECT_THROW(OmplPlanner{c}, std::invalid_argument);
  EXPECT_THROW(parse_algorithm("prm"), std::invalid_argument);
  EXPECT_EQ(parse_algorithm("bitstar"), OmplAlgorithm::BITstar);
  EXPECT_THROW(parse_algorithm("kpiece1"), std::invalid_argument);  // tried, dropped (ompl_planner.hpp)
}

class Geometric : public ::testing::TestWithParam<const char*> {};

TEST_P(Geometric, DoorwayWorldExactAndFeasible) {
  OmplConfig c;
  c.algorithm = parse_algorithm(GetParam());
  const OmplPlanner p(c);
  const auto map = planning_test::doorway_world();
  const Vec3 s(-6, -4, 1.5), g(6, 4, 1.5);
  const OmplResult r = p.plan(request(*map, s, g, 1.0));
  ASSERT_EQ(r.status, OmplStatus::Exact) << r.reason;
  EXPECT_EQ(planning_test::check_trajectory(r.trajectory, limits(c, false), *map, &s), "");
  EXPECT_LT((r.trajectory.sample(r.trajectory.end_time()).p - g).norm(), 1e-6);
  EXPECT_GE(r.path_length, (g - s).norm() - 1e-6);
}

TEST_P(Geometric, MovingStartFliesOn) {
  OmplConfig c;
  c.algorithm = parse_algorithm(GetParam());
  const OmplPlanner p(c);
  const auto map = planning_test::passage_world();
  OmplRequest r = request(*map, Vec3(-12, 3, 2), Vec3(12, -1, 2), 1.0);
  r.start_velocity = Vec3(0.8, -0.3, 0);
  const OmplResult res = p.plan(r);
  ASSERT_EQ(res.status, OmplStatus::Exact) << res.reason;
  EXPECT_EQ(planning_test::check_trajectory(res.trajectory, limits(c, false), *map, &r.start_position, &r.start_velocity), "");
}

INSTANTIATE_TEST_SUITE_P(Ompl, Geometric, ::testing::Values("rrtconnect", "rrtstar", "informed_rrtstar", "bitstar"));

class Kinodynamic : public ::testing::TestWithParam<const char*> {};

TEST_P(Kinodynamic, ReachesTheGoalOnTheDoubleIntegrator) {
  OmplConfig c;
  c.algorithm = parse_algorithm(GetParam());
  const OmplPlanner p(c);
  planning_test::VoxelWorld w;
  w.add_box(Vec3(2, -1, -3), Vec3(3, 1, 6));
  const auto map = w.map();
  const Vec3 s(0, 0, 1), g(6, 0, 1);
  OmplRequest r = request(*map, s, g, 10.0);
  r.bounds = Box{Vec3(-3, -6, -1), Vec3(9, 6, 3)};
  const OmplResult res = p.plan(r);
  ASSERT_EQ(res.status, OmplStatus::Exact) << res.reason;
  planning_test::Limits l = limits(c, true);
  l.bounds = r.bounds;
  EXPECT_EQ(planning_test::check_trajectory(res.trajectory, l, *map, &s), "");
  // Exact: braked in the goal region and hopped onto the goal.
  EXPECT_LT((res.trajectory.sample(res.trajectory.end_time()).p - g).norm(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Ompl, Kinodynamic, ::testing::Values("sst"));

namespace {
// SST inside `bounds` by a fixed iteration budget (the plugin's 20000 per
// second of a 4 s budget): the machine's load does not change the answer.
OmplResult sst(OmplConfig c, const ObstacleMap& m, const Vec3& s, const Vec3& g, const Box& bounds,
               const Vec3& v0 = Vec3::Zero()) {
  c.algorithm = OmplAlgorithm::SST;
  OmplRequest r = request(m, s, g, 4.0);
  r.bounds = bounds;
  r.start_velocity = v0;
  r.iteration_budget = 80000;
  return OmplPlanner(c).plan(r);
}
}  // namespace

// The goal region is position AND speed: a solution's last state is slow and near the goal.
TEST(Kinodynamic, GoalRegionBoundsPositionAndSpeed) {
  const OmplConfig c;
  const auto map = make_empty_obstacle_map();
  const Vec3 s(0, 0, 1), g(4, 1, 1), v0(0.5, -0.5, 0);
  const Box bounds{Vec3(-3, -3, -1), Vec3(7, 4, 3)};
  const OmplResult res = sst(c, *map, s, g, bounds, v0);
  ASSERT_EQ(res.status, OmplStatus::Exact) << res.reason;
  // The first rest is where the hop onto the goal begins: braked from the goal
  // region, so within goal_tolerance plus the braking distance from a speed of
  // goal_velocity_tolerance (v^2 / 2 a_max = 6.25 cm). The former goal test
  // (|p - g| + |v| <= 1) let it come to rest up to 1 m away.
  const auto& segs = res.trajectory.segments();
  size_t first_rest = 1;
  while (first_rest < segs.size() && segs[first_rest].v0.norm() > 1e-9) ++first_rest;
  ASSERT_LT(first_rest, segs.size());
  EXPECT_LE((segs[first_rest].p0 - g).norm(), c.goal_tolerance + 0.0626);
  planning_test::Limits l = limits(c, true);
  l.bounds = bounds;
  l.d_min = 0.0;
  EXPECT_EQ(planning_test::check_trajectory(res.trajectory, l, *map, &s, &v0), "");
}

// The goal sits in a small closed box: the goal region reaches out through its
// walls, so the planner ends outside, and the hop onto the goal is blocked:
// Approximate, never Exact, stopped clear of the walls.
TEST(Kinodynamic, BlockedHopOntoTheGoalIsApproximate) {
  OmplConfig c;
  c.d_min = 0.3;
  c.goal_tolerance = 1.2;
  planning_test::VoxelWorld w;
  const Vec3 g(4.125, 0.125, 1.125);  // a voxel centre: 0.5 m from the walls' centres
  w.add_box(g - Vec3(0.5, 0.5, 0.5), g + Vec3(0.5, 0.5, 0.5));
  const auto map = w.map();
  const Vec3 s(0, 0, 1);
  const Box bounds{Vec3(-2, -3, -1), Vec3(8, 3, 3)};
  const OmplResult res = sst(c, *map, s, g, bounds);
  ASSERT_EQ(res.status, OmplStatus::Approximate) << res.reason;
  EXPECT_NE(res.reason.find("hop"), std::string::npos) << res.reason;
  ASSERT_FALSE(res.trajectory.empty());
  planning_test::Limits l = limits(c, true);
  l.bounds = bounds;
  EXPECT_EQ(planning_test::check_trajectory(res.trajectory, l, *map, &s), "");
  const double short_by = (res.trajectory.sample(res.trajectory.end_time()).p - g).norm();
  EXPECT_GT(short_by, 0.5);
  EXPECT_LE(short_by, c.goal_tolerance + 0.1);
}

TEST(Kinodynamic, StartFasterThanVmaxIsAnInvalidStart) {
  const auto map = make_empty_obstacle_map();
  const OmplResult res = sst(OmplConfig{}, *map, Vec3(0, 0, 1), Vec3(4, 0, 1), Box{Vec3(-3, -3, -1), Vec3(7, 3, 3)},
                             Vec3(1.5, 0, 0));
  EXPECT_EQ(res.status, OmplStatus::InvalidStart);
  EXPECT_NE(res.reason.find("v_max"), std::string::npos) << res.reason;
  EXPECT_TRUE(res.trajectory.empty());
}

TEST(Ompl, GoalInsideAnObstacleIsInvalid) {
  const OmplPlanner p(OmplConfig{});
  const auto map = planning_test::doorway_world();
  const OmplResult r = p.plan(request(*map, Vec3(-6, 0, 1.5), Vec3(0, 5, 1.5), 0.5));
  EXPECT_EQ(r.status, OmplStatus::InvalidGoal);
  EXPECT_NE(r.reason.find("d_min"), std::string::npos);
}

TEST(Ompl, UnreachableGoalTimesOut) {
  const Vec3 goal(6, 0, 3);
  const auto map = planning_test::sealed_goal_world(goal);
  const OmplPlanner p(OmplConfig{});
  const OmplResult r = p.plan(request(*map, Vec3(-4, 0, 3), goal, 0.3));
  EXPECT_EQ(r.status, OmplStatus::Timeout);
  EXPECT_TRUE(r.trajectory.empty());
  EXPECT_LT(r.plan_time_s, 5.0);
}
