// The built `sim` plugin, loaded the way the executive loads it.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "kestrel/plugin.hpp"
#include "kestrel/slots/hardware.hpp"
#include "kestrel/testing/load_plugin.hpp"

using namespace kestrel;

namespace {

class FakeContext : public Context {
 public:
  std::string world;
  uint64_t seed_ = 7;
  double now() const override { return 0.0; }
  void log(LogLevel, const std::string&) override {}
  uint64_t seed() const override { return seed_; }
  bool simulated() const override { return true; }
  const GroundTruthSource* ground_truth() const override { return nullptr; }
  std::string resolve_path(const std::string& p) const override { return p; }
  std::string world_file() const override { return world; }
  Iso3 lidar_extrinsic() const override { return Iso3::Identity(); }
};

struct Sink : SensorSink {
  std::vector<ScanPtr> scans;
  std::vector<ImuSample> imu;
  void on_scan(ScanPtr s) override { scans.push_back(std::move(s)); }
  void on_imu(const ImuSample& m) override { imu.push_back(m); }
};

// What the loader read of the plugin; throws with the loader's reason if it could not load it.
const PluginInfo& plugin() { return kestrel::testing::build_plugins().find("hardware", "sim"); }

std::shared_ptr<Hardware> make(const Params& p, FakeContext& ctx) {
  auto hw = kestrel::testing::load_plugin<Hardware>("hardware", "sim").instance;
  hw->configure(p, ctx);
  return hw;
}

/// Climbs at 1 m/s for 3 s, then hovers until t = 6 s.
void take_off(Hardware& hw, SensorSink& sink) {
  AttitudeCommand c;
  c.climb_rate = 1.0;
  hw.command(c);
  hw.advance(3.0, sink);
  c.climb_rate = 0.0;
  hw.command(c);
  hw.advance(6.0, sink);
}

const std::string kWorld = std::string(KESTREL_SOURCE_DIR) + "/configs/worlds/indoor_gate.yaml";

}  // namespace

TEST(SimPlugin, DescriptorAndSchema) {
  const KestrelPluginDescriptor* d = plugin().descriptor;
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->abi_version, kAbiVersion);
  EXPECT_STREQ(d->slot, "hardware");
  EXPECT_STREQ(d->name, "sim");
  EXPECT_EQ(d->flags, uint32_t(kNone));
  const ParamSchema* s = plugin().schema;
  ASSERT_NE(s, nullptr);
  ASSERT_GT(s->specs().size(), 30u);
  for (const ParamSpec& p : s->specs()) {
    EXPECT_FALSE(p.doc.empty()) << p.name;
    if (p.type == ParamType::Double || p.type == ParamType::Int) {
      EXPECT_TRUE(p.min && p.max) << p.name;
    }
  }
}

TEST(SimPlugin, OneSecondOfSensorsFromTheConfiguredWorld) {
  FakeContext ctx;
  ctx.world = kWorld;
  auto hw = make(Params::defaults(*plugin().schema), ctx);
  Sink sink;
  hw->advance(0.5, sink);
  hw->advance(1.0, sink);
  ASSERT_EQ(sink.scans.size(), 10u);
  EXPECT_EQ(sink.imu.size(), 50u);
  EXPECT_GT(sink.scans[0]->points.size(), 50000u);
  EXPECT_NEAR(sink.imu.back().specific_force.z(), 9.81, 0.3);
  ASSERT_NE(hw->ground_truth(), nullptr);
  EXPECT_NEAR(hw->ground_truth()->truth().pose.position.x(), -8.0, 1e-9);
  EXPECT_NEAR(hw->lidar_extrinsic().translation().z(), -0.15, 1e-12);
  // The map anchor is base_link resting on the gear at the world's start.
  EXPECT_NEAR(hw->initial_pose().position.x(), -8.0, 1e-12);
  EXPECT_NEAR(hw->initial_pose().position.z(), 0.3, 1e-12);
}

TEST(SimPlugin, TakesOffOnCommandAndReports) {
  FakeContext ctx;
  ctx.world = kWorld;
  auto hw = make(Params::defaults(*plugin().schema), ctx);
  Sink sink;
  take_off(*hw, sink);
  EXPECT_GT(hw->ground_truth()->truth().pose.position.z(), 2.5);
  const Json r = hw->report();
  EXPECT_EQ(r["scans"].get<int>(), 60);
  EXPECT_EQ(r["collisions"].get<int>(), 0);
}

TEST(SimPlugin, ParametersReachTheSimulator) {
  FakeContext ctx;
  ctx.world = kWorld;
  Params p = Params::defaults(*plugin().schema);
  p.set("lidar_rings", int64_t(32));
  p.set("lidar_columns", int64_t(512));
  p.set("lidar_rate", 20.0);
  p.set("imu_rate", 100.0);
  p.set("lidar_mount_xyz", std::vector<double>{0, 0, 0.2});
  auto hw = make(p, ctx);
  Sink sink;
  hw->advance(1.0, sink);
  ASSERT_EQ(sink.scans.size(), 20u);
  EXPECT_EQ(sink.imu.size(), 100u);
  for (const LidarPoint& q : sink.scans[0]->points) ASSERT_LT(q.ring, 32);
  EXPECT_NEAR(hw->lidar_extrinsic().translation().z(), 0.2, 1e-12);
}

