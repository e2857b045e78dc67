// Where a landing comes down (landing_spot.hpp): straight down over clear
// ground, beside a roof it would land on, never through a wall to get there.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "landing_spot.hpp"

using namespace kestrel;

namespace {

constexpr double kGround = 0.0;

/// A floor of 0.25 m voxels at z = -0.125 over [-8, 8]^2, and boxes of voxels on it.
ObstacleMapPtr floor_with(const std::vector<std::pair<Vec3, Vec3>>& boxes) {
  std::vector<Vec3f> c;
  for (float x = -8; x <= 8; x += 0.25f)
    for (float y = -8; y <= 8; y += 0.25f) c.emplace_back(x, y, -0.125f);
  for (const auto& [lo, hi] : boxes)
    for (double x = lo.x(); x <= hi.x(); x += 0.25)
      for (double y = lo.y(); y <= hi.y(); y += 0.25)
        for (double z = lo.z(); z <= hi.z(); z += 0.25) c.emplace_back(float(x), float(y), float(z));
  return make_kdtree_obstacle_map(c, 0.25, 0.0);
}

}  // namespace

TEST(LandingSpot, OverTheFloorItIsStraightDown) {
  const ObstacleMapPtr map = floor_with({});
  const std::optional<Vec3> s = find_landing_spot(*map, Vec3(1, 2, 3), kGround, LandingSpotConfig{});
  ASSERT_TRUE(s);
  EXPECT_EQ(*s, Vec3(1, 2, 3));
}

TEST(LandingSpot, OverAContainerItMovesBesideItAtItsAltitude) {
  // A container 2.5 m high over x, y in [-1.25, 1.25]; the vehicle 3.5 m up over its middle.
  const ObstacleMapPtr map = floor_with({{Vec3(-1.25, -1.25, 0.125), Vec3(1.25, 1.25, 2.375)}});
  LandingSpotConfig cfg;
  EXPECT_FALSE(column_clear(*map, Vec3(0, 0, 3.5), kGround, cfg.clearance));
  const std::optional<Vec3> s = find_landing_spot(*map, Vec3(0, 0, 3.5), kGround, cfg);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->z(), 3.5) << "the move is at the landing's altitude";
  EXPECT_TRUE(column_clear(*map, *s, kGround, cfg.clearance));
  // The nearest clear ring: the container's half width plus the clearance, up to a ring step.
  const double d = s->head<2>().norm();
  EXPECT_GT(d, 1.25 + cfg.clearance - 0.01);
  EXPECT_LT(d, 1.25 * std::sqrt(2.0) + cfg.clearance + cfg.step);
}

TEST(LandingSpot, NeverThroughAWallToAClearSpot) {
  // The vehicle over a table 1 m high inside a closed room 2.5 m high (no
  // way out at 2 m): the floor around the table is reachable, the outside not.
  const ObstacleMapPtr map = floor_with({{Vec3(-0.5, -0.5, 0.875), Vec3(0.5, 0.5, 0.875)},    // the table top
                                         {Vec3(-3, -3, 0.125), Vec3(-3, 3, 2.5)},            // walls
                                         {Vec3(3, -3, 0.125), Vec3(3, 3, 2.5)},
                                         {Vec3(-3, -3, 0.125), Vec3(3, -3, 2.5)},
                                         {Vec3(-3, 3, 0.125), Vec3(3, 3, 2.5)}});
  const std::optional<Vec3> s = find_landing_spot(*map, Vec3(0, 0, 2), kGround, LandingSpotConfig{});
  ASSERT_TRUE(s);
  EXPECT_LT(s->head<2>().cwiseAbs().maxCoeff(), 3.0) << "inside the room";
  EXPECT_GT(s->head<2>().norm(), 0.5) << "off the table";
}

TEST(LandingSpot, NoClearColumnWithinTheRadiusIsNone) {
  // Rubble everywhere within 8 m, 1 m high.
  const ObstacleMapPtr map = floor_with({{Vec3(-8, -8, 0.875), Vec3(8, 8, 0.875)}});
  EXPECT_FALSE(find_landing_spot(*map, Vec3(0, 0, 3), kGround, LandingSpotConfig{}));
  LandingSpotConfig straight_down;
  straight_down.search_radius = 0;
  EXPECT_FALSE(find_landing_spot(*map, Vec3(0, 0, 3), kGround, straight_down));
}

