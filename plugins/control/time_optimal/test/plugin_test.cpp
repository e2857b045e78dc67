// The adapter through the framework's loader: descriptor, schema, lifecycle,
// and the slot contract (never throws; bad input gives a level hover).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "kestrel/testing/load_plugin.hpp"
#include "kestrel/testing/recording_context.hpp"
#include "kestrel/slots/control.hpp"

namespace kestrel {
namespace {

// The shared test context (kestrel/testing/recording_context.hpp).
using StubContext = kestrel::testing::RecordingContext;

testing::LoadedPlugin<Controller> load() { return testing::load_plugin<Controller>("control", "time_optimal"); }

TEST(TimeOptimalPlugin, DescriptorAndSchema) {
  const PluginInfo pi = load().info;
  EXPECT_EQ(pi.slot, "control");
  ASSERT_NE(pi.schema, nullptr);
  ASSERT_GE(pi.schema->specs().size(), 20u);
  for (const ParamSpec& s : pi.schema->specs()) {
    EXPECT_FALSE(s.doc.empty()) << s.name;
    if (s.type == ParamType::Double) {
      EXPECT_FALSE(s.unit.empty()) << s.name;
      EXPECT_TRUE(s.min && s.max) << s.name;
      const double d = std::get<double>(s.default_value);
      EXPECT_TRUE(d >= *s.min && d <= *s.max) << s.name;
    }
  }
}

TEST(TimeOptimalPlugin, FliesTowardsTheWaypointAndHoversOnBadInput) {
  const auto [ctl, pi] = load();
  StubContext ctx;
  ctl->configure(Params::defaults(*pi.schema), ctx);
  ctl->activate();
  VehicleState st;
  st.valid = true;
  Waypoint wp;
  wp.position = Vec3(2.0, 1.0, 0.5);
  const AttitudeCommand c = ctl->step(st, wp, 0.0);
  EXPECT_GT(c.pitch, 0.0);
  EXPECT_GT(c.roll, 0.0);  // +y is to the left: positive roll
  EXPECT_GT(c.climb_rate, 0.0);
  st.velocity.x() = std::numeric_limits<double>::quiet_NaN();
  const AttitudeCommand h = ctl->step(st, wp, 0.02);
  EXPECT_EQ(h.roll, 0.0);
  EXPECT_EQ(h.pitch, 0.0);
  EXPECT_EQ(h.climb_rate, 0.0);
  EXPECT_EQ(h.yaw_rate, 0.0);
  EXPECT_EQ(ctx.logs.size(), 1u);  // the rejected input is reported
  st.velocity.x() = 0.0;
  st.valid = false;
  EXPECT_EQ(ctl->step(st, wp, 0.04).pitch, 0.0);
  EXPECT_TRUE(ctl->report().contains("hover_commands"));
}

TEST(TimeOptimalPlugin, InvalidLimitsFailConfigure) {
  const auto [ctl, pi] = load();
  StubContext ctx;
  Params p = Params::defaults(*pi.schema);
  p.set("xy_j_min", 0.5);  // the validator would refuse it; the core must too
  EXPECT_THROW(ctl->configure(p, ctx), std::invalid_argument);
}

}  // namespace
}  // namespace kestrel
