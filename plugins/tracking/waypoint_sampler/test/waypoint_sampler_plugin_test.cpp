// The waypoint_sampler plugin as the executive sees it: loaded through the
// framework's loader, configured from its schema's defaults, driven through
// the Tracker slot.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <vector>

#include "kestrel/testing/load_plugin.hpp"
#include "kestrel/testing/recording_context.hpp"
#include "kestrel/loader.hpp"
#include "kestrel/plugin.hpp"
#include "kestrel/slots/tracking.hpp"

namespace kestrel {
namespace {

// The shared test context (kestrel/testing/recording_context.hpp).
using FakeContext = kestrel::testing::RecordingContext;

// Through the loader, as the executive gets it; a failure to load throws with the loader's reason.
testing::LoadedPlugin<Tracker> load() { return testing::load_plugin<Tracker>("tracking", "waypoint_sampler"); }

VehicleState at(const Vec3& p) {
  VehicleState s;
  s.position = p;
  s.valid = true;
  return s;
}

TEST(WaypointSamplerPlugin, LoadsWithTheRightDescriptorAndDocumentedParameters) {
  const PluginInfo& info = testing::build_plugins().find("tracking", "waypoint_sampler");
  ASSERT_NE(info.descriptor, nullptr);
  EXPECT_EQ(info.descriptor->abi_version, kAbiVersion);
  EXPECT_STREQ(info.descriptor->slot, "tracking");
  EXPECT_STREQ(info.descriptor->name, "waypoint_sampler");
  const ParamSchema* schema = info.schema;
  ASSERT_NE(schema, nullptr);
  for (const char* key : {"dt", "t0", "d_tracking", "d_replan", "rate", "yaw_mode"})
    EXPECT_NE(schema->find(key), nullptr) << key;
  for (const auto& p : schema->specs()) {
    EXPECT_FALSE(p.doc.empty()) << p.name;
    if (p.type == ParamType::Double) {
      ASSERT_TRUE(p.min && p.max) << p.name;
      EXPECT_GE(std::get<double>(p.default_value), *p.min) << p.name;
      EXPECT_LE(std::get<double>(p.default_value), *p.max) << p.name;
    }
  }
  EXPECT_DOUBLE_EQ(std::get<double>(schema->find("dt")->default_value), 0.1);  // the paper's step
}

TEST(WaypointSamplerPlugin, TheFrameworkLoaderFindsAndBuildsIt) {
  const PluginRegistry& registry = testing::build_plugins();
  const auto tracker = registry.create<Tracker>("tracking", "waypoint_sampler");
  ASSERT_NE(tracker, nullptr);
  FakeContext ctx;
  tracker->configure(Params::defaults(*registry.find("tracking", "waypoint_sampler").schema), ctx);
  EXPECT_EQ(tracker->step(at(Vec3::Zero()), 0.0).status, TrackingStatus::Idle);
}

TEST(WaypointSamplerPlugin, TracksAndLogsTheReplanRequest) {
  const auto [tracker, info] = load();
  ASSERT_NE(tracker, nullptr);
  FakeContext ctx;
  tracker->configure(Params::defaults(*info.schema), ctx);
  EXPECT_EQ(tracker->step(at(Vec3::Zero()), 0.0).status, TrackingStatus::Idle);
  Trajectory tr(0.0);
  tr.append(TrajectorySegment{10.0, Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3::Zero()});
  tracker->set_trajectory(tr, 0.5);
  auto o = tracker->step(at(Vec3(0, 0, 1)), 0.0);
  EXPECT_EQ(o.status, TrackingStatus::Tracking);
  EXPECT_NEAR(o.trajectory_time, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(o.waypoint.yaw, 0.5);
  o = tracker->step(at(Vec3(0.5, 3.0, 1)), 0.1);
  EXPECT_EQ(o.status, TrackingStatus::ReplanRequested);
  bool warned = false;
  for (const auto& [level, msg] : ctx.logs) warned |= level == LogLevel::Warn && msg.find("case 2") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_EQ(tracker->report().at("replan_requests").get<int>(), 1);
  tracker->clear();
  EXPECT_EQ(tracker->step(at(Vec3::Zero()), 0.2).status, TrackingStatus::Idle);
}

TEST(WaypointSamplerPlugin, ContradictoryParametersFailConfigure) {
  const auto [tracker, info] = load();
  ASSERT_NE(tracker, nullptr);
  FakeContext ctx;
  Params p = Params::defaults(*info.schema);
  p.set("finish_radius", 3.0);  // in its own range, but larger than d_tracking
  EXPECT_THROW(tracker->configure(p, ctx), std::invalid_argument);
}

}  // namespace
}  // namespace kestrel
