// The mapping plugins on the paper's worlds (configs/worlds/*.yaml) scanned by
// the simulator's OS-0-128 model: voxel_window and OctoMap agree, and the
// person who leaves the doorway (paper 4-D) leaves no stale obstacle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "kestrel/mapping/octomap_mapper.hpp"
#include "kestrel/mapping/voxel_window.hpp"
#include "kestrel/sim/sim.hpp"

namespace {

using namespace kestrel;
using namespace kestrel::mapping;

std::string world_path(const std::string& name) { return std::string(KESTREL_SOURCE_DIR) + "/configs/worlds/" + name + ".yaml"; }

// One sweep from a hovering LiDAR (no motion distortion), in the map frame.
RegisteredScan hover_scan(const sim::World& world, const sim::LidarModel& lidar, const Iso3& lidar_pose, double t,
                          sim::Rng& rng) {
  const Scan s = lidar.sweep(world, [&](double) { return lidar_pose; }, t, rng);
  RegisteredScan r;
  r.t = s.end_time();
  r.origin = lidar_pose.translation();
  r.points.reserve(s.points.size());
  const Eigen::Isometry3f T = lidar_pose.cast<float>();
  for (const LidarPoint& p : s.points) r.points.push_back(T * Vec3f(p.x, p.y, p.z));
  return r;
}

Iso3 pose(const Vec3& p, double yaw) {
  Iso3 T = Iso3::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

double agreement(const VoxelWindowMap& vw, const OctoMapMapper& om, size_t* both) {
  size_t agree = 0, vw_only = 0, om_only = 0, occ = 0;
  *both = 0;
  for (const auto& kv : vw.observed_voxels()) {
    const OctoOccupancy o = om.state(kv.first);
    if (o == OctoOccupancy::Unknown) continue;
    ++*both;
    const bool a = kv.second == Occupancy::Occupied, b = o == OctoOccupancy::Occupied;
    agree += a == b;
    vw_only += a && !b;
    om_only += b && !a;
    occ += a && b;
  }
  std::printf("  occupied in both %zu, only voxel_window %zu, only octomap %zu\n", occ, vw_only, om_only);
  return *both ? static_cast<double>(agree) / *both : 0.0;
}

// The same decision rule as OctoMap's sensor model: occupied when the hits
// outweigh the misses in log-odds, h * L(hit) + m * L(miss) > 0, i.e. when
// h / (h + m) > -L(miss) / (L(hit) - L(miss)) = 0.32 at OctoMap's defaults.
VoxelWindowConfig matched_config() {
  const OctoMapConfig o;
  auto logodds = [](double p) { return std::log(p / (1.0 - p)); };
  VoxelWindowConfig c;
  c.occupied_ratio = -logodds(o.prob_miss) / (logodds(o.prob_hit) - logodds(o.prob_miss)) + 1e-6;
  return c;
}

// Flies 20 hover scans on the straight line from the world's start (lifted to
// 1.5 m) to `target`, feeding both maps the same scans.
void expect_agreement_on_world(const std::string& name, const std::string& target, bool discretize) {
  const sim::WorldPtr world = sim::World::load(world_path(name));
  const sim::LidarModel lidar{sim::LidarConfig()};
  sim::Rng rng(17);
  VoxelWindowMap vw{matched_config()};
  OctoMapConfig oc;
  oc.discretize = discretize;
  OctoMapMapper om{oc};
  const Vec3 a = world->start().position + Vec3(0, 0, 1.5);
  const auto it = world->spec().poses.find(target);
  ASSERT_NE(it, world->spec().poses.end()) << target;
  const Vec3 b = it->second.position;
  for (int i = 0; i < 20; ++i) {
    const Vec3 p = a + (b - a) * (i / 19.0);
    const RegisteredScan s = hover_scan(*world, lidar, pose(p, 0.1 * i), 30.0 + 0.1 * i, rng);
    vw.insert(s.origin, s.points);
    om.insert(s.origin, s.points);
  }
  size_t both = 0;
  const double r = agreement(vw, om, &both);
  std::printf("%s (discretize %d): %zu voxels observed by both, agreement %.4f\n", name.c_str(), discretize, both, r);
  EXPECT_GT(both, 50000u);
  EXPECT_GE(r, 0.95);
}

// discretize = true is OctoMap doing the paper's binning (one ray per end
// voxel, to its centre); false is OctoMap's usual one ray per point.
TEST(MappingOnPaperWorlds, IndoorGateAgreesWithDiscretizedOctoMap) {
  expect_agreement_on_world("indoor_gate", "observation", true);
}
TEST(MappingOnPaperWorlds, IndoorGateAgreesWithPerPointOctoMap) {
  expect_agreement_on_world("indoor_gate", "observation", false);
}
TEST(MappingOnPaperWorlds, OutdoorPassageAgreesWithDiscretizedOctoMap) {
  expect_agreement_on_world("outdoor_passage", "target_2", true);
}
TEST(MappingOnPaperWorlds, OutdoorPassageAgreesWithPerPointOctoMap) {
  expect_agreement_on_world("outdoor_passage", "target_2", false);
}
TEST(MappingOnPaperWorlds, ControlYardAgreesWithDiscretizedOctoMap) {
  expect_agreement_on_world("control_test", "yard_centre", true);
}
TEST(MappingOnPaperWorlds, ControlYardAgreesWithPerPointOctoMap) {
  expect_agreement_on_world("control_test", "yard_centre", false);
}

TEST(MappingOnPaperWorlds, PersonLeavingTheDoorwayLeavesNoStaleObstacle) {
  // indoor_gate: the person stands in the gate (0, 10) from t = 5.34 s to
  // 19 s, then walks away. The MAV hovers inside the hall facing the gate.
  const sim::WorldPtr world = sim::World::load(world_path("indoor_gate"));
  const sim::LidarModel lidar{sim::LidarConfig()};
  sim::Rng rng(5);
  VoxelWindowConfig cfg;
  VoxelWindowMap map(cfg);
  const Iso3 hover = pose(Vec3(6.0, 10.0, 1.8), M_PI);
  auto obstacles_at_person = [&] {
    size_t n = 0;
    for (const Vec3f& c : map.occupied_centres())
      if (Eigen::Vector2f(c.x() - 0.0f, c.y() - 10.0f).norm() < 0.45f && c.z() > 0.4f && c.z() < 1.7f) ++n;
    return n;
  };
  double t = 12.0;
  for (; t < 19.0; t += 0.1) {
    const RegisteredScan s = hover_scan(*world, lidar, hover, t, rng);
    map.insert(s.origin, s.points);
  }
  EXPECT_GT(obstacles_at_person(), 10u) << "the person in the doorway is an obstacle";
  // She is gone from the doorway 0.5 s after t = 19 (radius 0.3 m at 1.2 m/s).
  const double gone = 19.6;
  for (; t < gone; t += 0.1) {
    const RegisteredScan s = hover_scan(*world, lidar, hover, t, rng);
    map.insert(s.origin, s.points);
  }
  for (int i = 0; i < cfg.window_scans; ++i, t += 0.1) {
    const RegisteredScan s = hover_scan(*world, lidar, hover, t, rng);
    map.insert(s.origin, s.points);
  }
  EXPECT_EQ(obstacles_at_person(), 0u) << "stale voxels where the person stood";
  const Vec3 doorway_mid(0.1, 10.1, 1.1);
  EXPECT_EQ(map.state_at(doorway_mid), Occupancy::Free);
}

}  // namespace
