// kestrel odometry, map and export-sequence on an Ouster pcap (--pcap FILE
// --metadata FILE): a capture of a sensor flown through the odometry tests'
// box room, written with libpcap's writer from the documented packet
// layout. The odometry must recover the flight, the exported sequence must
// hold every sweep and the capture's IMU.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "flight.hpp"
#include "imu_file.hpp"
#include "pose_file.hpp"
#include "sequence.hpp"
#include "synthetic_ouster.hpp"

using namespace kestrel;
using namespace kestrel::ouster::testing;
using kestrel::testing::fresh_test_dir;
using kestrel::testing::run_cli;
namespace fs = std::filesystem;

namespace {
constexpr int kFrames = 25;  // 2.5 s

// 1 m/s with 0.5 rad/s of yaw through the room, starting at rest; the sensor frame is base_link.
synth::Flight flight() { return synth::line(Vec3(-4, -1, 1.5), Vec3(1, 0.2, 0), 1.0, 0.5); }

class OusterCli : public ::testing::Test {
 protected:
  // ctest runs each test in its own process, side by side: each writes its own capture.
  void SetUp() override {
    dir_ = fresh_test_dir("ouster_cli", std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                                            "_capture");
    SyntheticSensor s;
    s.beams = 64;
    s.fov_deg = 90;  // an OS-0's field of view: floor and ceiling in every sweep
    static const synth::BoxWorld world = synth::box_room();
    const synth::Flight f = flight();
    SyntheticOuster syn(s, [](const Vec3& o, const Vec3& d) { return world.raycast(o, d, 50.0); }, f.base);
    s.write_metadata(dir_ + "/os0.json");
    write_pcap(dir_ + "/os0.pcap", syn.capture(kFrames));
  }
  std::string pcap_args() const { return "--pcap " + dir_ + "/os0.pcap --metadata " + dir_ + "/os0.json "; }
  std::string dir_;
};
}  // namespace

TEST_F(OusterCli, OdometryRecoversTheFlightFromTheCaptureWithItsImu) {
  const std::string out = fresh_test_dir("ouster_cli", "odometry");
  const auto r = run_cli("odometry --plugin mars " + pcap_args() + "--out " + out + "/poses.tum --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("IMU samples used: "), std::string::npos) << "the capture's IMU reached the odometry\n"
                                                                     << r.output;
  const odom::PoseTrack est = odom::read_pose_track(out + "/poses.tum");
  ASSERT_EQ(est.poses.size(), size_t(kFrames));
  EXPECT_NEAR(est.poses.back().t, kFrames * 0.1, 1e-6) << "stamps: the first packet is t = 0, a pose at its sweep's end";
  const synth::Flight f = flight();
  const Iso3 truth = f.base(est.poses.front().t).inverse() * f.base(est.poses.back().t);
  const Iso3 moved = est.poses.front().pose.iso().inverse() * est.poses.back().pose.iso();
  const double err = (moved.translation() - truth.translation()).norm();
  const double yaw_err = Eigen::AngleAxisd(moved.linear().transpose() * truth.linear()).angle();
  std::printf("flown %.2f m, odometry off by %.3f m and %.2f deg\n", truth.translation().norm(), err,
              yaw_err * 180 / M_PI);
  EXPECT_GT(truth.translation().norm(), 1.5);
  EXPECT_LT(err, 0.1);
  EXPECT_LT(yaw_err, 0.03);
}

TEST_F(OusterCli, MapBuildsAMapFromTheCaptureWithOdometryAlongside) {
  if (!kestrel::testing::plugin_built("mapping", "voxel_window")) GTEST_SKIP() << "voxel_window not built";
  const std::string out = fresh_test_dir("ouster_cli", "map");
  const auto r = run_cli("map --plugin voxel_window " + pcap_args() + "--odometry mars --out " + out + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["scans_in_sequence"], kFrames);
  EXPECT_EQ(summary["scans_mapped"], kFrames);
  EXPECT_GT(summary["voxels_occupied"].get<int>(), 1000);
}

TEST_F(OusterCli, ExportSequenceWritesEverySweepAndTheImu) {
  const std::string out = fresh_test_dir("ouster_cli", "export");
  const auto r = run_cli("export-sequence " + pcap_args() + "--out " + out + "/seq --format bin");
  ASSERT_EQ(r.status, 0) << r.output;
  const scanio::ScanSequence seq(out + "/seq");
  ASSERT_EQ(seq.size(), size_t(kFrames));
  EXPECT_NEAR(seq.meta().period, 0.1, 1e-12);
  for (size_t k = 0; k < seq.size(); k += 8) {
    const Scan s = seq.read(k);
    EXPECT_NEAR(s.stamp, 0.1 * double(k), 1e-6);
    EXPECT_GT(s.points.size(), size_t(512 * 64 * 9 / 10));
    EXPECT_GT(s.points.back().time, 0.09f) << "per-point times survive the export";
  }
  const std::vector<ImuSample> imu = scanio::read_imu_file(out + "/seq/imu.txt");
  EXPECT_EQ(imu.size(), size_t(kFrames * 10));
  // The same sweeps odometry reads from the folder as from the capture.
  const auto again = run_cli("odometry --plugin mars --scans " + out + "/seq --imu " + out + "/seq/imu.txt --out " +
                             out + "/poses.tum --quiet");
  EXPECT_EQ(again.status, 0) << again.output;
}

TEST_F(OusterCli, ContradictoryOrBrokenInputsAreNamed) {
  const std::string out = fresh_test_dir("ouster_cli", "errors");
  struct Case {
    std::string args, expected;
  };
  fs::copy_file(dir_ + "/os0.pcap", out + "/cut.pcap");
  fs::resize_file(out + "/cut.pcap", fs::file_size(out + "/cut.pcap") / 2);
  const Case cases[] = {
      {"odometry --plugin mars --pcap " + dir_ + "/os0.pcap --out " + out + "/p.tum",
       "--pcap needs the sensor's metadata JSON: --metadata FILE"},
      {"odometry --plugin mars --scans " + out + " " + pcap_args() + "--out " + out + "/p.tum",
       "either as --scans DIR or as --pcap FILE, not both"},
      {"map --plugin voxel_window " + pcap_args() + "--period 0.05 --poses x.tum", "--period is for scan folders"},
      {"export-sequence --pcap " + out + "/cut.pcap --metadata " + dir_ + "/os0.json --out " + out + "/seq",
       "pcap '" + out + "/cut.pcap', record "},
      {"odometry --plugin mars --pcap " + dir_ + "/os0.pcap --metadata " + out + "/none.json --out " + out + "/p.tum",
       "cannot open Ouster metadata '" + out + "/none.json'"},
  };
  for (const Case& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in:\n" << r.output;
  }
}
