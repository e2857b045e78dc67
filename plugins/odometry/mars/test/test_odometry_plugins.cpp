// One suite over every odometry plugin of this folder pair (mars, gicp),
// loaded as the executive loads them: dlopen, descriptor, schema defaults,
// configure, scans in, estimates out, bad input rejected.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "flight.hpp"
#include "kestrel/testing/recording_context.hpp"
#include "kestrel/slots/odometry.hpp"

using namespace kestrel;

namespace {
// The shared test context (kestrel/testing/recording_context.hpp).
using StubContext = kestrel::testing::RecordingContext;

const KestrelPluginDescriptor* load(const std::string& name) {
  const std::string path = std::string(KESTREL_PLUGIN_DIR) + "/libkestrel_odometry_" + name + ".so";
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) return nullptr;  // kept loaded for the test's lifetime
  return static_cast<const KestrelPluginDescriptor*>(dlsym(h, "kestrel_plugin_descriptor"));
}

class OdometryPlugins : public ::testing::TestWithParam<std::string> {};
}  // namespace

TEST_P(OdometryPlugins, DescriptorAndSchemaAreComplete) {
  const KestrelPluginDescriptor* d = load(GetParam());
  if (!d) GTEST_SKIP() << GetParam() << " plugin not built";
  EXPECT_EQ(d->abi_version, kAbiVersion);
  EXPECT_STREQ(d->slot, "odometry");
  EXPECT_EQ(std::string(d->name), GetParam());
  const ParamSchema* s = d->schema();
  ASSERT_NE(s, nullptr);
  EXPECT_GE(s->specs().size(), 8u);
  for (const ParamSpec& p : s->specs()) EXPECT_FALSE(p.doc.empty()) << p.name;
}

TEST_P(OdometryPlugins, TracksWithDefaultsAndRejectsBadScans) {
  const KestrelPluginDescriptor* d = load(GetParam());
  if (!d) GTEST_SKIP() << GetParam() << " plugin not built";
  std::unique_ptr<Plugin> base(d->create());
  auto* odo = dynamic_cast<Odometry*>(base.get());
  ASSERT_NE(odo, nullptr);
  StubContext ctx;
  odo->configure(Params::defaults(*d->schema()), ctx);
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