// One landing's phases (LandingApproach): over a container it relocates at
// its altitude, says why once, descends once over the spot and stays
// descending when pushed off it; forgotten, the next landing looks again.
TEST(LandingApproach, RelocatesThenDescendsAndNeverGoesBack) {
  const ObstacleMapPtr map = floor_with({{Vec3(-1.25, -1.25, 0.125), Vec3(1.25, 1.25, 2.375)}});
  LandingApproach a{LandingSpotConfig{}};
  EXPECT_FALSE(a.relocating());
  const Vec3 from(0, 0, 3.5);
  std::string note;
  const Vec3 spot = a.waypoint(*map, from, from, kGround, &note);
  EXPECT_TRUE(a.relocating());
  EXPECT_DOUBLE_EQ(spot.z(), 3.5) << "the move is at the landing's altitude";
  EXPECT_NE(note.find("an obstacle is mapped under (0.00, 0.00)"), std::string::npos) << note;
  // On the way: the same spot, no second note.
  note.clear();
  EXPECT_EQ(a.waypoint(*map, from, Vec3(0.5 * spot.x(), 0.5 * spot.y(), 3.5), kGround, &note), spot);
  EXPECT_TRUE(note.empty());
  EXPECT_TRUE(a.relocating());
  // Within 0.3 m of it: down to the ground there.
  const Vec3 over(spot.x() + 0.2, spot.y(), 3.4);
  EXPECT_EQ(a.waypoint(*map, from, over, kGround, &note), Vec3(spot.x(), spot.y(), kGround));
  EXPECT_FALSE(a.relocating());
  // A gust pushes it 2 m off: it descends on over the spot, it does not go back up.
  EXPECT_EQ(a.waypoint(*map, from, over + Vec3(2, 0, -1), kGround, &note), Vec3(spot.x(), spot.y(), kGround));
  EXPECT_FALSE(a.relocating());
  a.forget();
  EXPECT_FALSE(a.relocating());
  EXPECT_EQ(a.waypoint(*map, from, from, kGround, &note), spot);
  EXPECT_TRUE(a.relocating());
}

// A vehicle that cannot reach the clear spot (wind, a closed way) comes down
// where it is once relocate_timeout has passed, and says so; before that it
// keeps trying, and without a clock it never gives up.
TEST(LandingApproach, AMoveThatNeverArrivesGivesUpAndDescendsWhereItIs) {
  const ObstacleMapPtr map = floor_with({{Vec3(-1.25, -1.25, 0.125), Vec3(1.25, 1.25, 2.375)}});
  LandingSpotConfig cfg;
  cfg.relocate_timeout = 20.0;
  LandingApproach a{cfg};
  const Vec3 from(0, 0, 3.5), stuck(0.4, 0.1, 3.5);  // blown back, never within 0.3 m of the spot
  std::string note;
  const Vec3 spot = a.waypoint(*map, from, from, kGround, &note, 100.0);
  ASSERT_TRUE(a.relocating());
  note.clear();
  EXPECT_EQ(a.waypoint(*map, from, stuck, kGround, &note, 119.0), spot);
  EXPECT_TRUE(a.relocating());
  EXPECT_TRUE(note.empty());
  EXPECT_EQ(a.waypoint(*map, from, stuck, kGround, &note, 120.5), Vec3(stuck.x(), stuck.y(), kGround));
  EXPECT_FALSE(a.relocating());
  EXPECT_NE(note.find("after 20.00 s: coming down where the vehicle is (0.40, 0.10)"), std::string::npos) << note;
  // Blown on while descending: it stays on its way down where it gave up.
  EXPECT_EQ(a.waypoint(*map, from, stuck + Vec3(1, 0, -1), kGround, &note, 125.0), Vec3(stuck.x(), stuck.y(), kGround));

  LandingApproach no_clock{cfg};
  no_clock.waypoint(*map, from, from, kGround, &note);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(no_clock.waypoint(*map, from, stuck, kGround, &note), spot);
  EXPECT_TRUE(no_clock.relocating());
}

TEST(LandingApproach, OverClearGroundItDescendsAtOnceWithoutANote) {
  const ObstacleMapPtr map = floor_with({});
  LandingApproach a{LandingSpotConfig{}};
  std::string note;
  const Vec3 from(1, 2, 3);
  // Relocating to where it already is: the first step's check finds it over the spot.
  EXPECT_EQ(a.waypoint(*map, from, from, kGround, &note), Vec3(1, 2, kGround));
  EXPECT_FALSE(a.relocating());
  EXPECT_TRUE(note.empty());
}

