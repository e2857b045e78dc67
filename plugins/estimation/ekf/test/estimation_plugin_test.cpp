// The estimation plugins (the paper's ekf and the error-state eskf) as the
// executive sees them: a shared library with one descriptor each, configured
// from its schema's defaults through the slot interface. Every test runs on both.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <stdexcept>
#include <vector>

#include "kestrel/testing/load_plugin.hpp"
#include "kestrel/testing/recording_context.hpp"
#include "kestrel/loader.hpp"
#include "kestrel/plugin.hpp"
#include "kestrel/slots/estimation.hpp"

namespace kestrel {
namespace {

// The shared test context (kestrel/testing/recording_context.hpp).
using FakeContext = kestrel::testing::RecordingContext;

// Through the loader, as the executive gets it; a failure to load throws with the loader's reason.
testing::LoadedPlugin<Estimation> load(const std::string& name) {
  return testing::load_plugin<Estimation>("estimation", name);
}

class EstimationPlugin : public ::testing::TestWithParam<std::string> {
 protected:
  testing::LoadedPlugin<Estimation> plugin = load(GetParam());
};

ImuSample hover(double t) {
  ImuSample s;
  s.t = t;
  s.specific_force = Vec3(0, 0, 9.81);
  return s;
}

TEST_P(EstimationPlugin, LoadsWithTheRightDescriptor) {
  ASSERT_NE(plugin.info.descriptor, nullptr);
  EXPECT_EQ(plugin.info.descriptor->abi_version, kAbiVersion);
  EXPECT_STREQ(plugin.info.descriptor->slot, "estimation");
  EXPECT_EQ(std::string(plugin.info.descriptor->name), GetParam());
}

TEST_P(EstimationPlugin, TheFrameworkLoaderFindsAndBuildsIt) {
  const PluginRegistry& registry = testing::build_plugins();
  const auto ekf = registry.create<Estimation>("estimation", GetParam());
  ASSERT_NE(ekf, nullptr);
  FakeContext ctx;
  ekf->configure(Params::defaults(*registry.find("estimation", GetParam()).schema), ctx);
  EXPECT_FALSE(ekf->state(0.0).valid);  // nothing fused yet
}

TEST_P(EstimationPlugin, EveryParameterIsDocumentedAndItsDefaultInRange) {
  const ParamSchema* schema = plugin.info.schema;
  ASSERT_NE(schema, nullptr);
  ASSERT_GE(schema->specs().size(), 15u);
  for (const auto& p : schema->specs()) {
    EXPECT_FALSE(p.doc.empty()) << p.name;
    if (p.type == kestrel::ParamType::Double) {
      const double d = std::get<double>(p.default_value);
      EXPECT_TRUE(p.min && p.max) << p.name << " has no range";
      EXPECT_GE(d, p.min.value_or(d)) << p.name;
      EXPECT_LE(d, p.max.value_or(d)) << p.name;
      EXPECT_FALSE(p.unit.empty()) << p.name << " has no unit";
    }
  }
}

TEST_P(EstimationPlugin, ConfiguredWithDefaultsItEstimatesAndReportsHealth) {
  const auto& ekf = plugin.instance;
  ASSERT_NE(ekf, nullptr);
  FakeContext ctx;
  ekf->configure(Params::defaults(*plugin.info.schema), ctx);
  ekf->activate();
  EXPECT_FALSE(ekf->health().ok);
  for (int k = 0; k <= 100; ++k) {
    ctx.t = 0.02 * k;
    ekf->on_imu(hover(ctx.t));
    if (k % 5 == 0) {
      OdometryEstimate o;
      o.t = ctx.t - 0.05;
      o.pose.position = Vec3(1, 2, 3);
      ekf->on_odometry(o);
    }
  }
  const auto s = ekf->state(ctx.t);
  EXPECT_TRUE(s.valid);
  EXPECT_LT((s.position - Vec3(1, 2, 3)).norm(), 0.01);
  EXPECT_TRUE(ekf->health().ok) << ekf->health().reason;
  const Json r = ekf->report();
  EXPECT_GT(r.at("late_inputs").get<long>(), 0);
  EXPECT_EQ(r.at("imu_accepted").get<long>(), 101);
  ekf->deactivate();
}

TEST_P(EstimationPlugin, RejectionsAreCountedAndLogged) {
  const auto& ekf = plugin.instance;
  FakeContext ctx;
  ekf->configure(Params::defaults(*plugin.info.schema), ctx);
  ImuSample bad = hover(0.0);
  bad.specific_force.z() = std::nan("");
  ekf->on_imu(bad);
  EXPECT_EQ(ekf->health().rejected, 1);
  bool logged = false;
  for (const auto& [level, msg] : ctx.logs) logged |= level == LogLevel::Warn && msg.find("rejected") != std::string::npos;
  EXPECT_TRUE(logged);
}

TEST_P(EstimationPlugin, AnOdometryGapIsLoggedAsAWarning) {
  const auto& ekf = plugin.instance;
  FakeContext ctx;
  ekf->configure(Params::defaults(*plugin.info.schema), ctx);
  OdometryEstimate o;
  ekf->on_odometry(o);
  for (int k = 0; k <= 50; ++k) {
    ctx.t = 0.02 * k;
    ekf->on_imu(hover(ctx.t));
    ekf->state(ctx.t);
  }
  EXPECT_FALSE(ekf->health().ok);
  bool logged = false;
  for (const auto& [level, msg] : ctx.logs) logged |= level == LogLevel::Warn && msg.find("odometry gap") != std::string::npos;
  EXPECT_TRUE(logged);
}

TEST_P(EstimationPlugin, AnOutOfRangeValueFailsConfigureWithItsName) {
  const auto& ekf = plugin.instance;
  FakeContext ctx;
  Params p = Params::defaults(*plugin.info.schema);
  p.set("history_length", -1.0);  // past the config validator, the core still refuses it
  try {
    ekf->configure(p, ctx);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("history_length"), std::string::npos) << e.what();
  }
}

TEST(EstimationPlugins, OnlyTheErrorStateFilterRunsOnABareImu) {
  // A recording's gyro and accelerometer without a fused attitude.
  for (const std::string name : {"ekf", "eskf"}) {
    const auto [est, info] = load(name);
    ASSERT_NE(est, nullptr) << name;
    FakeContext ctx;
    est->configure(Params::defaults(*info.schema), ctx);
    for (int k = 0; k <= 50; ++k) {
      ctx.t = 0.02 * k;
      ImuSample s = hover(ctx.t);
      s.has_orientation = false;
      est->on_imu(s);
      if (k % 5 == 0) {
        OdometryEstimate o;
        o.t = ctx.t;
        est->on_odometry(o);
      }
    }
    if (name == "ekf") {
      EXPECT_EQ(est->health().rejected, 51) << "the paper's EKF needs the attitude";
    } else {
      EXPECT_EQ(est->health().rejected, 0);
      EXPECT_TRUE(est->state(ctx.t).valid);
      EXPECT_TRUE(est->health().ok) << est->health().reason;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothFilters, EstimationPlugin, ::testing::Values("ekf", "eskf"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace kestrel
