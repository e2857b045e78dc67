// The paper's worlds from the simulator (configs/worlds/*.yaml), rasterised
// into 25 cm occupied voxel centres as a perfect mapping module would hold
// them: uniform and multiresolution lattices fly the mission legs, replanning
// at 1 Hz from the state 1 s ahead.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "kestrel/lattice/lattice_planner.hpp"
#include "kestrel/sim/world.hpp"
#include "support/checks.hpp"

using namespace kestrel;
using namespace kestrel::lattice;

namespace {

// Voxels whose centre lies within half a cell of the geometry; 1 m blocks far
// from everything are skipped (the distance is 1-Lipschitz).
ObstacleMapPtr rasterise(const sim::World& w, Box* bounds) {
  const double res = 0.25, block = 1.0;
  Box b = w.bounds();
  b.max.z() = std::min(b.max.z(), 12.0);
  *bounds = b;
  std::vector<Vec3f> pts;
  for (double bx = b.min.x(); bx < b.max.x(); bx += block)
    for (double by = b.min.y(); by < b.max.y(); by += block)
      for (double bz = b.min.z(); bz < b.max.z(); bz += block) {
        const Vec3 c(bx + block / 2, by + block / 2, bz + block / 2);
        if (w.distance(c, 0.0) > block * 0.8660254 + res) continue;
        for (double x = bx + res / 2; x < bx + block; x += res)
          for (double y = by + res / 2; y < by + block; y += res)
            for (double z = bz + res / 2; z < bz + block; z += res)
              if (w.distance(Vec3(x, y, z), 0.0) <= res / 2) pts.emplace_back(x, y, z);
      }
  return make_kdtree_obstacle_map(std::move(pts), res, 0.0);
}

struct Leg {
  const char* name;
  const char* world;
  Vec3 from, to;
  bool multires;
};

class PaperWorldLegs : public ::testing::TestWithParam<Leg> {};

}  // namespace

TEST_P(PaperWorldLegs, ReplanningReachesThePoseSafely) {
  const Leg& leg = GetParam();
  const auto world = sim::World::load(std::string(KESTREL_SOURCE_DIR) + "/configs/worlds/" + leg.world + ".yaml");
  Box bounds;
  const auto map = rasterise(*world, &bounds);
  ASSERT_GT(map->centres().size(), 1000u);
  LatticeConfig c;
  c.multiresolution = leg.multires;
  c.search = leg.multires ? SearchAlgorithm::LevelAStar : SearchAlgorithm::AStar;
  // The uniform lattice's A* floods the plateau the ground's obstacle cost leaves
  // (no heuristic knows it); a slight weight keeps it within the replanning budget.
  if (!leg.multires) c.heuristic_weight = 1.2;
  const LatticePlanner p(c);
  LatticeRequest r;
  r.map = map.get();
  r.bounds = bounds;
  r.start_position = leg.from;
  r.goal = leg.to;
  r.time_budget = 60.0;  // generous: the shared machine runs several builds; the figures line reports the time
  LatticeResult res = p.plan(r);
  ASSERT_EQ(res.status, LatticeStatus::Exact) << res.reason;
  Trajectory traj = res.trajectory;
  const double first_ms = 1e3 * res.plan_time_s;
  std::vector<double> replan_ms;
  r.time_budget = 2.0;
  for (double now = 0.0; now + 1.0 < traj.end_time() && now < 200.0; now += 1.0) {
    const KinematicState s = traj.sample(now + 1.0);
    r.start_time = now + 1.0;
    r.start_position = s.p;
    r.start_velocity = s.v;
    res = p.plan(r);
    replan_ms.push_back(1e3 * res.plan_time_s);
    ASSERT_TRUE(res.status == LatticeStatus::Exact || res.status == LatticeStatus::Approximate) << res.reason;
    traj = traj.spliced(res.trajectory);
  }
  std::sort(replan_ms.begin(), replan_ms.end());
  const double med = replan_ms.empty() ? 0.0 : replan_ms[replan_ms.size() / 2];
  const double mx = replan_ms.empty() ? 0.0 : replan_ms.back();
  RecordProperty("replan_median_ms", std::to_string(med));
  std::printf("[ figures  ] %s: first plan %.1f ms, replanning median %.2f ms, max %.1f ms (wall), flight %.1f s\n",
              leg.name, first_ms, med, mx, traj.duration());
  planning_test::Limits l;
  l.bounds = bounds;
  EXPECT_EQ(planning_test::check_trajectory(traj, l, *map, &leg.from), "");
  EXPECT_LT((traj.sample(traj.end_time()).p - leg.to).norm(), 1e-3);
}

// indoor_gate: take-off point outside the hall -> observation pose inside, through the 4 m gate,
// and back out (the obstacle-blind 1D heuristic alone leads A* into the hall's walls there).
// outdoor_passage: start -> target_2 in the middle of the passage between the buildings.
INSTANTIATE_TEST_SUITE_P(
    Sim, PaperWorldLegs,
    ::testing::Values(Leg{"IndoorGateUniform", "indoor_gate", Vec3(-8, 10, 2), Vec3(16, 10, 2.5), false},
                      Leg{"IndoorGateMultires", "indoor_gate", Vec3(-8, 10, 2), Vec3(16, 10, 2.5), true},
                      Leg{"IndoorGateOutUniform", "indoor_gate", Vec3(16, 10, 2.5), Vec3(-8, 10, 1.5), false},
                      Leg{"IndoorGateOutMultires", "indoor_gate", Vec3(16, 10, 2.5), Vec3(-8, 10, 1.5), true},
                      Leg{"OutdoorPassageUniform", "outdoor_passage", Vec3(-12, 2, 2), Vec3(15, 2, 3), false},
                      Leg{"OutdoorPassageMultires", "outdoor_passage", Vec3(-12, 2, 2), Vec3(15, 2, 3), true}),
    [](const auto& info) { return std::string(info.param.name); });
