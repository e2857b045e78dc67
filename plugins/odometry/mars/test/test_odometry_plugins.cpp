// One suite over every odometry plugin of this folder pair (mars, gicp),
// loaded as the executive loads them: the framework's loader, descriptor,
// schema defaults, configure, scans in, estimates out, bad input rejected.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "flight.hpp"
#include "kestrel/testing/recording_context.hpp"
#include "kestrel/slots/odometry.hpp"
#include "kestrel/testing/load_plugin.hpp"

using namespace kestrel;

namespace {
// The shared test context (kestrel/testing/recording_context.hpp).
using StubContext = kestrel::testing::RecordingContext;

// gicp is optional in the build. Only a library that is not there skips:
// one that is there but fails the loader's checks fails the test.
bool built(const std::string& name) {
  return std::filesystem::exists(std::string(KESTREL_PLUGIN_DIR) + "/libkestrel_odometry_" + name + ".so");
}

class OdometryPlugins : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!built(GetParam())) GTEST_SKIP() << GetParam() << " plugin not built";
  }
};
}  // namespace

TEST_P(OdometryPlugins, DescriptorAndSchemaAreComplete) {
  const PluginInfo& info = kestrel::testing::build_plugins().find("odometry", GetParam());
  const KestrelPluginDescriptor* d = info.descriptor;
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->abi_version, kAbiVersion);
  EXPECT_STREQ(d->slot, "odometry");
  EXPECT_EQ(std::string(d->name), GetParam());
  const ParamSchema* s = info.schema;
  ASSERT_NE(s, nullptr);
  EXPECT_GE(s->specs().size(), 8u);
  for (const ParamSpec& p : s->specs()) EXPECT_FALSE(p.doc.empty()) << p.name;
}

TEST_P(OdometryPlugins, TracksWithDefaultsAndRejectsBadScans) {
  const auto [odo, info] = kestrel::testing::load_plugin<Odometry>("odometry", GetParam());
  ASSERT_NE(odo, nullptr);
  StubContext ctx;
  odo->configure(Params::defaults(*info.schema), ctx);
  odo->activate();
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec{&world, {}, synth::line(Vec3(0, 0, 1.5), Vec3(1, 0, 0), 0.5, 0.2)};
  std::optional<OdometryEstimate> last;
  Scan sweep;
  for (int k = 0; k < 8; ++k) last = odo->on_scan(sweep = rec.scan(k));
  ASSERT_TRUE(last.has_value());
  const Vec3 flown = rec.flight.base(0.8).translation() - rec.flight.base(0.1).translation();
  EXPECT_LT((last->pose.position - flown).norm(), 0.05);
  std::vector<Vec3f> desk;
  EXPECT_TRUE(odo->deskewed_last_scan(sweep, &desk));
  EXPECT_EQ(desk.size(), sweep.points.size());
  Scan bad = rec.scan(8);
  bad.points[0].time = NAN;  // a NaN coordinate may be a missing return (mars drops those); a NaN time never is
  EXPECT_THROW(odo->on_scan(bad), std::invalid_argument);
  EXPECT_THROW(odo->on_scan(rec.scan(2)), std::invalid_argument);  // older than the last
  EXPECT_TRUE(odo->report().contains("median_scan_ms"));
  odo->deactivate();
}

INSTANTIATE_TEST_SUITE_P(All, OdometryPlugins, ::testing::Values("mars", "gicp"));
