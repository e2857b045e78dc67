// `kestrel odometry`, `kestrel map` and `kestrel export-sequence` on a ROS 1
// bag and on an MCAP file of a LiDAR moving through a synthetic room, as a
// user runs them: the odometry recovers the motion, the map is made from
// every sweep, the exported sequence has one file per sweep and the IMU.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "synthetic_recording.hpp"
#include "tum_io.hpp"

namespace fs = std::filesystem;
using namespace kestrel;
namespace rt = kestrel::testing;
using kestrel::testing::fresh_test_dir;
using kestrel::testing::plugin_built;
using kestrel::testing::run_cli;

namespace {

constexpr const char* kTopics = " --lidar-topic /points --imu-topic /imu";

rt::SyntheticRecording scene() {
  rt::RecordingSpec s;
  s.scans = 30;
  return rt::make_recording(s);
}

// The recording, written into the test's own folder (ctest runs the tests
// side by side, each in its own process).
std::string write_recording(const std::string& dir, bool mcap) {
  const rt::SyntheticRecording rec = scene();
  if (mcap) {
    EXPECT_EQ(rt::write_ros2_mcap(dir + "/flight.mcap", rec, "/points", "/imu", "lz4"), "");
    return dir + "/flight.mcap";
  }
  rt::write_ros1_bag(dir + "/flight.bag", rec, "/points", "/imu");
  return dir + "/flight.bag";
}

void skip_without_bag(bool mcap) {
#ifndef KESTREL_TEST_ROSBAG
  if (!mcap) GTEST_SKIP() << "built without librosbag";
#endif
  (void)mcap;
}

// The estimated motion from its first pose to its last against the truth's over the same times.
void expect_recovers_motion(const std::string& poses_file) {
  const std::vector<StampedPose> est = odom::read_tum(poses_file);
  ASSERT_GE(est.size(), 25u);
  const rt::SyntheticRecording truth = scene();
  const Iso3 est_rel = est.front().pose.iso().inverse() * est.back().pose.iso();
  const Iso3 true_rel = truth.pose_at(est.front().t).inverse() * truth.pose_at(est.back().t);
  EXPECT_GT(true_rel.translation().norm(), 1.4);  // what there is to recover
  EXPECT_LT((est_rel.translation() - true_rel.translation()).norm(), 0.1)
      << "estimated " << est_rel.translation().transpose() << ", true " << true_rel.translation().transpose();
  const double yaw_err = Eigen::AngleAxisd(est_rel.linear().transpose() * true_rel.linear()).angle();
  EXPECT_LT(yaw_err, 0.03);
}

class RecordingsCli : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    skip_without_bag(GetParam());
    if (!plugin_built("odometry", "mars")) GTEST_SKIP() << "mars not built";
  }
  std::string dir(const std::string& name) {
    const std::string d = fresh_test_dir("recordings_cli", name + (GetParam() ? "_mcap" : "_bag"));
    input_ = write_recording(d, GetParam());
    return d;
  }
  std::string input_;  ///< the recording, written by dir()
};

}  // namespace

TEST_P(RecordingsCli, OdometryRecoversTheMotion) {
  const std::string d = dir("odometry");
  const auto r = run_cli("odometry --plugin mars --bag " + input_ + kTopics + " --out " + d +
                         "/poses.tum --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("odometry mars: 30 scans"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("IMU samples used: "), std::string::npos) << r.output;
  expect_recovers_motion(d + "/poses.tum");
}

TEST_P(RecordingsCli, MapIsMadeFromEverySweep) {
  if (!plugin_built("mapping", "voxel_window")) GTEST_SKIP() << "voxel_window not built";
  const std::string d = dir("map");
  const auto r = run_cli("map --plugin voxel_window --odometry mars --bag " + input_ + kTopics +
                         " --out " + d + "/map --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(d + "/map/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s.at("scans_in_sequence").get<int>(), 30) << s.dump();
  EXPECT_GE(s.at("scans_mapped").get<int>(), 29) << s.dump();
  expect_recovers_motion(d + "/map/odometry.tum");
}

TEST_P(RecordingsCli, ExportSequenceWritesEverySweepAndTheImu) {
  const std::string d = dir("export");
  const auto r = run_cli("export-sequence --bag " + input_ + kTopics + " --format bin --out " + d + "/seq");
  ASSERT_EQ(r.status, 0) << r.output;
  size_t bins = 0;
  for (const auto& e : fs::directory_iterator(d + "/seq")) bins += e.path().extension() == ".bin";
  EXPECT_EQ(bins, 30u);
  std::ifstream times(d + "/seq/times.txt");
  size_t lines = 0;
  for (std::string l; std::getline(times, l);) ++lines;
  EXPECT_EQ(lines, 30u);
  EXPECT_TRUE(fs::exists(d + "/seq/imu.txt"));
  // The exported sequence runs through the folder path with its IMU file.
  const auto again = run_cli("odometry --plugin mars --scans " + d + "/seq --imu " + d + "/seq/imu.txt --out " + d +
                             "/poses.tum --quiet");
  ASSERT_EQ(again.status, 0) << again.output;
  expect_recovers_motion(d + "/poses.tum");
}

TEST_P(RecordingsCli, MissingTopicIsAnErrorNamingFileAndTopic) {
  const std::string d = dir("missing");
  const auto r = run_cli("odometry --plugin mars --bag " + input_ +
                         " --lidar-topic /velodyne_points --out " + d + "/poses.tum");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(input_ + "' has no topic '/velodyne_points'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/points ("), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(Formats, RecordingsCli, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "Mcap" : "Ros1Bag"; });
