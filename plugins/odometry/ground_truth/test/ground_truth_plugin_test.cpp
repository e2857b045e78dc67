// The built `ground_truth` plugin against the real simulator's truth.
#include <gtest/gtest.h>

#include <memory>

#include "kestrel/plugin.hpp"
#include "kestrel/sim/simulator.hpp"
#include "kestrel/slots/odometry.hpp"
#include "kestrel/testing/load_plugin.hpp"

using namespace kestrel;

namespace {

class FakeContext : public Context {
 public:
  const GroundTruthSource* truth = nullptr;
  double now() const override { return 0.0; }
  void log(LogLevel, const std::string&) override {}
  uint64_t seed() const override { return 3; }
  bool simulated() const override { return truth != nullptr; }
  const GroundTruthSource* ground_truth() const override { return truth; }
  std::string resolve_path(const std::string& p) const override { return p; }
  std::string world_file() const override { return ""; }
  Iso3 lidar_extrinsic() const override { return Iso3::Identity(); }
};

// What the loader read of the plugin; throws with the loader's reason if it could not load it.
const PluginInfo& plugin() { return kestrel::testing::build_plugins().find("odometry", "ground_truth"); }

std::shared_ptr<Odometry> make(const Params& p, FakeContext& ctx) {
  auto o = kestrel::testing::load_plugin<Odometry>("odometry", "ground_truth").instance;
  o->configure(p, ctx);
  return o;
}

Pose truth_at(double t) {
  Pose p;
  p.position = Vec3(-8 + t, 10, 2);
  p.orientation = Quat(Eigen::AngleAxisd(0.05 * t, Vec3::UnitZ()));
  return p;
}

/// Where the odometry should say base_link is: relative to the start pose.
Pose expected_at(double t) { return Pose::from_iso(truth_at(0).iso().inverse() * truth_at(t).iso()); }

/// A scripted flight through the indoor_gate world at 1 m/s with a slow
/// turn. The plugin is configured before the flight, as the executive does.
struct Flight {
  std::unique_ptr<sim::Simulator> sim;
  FakeContext ctx;
  std::vector<ScanPtr> scans;
  explicit Flight() {
    auto world = sim::World::load(std::string(KESTREL_SOURCE_DIR) + "/configs/worlds/indoor_gate.yaml");
    sim = std::make_unique<sim::Simulator>(world, sim::SimConfig{});
    sim->set_kinematic(truth_at);
    ctx.truth = sim.get();
  }
  void fly(double seconds) { sim->advance(seconds, [&](ScanPtr s) { scans.push_back(s); }, {}); }
};

}  // namespace

TEST(GroundTruthPlugin, DescriptorAsksForGroundTruth) {
  const KestrelPluginDescriptor* d = plugin().descriptor;
  ASSERT_NE(d, nullptr);
  EXPECT_STREQ(d->slot, "odometry");
  EXPECT_STREQ(d->name, "ground_truth");
  EXPECT_EQ(d->flags & kNeedsGroundTruth, uint32_t(kNeedsGroundTruth));
  ASSERT_NE(plugin().schema, nullptr);
  for (const ParamSpec& s : plugin().schema->specs()) {
    EXPECT_FALSE(s.doc.empty()) << s.name;
    EXPECT_TRUE(s.min && s.max) << s.name;
  }
}

TEST(GroundTruthPlugin, RefusesToConfigureWithoutGroundTruth) {
  FakeContext ctx;
  try {
    make(Params::defaults(*plugin().schema), ctx);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ground truth"), std::string::npos);
  }
}

TEST(GroundTruthPlugin, ReportsTheTruePoseAtEachScansEndRelativeToTheStart) {
  Flight f;
  auto odo = make(Params::defaults(*plugin().schema), f.ctx);
  f.fly(2.0);
  ASSERT_EQ(f.scans.size(), 20u);
  for (const ScanPtr& s : f.scans) {
    const auto e = odo->on_scan(*s);
    ASSERT_TRUE(e);
    EXPECT_DOUBLE_EQ(e->t, s->end_time());
    const Pose expect = expected_at(s->end_time());
    EXPECT_NEAR((e->pose.position - expect.position).norm(), 0.0, 1e-6);
    EXPECT_NEAR(e->pose.orientation.angularDistance(expect.orientation), 0.0, 1e-6);
    // Composed with the map anchor (the start pose) it is the truth in map.
    const Iso3 in_map = truth_at(0).iso() * e->pose.iso();
    EXPECT_NEAR((in_map.translation() - truth_at(s->end_time()).position).norm(), 0.0, 1e-6);
  }
}

TEST(GroundTruthPlugin, NoiseParameterReachesTheEstimate) {
  Flight f;
  Params p = Params::defaults(*plugin().schema);
  p.set("position_noise", 0.05);
  auto odo = make(p, f.ctx);
  f.fly(5.0);
  double s2 = 0;
  for (const ScanPtr& s : f.scans) {
    const auto e = odo->on_scan(*s);
    s2 += (e->pose.position - expected_at(s->end_time()).position).squaredNorm();
  }
  const double rms = std::sqrt(s2 / (3.0 * f.scans.size()));
  EXPECT_GT(rms, 0.03);
  EXPECT_LT(rms, 0.075);
}

TEST(GroundTruthPlugin, RejectsEmptyNanAndOutOfOrderScans) {
  Flight f;
  auto odo = make(Params::defaults(*plugin().schema), f.ctx);
  f.fly(0.3);
  Scan empty = *f.scans[0];
  empty.points.clear();
  EXPECT_THROW(odo->on_scan(empty), std::invalid_argument);
  Scan bad = *f.scans[0];
  bad.points[10].x = NAN;
  EXPECT_THROW(odo->on_scan(bad), std::invalid_argument);
  ASSERT_TRUE(odo->on_scan(*f.scans[2]));
  EXPECT_THROW(odo->on_scan(*f.scans[1]), std::invalid_argument);
}