TEST(SimPlugin, SameSeedSameScansOtherSeedOther) {
  FakeContext a, b;
  a.world = b.world = kWorld;
  b.seed_ = 8;
  const Params p = Params::defaults(*plugin().schema);
  auto ha = make(p, a), hb = make(p, b), hc = make(p, a);
  Sink sa, sb, sc;
  ha->advance(0.1, sa);
  hb->advance(0.1, sb);
  hc->advance(0.1, sc);
  ASSERT_EQ(sa.scans[0]->points.size(), sc.scans[0]->points.size());
  EXPECT_EQ(0, std::memcmp(sa.scans[0]->points.data(), sc.scans[0]->points.data(),
                           sa.scans[0]->points.size() * sizeof(LidarPoint)));
  EXPECT_NE(sa.imu[0].specific_force, sb.imu[0].specific_force);
}

TEST(SimPlugin, MissingOrBrokenWorldIsAClearError) {
  FakeContext ctx;
  const Params p = Params::defaults(*plugin().schema);
  try {
    make(p, ctx);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("world"), std::string::npos);
  }
  ctx.world = "/no/such/world.yaml";
  try {
    make(p, ctx);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/world.yaml"), std::string::npos);
  }
}

TEST(SimPlugin, InconsistentParametersAreRejected) {
  FakeContext ctx;
  ctx.world = kWorld;
  Params p = Params::defaults(*plugin().schema);
  p.set("lidar_min_range", 3.0);
  p.set("lidar_max_range", 2.0);
  EXPECT_THROW(make(p, ctx), std::invalid_argument);
}

TEST(SimPlugin, GnssFixesGoToTheLogOutsideAndStopInTheHall) {
  FakeContext ctx;
  ctx.world = kWorld;
  Params p = Params::defaults(*plugin().schema);
  p.set("gnss_enabled", true);
  EXPECT_THROW(make(p, ctx), std::invalid_argument);  // needs a file
  const std::string log = (std::filesystem::temp_directory_path() / "kestrel_sim_gnss.txt").string();
  p.set("gnss_log", log);
  {
    auto hw = make(p, ctx);
    Sink sink;
    hw->advance(10.0, sink);  // on the ground outside: 5 Hz fixes
    EXPECT_EQ(hw->report()["gnss_fixes"].get<int>(), 50);
  }
  std::ifstream in(log);
  double t, x, y, z, sigma, sky;
  int n = 0;
  while (in >> t >> x >> y >> z >> sigma >> sky) {
    ++n;
    EXPECT_NEAR(x, -8.0, 5.0);
    EXPECT_GT(sky, 0.25);
  }
  EXPECT_EQ(n, 50);
}

// A collision is a crash: the flight is over (the executive stops on
// finished()); crash_on_collision: false flies on, for debugging.
TEST(SimPlugin, CollisionEndsTheFlightUnlessToldToFlyOn) {
  const auto dir = std::filesystem::temp_directory_path() / "kestrel_sim_crash";
  std::filesystem::create_directories(dir);
  const std::string world = (dir / "low_roof.yaml").string();
  std::ofstream(world) << "name: low_roof\nground: {z: 0}\nbounds: {min: [-10, -10, -1], max: [10, 10, 10]}\n"
                          "start: {position: [0, 0, 0], yaw: 0}\n"
                          "objects:\n  - {box: {center: [0, 0, 2.5], size: [4, 4, 0.2], yaw: 0}}\n";
  for (bool crash : {true, false}) {
    FakeContext ctx;
    ctx.world = world;
    Params p = Params::defaults(*plugin().schema);
    p.set("crash_on_collision", crash);
    auto hw = make(p, ctx);
    Sink sink;
    AttitudeCommand c;
    c.climb_rate = 1.0;
    hw->command(c);
    hw->advance(1.0, sink);
    EXPECT_FALSE(hw->finished()) << "climbing, still clear of the roof";
    hw->advance(4.0, sink);  // up into the roof at 2.4 m
    EXPECT_GE(hw->report()["collisions"].get<int>(), 1);
    EXPECT_EQ(hw->finished(), crash) << "crash_on_collision " << crash;
  }
}

TEST(SimPlugin, TheMountHandedToThePluginsCarriesTheConfiguredError) {
  // Measured by hand, a mount is off by millimetres and tenths of a degree; the plugins get that.
  FakeContext ctx;
  ctx.world = kWorld;
  Params p = Params::defaults(*plugin().schema);
  p.set("lidar_extrinsic_error_m", 0.01);
  p.set("lidar_extrinsic_error_rad", 0.005);
  auto hw = make(p, ctx);
  const Iso3 told = hw->lidar_extrinsic();
  const Iso3 truth = make(Params::defaults(*plugin().schema), ctx)->lidar_extrinsic();
  EXPECT_NEAR((told.translation() - truth.translation()).norm(), 0.01, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(truth.linear().transpose() * told.linear()).angle(), 0.005, 1e-9);
  EXPECT_TRUE(make(p, ctx)->lidar_extrinsic().isApprox(told)) << "the same seed, the same error";
}

TEST(SimPlugin, RigidBodyDynamicsTakeOffAndTheirErrorsNameTheParameter) {
  FakeContext ctx;
  ctx.world = kWorld;
  Params p = Params::defaults(*plugin().schema);
  EXPECT_EQ(p.get_string("dynamics"), "lagged");
  p.set("dynamics", std::string("rigid_body"));
  auto hw = make(p, ctx);
  Sink sink;
  take_off(*hw, sink);
  EXPECT_GT(hw->ground_truth()->truth().pose.position.z(), 2.3);
  EXPECT_NEAR(sink.imu.back().specific_force.z(), 9.81, 0.3);
  p.set("rigid_mass", 15.0);  // more than its rotors lift
  try {
    make(p, ctx);
    ADD_FAILURE() << "an unflyable rigid body was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rigid_rotor_max_thrust"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rigid_mass"), std::string::npos) << e.what();
  }
}
