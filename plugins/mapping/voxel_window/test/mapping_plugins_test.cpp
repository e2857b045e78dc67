// One suite over every mapping plugin, loaded through the framework's plugin
// registry exactly as the executive loads them: schema, configure, insert,
// snapshot, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "kestrel/testing/load_plugin.hpp"
#include "kestrel/testing/recording_context.hpp"
#include "kestrel/slots/mapping.hpp"
#include "synthetic_lidar.hpp"

namespace {

using namespace kestrel;

// The shared test context (kestrel/testing/recording_context.hpp).
using TestContext = kestrel::testing::RecordingContext;

class MappingPlugin : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    // Through the loader, over this build's plugin folder alone.
    info_ = &kestrel::testing::build_plugins().find("mapping", GetParam());
    map_ = kestrel::testing::load_plugin<Mapping>("mapping", GetParam()).instance;
    map_->configure(Params::defaults(*info_->schema), ctx_);
  }
  RegisteredScan hall_scan(const Vec3& o, uint32_t seed) const {
    mapping::synth::LidarModel lidar;
    lidar.rings = 64;
    lidar.columns = 512;
    RegisteredScan s;
    s.t = 0.1 * seed;
    s.origin = o;
    s.points = mapping::synth::scan(mapping::synth::make_hall(), lidar, mapping::synth::pose_at(o), seed);
    return s;
  }
  const PluginInfo* info_ = nullptr;
  std::shared_ptr<Mapping> map_;
  TestContext ctx_;
};

TEST_P(MappingPlugin, EveryParameterIsDocumentedWithARange) {
  ASSERT_NE(info_->schema, nullptr);
  for (const ParamSpec& p : info_->schema->specs()) {
    EXPECT_FALSE(p.doc.empty()) << p.name;
    if (p.type == kestrel::ParamType::Double || p.type == kestrel::ParamType::Int) {
      EXPECT_TRUE(p.min && p.max) << p.name;
    }
  }
  EXPECT_NE(info_->schema->find("resolution"), nullptr);
  EXPECT_NE(info_->schema->find("max_range"), nullptr);
  EXPECT_NE(info_->schema->find("map_extent"), nullptr);
}

TEST_P(MappingPlugin, StartsEmptyThenHandsOutObstaclesWithDistances) {
  EXPECT_TRUE(map_->obstacles()->centres().empty());
  EXPECT_TRUE(std::isinf(map_->obstacles()->distance(Vec3::Zero())));
  map_->insert(hall_scan(Vec3(0.1, 0.1, 1.5), 1));
  const ObstacleMapPtr snap = map_->obstacles();
  ASSERT_GT(snap->centres().size(), 1000u);
  EXPECT_DOUBLE_EQ(snap->resolution(), 0.25);
  EXPECT_DOUBLE_EQ(snap->stamp(), 0.1);
  // 1.5 m above the floor, the lowest beam (-45 deg) meets it 1.5 * sqrt(2) m
  // away: the nearest seen floor voxel centre is within a voxel of that.
  const double d = snap->distance(Vec3(0.1, 0.1, 1.5));
  EXPECT_GT(d, 1.5 * std::sqrt(2.0) - 0.35);
  EXPECT_LT(d, 1.5 * std::sqrt(2.0) + 0.1);
  Vec3 c;
  double dn = 0;
  ASSERT_TRUE(snap->nearest(Vec3(0.1, 0.1, 1.5), &c, &dn));
  EXPECT_DOUBLE_EQ(dn, d);
  EXPECT_LT(c.z(), 0.25);
  size_t occupied = 0, free = 0;
  map_->counts(&occupied, &free);
  EXPECT_EQ(occupied, snap->centres().size());
}

TEST_P(MappingPlugin, TheSelfFilterKeepsTheAirframesReturnsOutOfTheMap) {
  // A prop and a leg a few decimetres from the LiDAR, in every sweep: with the filter
  // at 0.7 m they never become obstacles at the vehicle's position; without it they do.
  const Vec3 o(0.1, 0.1, 1.5);
  const auto nearest_with = [&](double radius) {
    Params p = Params::defaults(*info_->schema);
    p.set("self_filter_radius", radius);
    auto m = kestrel::testing::load_plugin<Mapping>("mapping", GetParam()).instance;
    m->configure(p, ctx_);
    for (uint32_t k = 1; k <= 5; ++k) {
      RegisteredScan s = hall_scan(o, k);
      for (const Vec3& d : {Vec3(0.4, 0.3, 0.1), Vec3(-0.3, 0.4, 0.12), Vec3(0.0, 0.2, -0.35)})
        for (int i = 0; i < 20; ++i) s.points.push_back((o + d).cast<float>());
      m->insert(s);
    }
    return m->obstacles()->distance(o);
  };
  const double unfiltered = nearest_with(0.0), filtered = nearest_with(0.7);
  std::printf("%s: nearest obstacle to the vehicle %.2f m without the self filter, %.2f m with it\n",
              GetParam().c_str(), unfiltered, filtered);
  EXPECT_LT(unfiltered, 0.5);
  EXPECT_GT(filtered, 1.5);
}

TEST_P(MappingPlugin, SnapshotIsImmutableAcrossInserts) {
  map_->insert(hall_scan(Vec3(0.1, 0.1, 1.5), 1));
  const ObstacleMapPtr first = map_->obstacles();
  const std::vector<Vec3f> copy = first->centres();
  map_->insert(hall_scan(Vec3(3.1, 1.1, 1.5), 2));
  EXPECT_EQ(first->centres().size(), copy.size());
  EXPECT_TRUE(first->centres() == copy);
  EXPECT_NE(map_->obstacles().get(), first.get());
}

TEST_P(MappingPlugin, BadScansAreRejectedAndTheSnapshotKept) {
  map_->insert(hall_scan(Vec3(0.1, 0.1, 1.5), 1));
  const ObstacleMapPtr before = map_->obstacles();
  RegisteredScan nan_origin = hall_scan(Vec3(0.1, 0.1, 1.5), 2);
  nan_origin.origin.x() = std::nan("");
  EXPECT_THROW(map_->insert(nan_origin), std::invalid_argument);
  RegisteredScan nan_point = hall_scan(Vec3(0.1, 0.1, 1.5), 3);
  nan_point.points[5].z() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(map_->insert(nan_point), std::invalid_argument);
  RegisteredScan empty;
  empty.origin = Vec3(0, 0, 1);
  EXPECT_THROW(map_->insert(empty), std::invalid_argument);
  EXPECT_EQ(map_->obstacles().get(), before.get());
}

TEST_P(MappingPlugin, ReportsFigures) {
  map_->insert(hall_scan(Vec3(0.1, 0.1, 1.5), 1));
  const Json r = map_->report();
  EXPECT_EQ(r.at("scans").get<size_t>(), 1u);
  EXPECT_GT(r.at("memory_bytes").get<size_t>(), 0u);
  EXPECT_TRUE(r.contains("insert_median_ms"));
}

INSTANTIATE_TEST_SUITE_P(AllMappingPlugins, MappingPlugin, ::testing::Values("voxel_window", "octomap"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
