// Where a goto goes when its goal cannot be planned to (goal_relaxation.hpp).
#include <gtest/gtest.h>

#include <vector>

#include "goal_relaxation.hpp"

using namespace kestrel;

namespace {

/// A floor of 0.25 m voxels at z = -0.125 over [-4, 4]^2 and a wall of them at x = 2.
ObstacleMapPtr floor_and_wall() {
  std::vector<Vec3f> c;
  for (float x = -4; x <= 4; x += 0.25f)
    for (float y = -4; y <= 4; y += 0.25f) c.emplace_back(x, y, -0.125f);
  for (float y = -4; y <= 4; y += 0.25f)
    for (float z = 0; z <= 3; z += 0.25f) c.emplace_back(2.0f, y, z);
  return make_kdtree_obstacle_map(c, 0.25, 0.0);
}

const Box kBounds{Vec3(-4, -4, 0.2), Vec3(4, 4, 3)};

}  // namespace

TEST(GoalRelaxation, AClearGoalPasses) {
  const ObstacleMapPtr map = floor_and_wall();
  EXPECT_TRUE(check_goal(*map, kBounds, Vec3(0, 0, 1.5), 1.0).ok);
}

TEST(GoalRelaxation, AGoalWithinTheClearanceIsNamedAndMovedToTheNearestClearPoint) {
  const ObstacleMapPtr map = floor_and_wall();
  // 0.6 m above the floor's voxel centres, under d_min = 1 m.
  const Vec3 goal(0, 0, 0.475);
  const GoalCheck c = check_goal(*map, kBounds, goal, 1.0);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.why.find("inside the planner's clearance of 1 m"), std::string::npos) << c.why;
  const std::optional<Vec3> to = relax_goal(*map, kBounds, goal, 1.0, 1.0, 0.125, 0.125);
  ASSERT_TRUE(to.has_value());
  // Straight up, to the first grid point that keeps d_min and the margin
  // (1.125 m from the floor's centres): 5 steps of 0.125 m.
  EXPECT_NEAR(to->x(), 0.0, 1e-9);
  EXPECT_NEAR(to->y(), 0.0, 1e-9);
  EXPECT_NEAR(to->z(), goal.z() + 0.625, 1e-9);
  EXPECT_GE(map->distance(*to), 1.0 + 0.125);
}

TEST(GoalRelaxation, BesideAWallTheGoalMovesAwayFromIt) {
  const ObstacleMapPtr map = floor_and_wall();
  const Vec3 goal(1.37, 1.0, 1.5);  // 0.63 m from the wall
  const std::optional<Vec3> to = relax_goal(*map, kBounds, goal, 1.0, 1.0, 0.0, 0.1);
  ASSERT_TRUE(to.has_value());
  // Four steps away from the wall: 1.03 m from its centres (three leave it 0.93 m off).
  EXPECT_NEAR(to->x(), 0.97, 1e-9);
  EXPECT_NEAR(to->y(), 1.0, 1e-9);
  EXPECT_NEAR((*to - goal).norm(), 0.4, 1e-9);
}

TEST(GoalRelaxation, NothingWithinTheRadiusIsNoMove) {
  const ObstacleMapPtr map = floor_and_wall();
  const Vec3 goal(1.9, 0, 1.5);  // in the wall: the clear side is 1 m away and more
  EXPECT_FALSE(relax_goal(*map, kBounds, goal, 1.0, 0.5, 0.0, 0.1).has_value());
  EXPECT_FALSE(relax_goal(*map, kBounds, goal, 1.0, 0.0, 0.0, 0.1).has_value());  // relax 0: never moved
}

TEST(GoalRelaxation, AGoalOutsideTheBoundsComesInside) {
  const ObstacleMapPtr map = make_empty_obstacle_map(0.25);
  const Vec3 goal(0, 0, 0.1);  // under the planning floor of 0.2 m
  EXPECT_FALSE(check_goal(*map, kBounds, goal, 1.0).ok);
  const std::optional<Vec3> to = relax_goal(*map, kBounds, goal, 1.0, 0.5, 0.0, 0.125);
  ASSERT_TRUE(to.has_value());
  EXPECT_TRUE(kBounds.contains(*to));
  EXPECT_NEAR(to->z(), 0.225, 1e-9);
}
