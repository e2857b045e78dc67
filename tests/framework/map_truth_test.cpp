// The obstacle map's phantom count (map_truth.hpp): voxels more than two
// edges from every true surface are phantoms, those near the vehicle counted
// apart; a truth without geometry (a recording's) counts none.
#include <gtest/gtest.h>

#include <cmath>

#include "map_truth.hpp"

using namespace kestrel;

namespace {

/// The truth of a world with one surface: the plane x = 0.
class PlaneTruth : public GroundTruthSource {
 public:
  TruthState truth() const override { return {}; }
  TruthState truth_at(double) const override { return {}; }
  double clearance() const override { return 1.0; }
  int collisions() const override { return 0; }
  double distance_to_geometry(const Vec3& p, double within) const override { return std::min(std::abs(p.x()), within); }
};

class NoGeometry : public PlaneTruth {
 public:
  double distance_to_geometry(const Vec3&, double) const override { return std::nan(""); }
};

}  // namespace

TEST(MapTruth, VoxelsFarFromEverySurfaceArePhantomsNearOnesCountedApart) {
  // 0.25 m voxels: 10 on the plane, 4 hanging 3 m in front of it (smoke),
  // and one 0.4 m off the plane (within two edges: the odometry's error).
  std::vector<Vec3f> c;
  for (int k = 0; k < 10; ++k) c.emplace_back(0.1f, float(k) * 0.25f, 1.f);
  for (int k = 0; k < 4; ++k) c.emplace_back(3.f, float(k) * 0.25f, 1.f);
  c.emplace_back(0.4f, 0.f, 2.f);
  const ObstacleMapPtr map = make_kdtree_obstacle_map(c, 0.25, 1.0);
  // The vehicle at x = 10 has none of them within 5 m, at x = 4 all.
  MapTruthSample far = check_map_truth(*map, PlaneTruth(), Iso3::Identity(), Vec3(10, 0, 1));
  EXPECT_EQ(far.checked, c.size());
  EXPECT_EQ(far.phantoms, 4u);
  EXPECT_EQ(far.near_checked, 0u);
  MapTruthSample near = check_map_truth(*map, PlaneTruth(), Iso3::Identity(), Vec3(4, 0, 1));
  EXPECT_EQ(near.near_checked, 15u) << "every voxel is within 5 m of x = 4";
  EXPECT_EQ(near.near_phantoms, 4u);
}

TEST(MapTruth, AMapDriftedWithTheOdometryIsJudgedWhereTheOdometryPutsIt) {
  // The map's plane at x = 1.1: the odometry believes it is 1 m further on
  // than it is, so T_world_map moves the map by -1 m in x.
  std::vector<Vec3f> c;
  for (int k = 0; k < 10; ++k) c.emplace_back(1.1f, float(k) * 0.25f, 1.f);
  const ObstacleMapPtr map = make_kdtree_obstacle_map(c, 0.25, 1.0);
  EXPECT_EQ(check_map_truth(*map, PlaneTruth(), Iso3::Identity(), Vec3(3, 0, 1)).phantoms, 10u);
  const Iso3 drift(Eigen::Translation3d(-1, 0, 0));
  const MapTruthSample s = check_map_truth(*map, PlaneTruth(), drift, Vec3(3, 0, 1));
  EXPECT_EQ(s.phantoms, 0u);
  EXPECT_EQ(s.near_checked, 10u) << "near the vehicle in the map's frame";
}

TEST(MapTruth, ATruthWithoutGeometryCountsNoPhantoms) {
  const ObstacleMapPtr map = make_kdtree_obstacle_map({Vec3f(3, 0, 1)}, 0.25, 1.0);
  const MapTruthSample s = check_map_truth(*map, NoGeometry(), Iso3::Identity(), Vec3::Zero());
  EXPECT_EQ(s.checked, 1u);
  EXPECT_EQ(s.phantoms, 0u);
}

TEST(MapTruth, ABigMapIsThinnedToTheCapNearTheVehicleToo) {
  std::vector<Vec3f> c;
  for (int k = 0; k < 10000; ++k) c.emplace_back(3.f, float(k % 100) * 0.1f, float(k / 100) * 0.1f);
  const ObstacleMapPtr map = make_kdtree_obstacle_map(c, 0.25, 1.0);
  const MapTruthSample s = check_map_truth(*map, PlaneTruth(), Iso3::Identity(), Vec3(3, 0, 0), 500);
  EXPECT_EQ(s.checked, 500u);
  EXPECT_EQ(s.phantoms, 500u);
  EXPECT_LE(s.near_checked, 1000u);
  EXPECT_GE(s.near_checked, 500u);
}

TEST(MapTruth, TheFlightsFiguresAreShares) {
  MapTruthMetric m;
  EXPECT_TRUE(m.summary().is_null()) << "no check: no figure";
  EXPECT_TRUE(m.due(0.0));
  EXPECT_FALSE(m.due(1.0));
  EXPECT_TRUE(m.due(2.0));
  m.add({100, 10, 20, 5});
  m.add({100, 30, 0, 0});
  const Json j = m.summary();
  EXPECT_DOUBLE_EQ(j["share_max"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j["near_share_max"].get<double>(), 0.25);
  EXPECT_EQ(j["near_phantoms_max"].get<size_t>(), 5u);
  EXPECT_EQ(j["checks"].get<size_t>(), 2u);
}