TEST(LandingSpot, TheGroundBelowIsTheTopOfTheFirstVoxelUnderTheVehicle) {
  // The floor's voxels are centred at -0.125: their top is 0.
  const ObstacleMapPtr map = floor_with({{Vec3(2, 2, 0.125), Vec3(3, 3, 0.875)}});
  const std::optional<double> floor = mapped_ground_below(*map, Vec3(0, 0, 1.2), 3.0);
  ASSERT_TRUE(floor.has_value());
  EXPECT_NEAR(*floor, 0.0, 1e-6);
  // Over the container: its roof, 1 m up.
  const std::optional<double> roof = mapped_ground_below(*map, Vec3(2.5, 2.5, 2.0), 3.0);
  ASSERT_TRUE(roof.has_value());
  EXPECT_NEAR(*roof, 1.0, 1e-6);
  // Beside the container's wall, at the height of its middle: the floor,
  // not the wall (nothing beside the vehicle is ground).
  const std::optional<double> beside = mapped_ground_below(*map, Vec3(1.8, 2.5, 0.5), 3.0);
  ASSERT_TRUE(beside.has_value());
  EXPECT_NEAR(*beside, 0.0, 1e-6);
  // Nothing within the depth, or nothing mapped: none.
  EXPECT_FALSE(mapped_ground_below(*map, Vec3(0, 0, 5.0), 3.0).has_value());
  EXPECT_FALSE(mapped_ground_below(*make_empty_obstacle_map(0.25), Vec3(0, 0, 1.0), 3.0).has_value());
}

// Standing on the floor, the vehicle never maps the floor right under it
// (the LiDAR's blind cone, the map's self filter): the ground is then the
// floor around it, not a wall beside it, and nothing where little is mapped.
TEST(LandingSpot, TheGroundNearIsTheFloorAroundAnUnmappedColumn) {
  std::vector<Vec3f> c;
  for (float x = -8; x <= 8; x += 0.25f)
    for (float y = -8; y <= 8; y += 0.25f)
      if (std::hypot(x, y) > 0.7f) c.emplace_back(x, y, -0.125f);  // the self filter's hole
  // A wall 1.2 m to the side, up past the vehicle.
  for (float y = -8; y <= 8; y += 0.25f)
    for (float z = 0.125f; z <= 3.0f; z += 0.25f) c.emplace_back(1.25f, y, z);
  const ObstacleMapPtr map = make_kdtree_obstacle_map(c, 0.25, 0.0);
  const Vec3 standing(0, 0, 0.3);
  EXPECT_FALSE(mapped_ground_below(*map, standing, 3.0).has_value()) << "the hole under it is unmapped";
  const std::optional<double> g = mapped_ground_near(*map, standing, 3.0, 2.0);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(*g, 0.0, 1e-6) << "the floor around it, not the wall's voxels";
  // Within 2 m only its own hole and a few floor voxels: too little to say.
  std::vector<Vec3f> patch;
  for (float x = 1.5f; x <= 2.0f; x += 0.25f) patch.emplace_back(x, 0.0f, -0.125f);
  EXPECT_FALSE(mapped_ground_near(*make_kdtree_obstacle_map(patch, 0.25, 0.0), standing, 3.0, 2.0).has_value());
  // A mapped column of its own comes first: the container's roof, not the floor around.
  const ObstacleMapPtr container = floor_with({{Vec3(-0.5, -0.5, 0.125), Vec3(0.5, 0.5, 0.875)}});
  const std::optional<double> roof = mapped_ground_near(*container, Vec3(0, 0, 2.0), 3.0, 2.0);
  ASSERT_TRUE(roof.has_value());
  EXPECT_NEAR(*roof, 1.0, 1e-6);
}

// Standing on the floor the grazing beams carve its voxels out of the map:
// the floor the descent saw on its way down is held while the vehicle stays
// near where it saw it, and given up once it has drifted off.
TEST(LandingSpot, TheFloorSeenOnTheWayDownIsHeldWhileTheVehicleStaysNearIt) {
  LandingGround ground(2.0);
  EXPECT_FALSE(ground.update(std::nullopt, Eigen::Vector2d(0, 0)).has_value()) << "nothing seen yet";
  EXPECT_NEAR(*ground.update(0.68, Eigen::Vector2d(0, 0)), 0.68, 1e-12);
  const std::optional<double> standing = ground.update(std::nullopt, Eigen::Vector2d(0.3, 0.1));
  ASSERT_TRUE(standing.has_value()) << "carved out now, still the floor";
  EXPECT_NEAR(*standing, 0.68, 1e-12);
  EXPECT_NEAR(*ground.update(0.5, Eigen::Vector2d(0.3, 0.1)), 0.5, 1e-12) << "a newer sighting replaces it";
  EXPECT_FALSE(ground.update(std::nullopt, Eigen::Vector2d(2.5, 0.1)).has_value()) << "drifted 2.2 m off";
  ground.update(0.5, Eigen::Vector2d(0, 0));
  ground.reset();
  EXPECT_FALSE(ground.update(std::nullopt, Eigen::Vector2d(0, 0)).has_value()) << "a new descent starts afresh";
}
