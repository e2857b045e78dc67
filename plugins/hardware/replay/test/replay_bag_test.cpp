// Replay flies the executive on a recording made with ROS: a ROS 1 bag
// (written with librosbag's writer) or an MCAP file (with @mcap/core) of a
// LiDAR moving through a synthetic room.
// The odometry runs on its sweeps, the estimator gets its IMU, the planner
// plans and the controller commands, and the commands go nowhere.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "replay_test_support.hpp"
#include "synthetic_recording.hpp"

namespace fs = std::filesystem;

namespace {
using kestrel::replay::testing::run;
using kestrel::replay::testing::tmpdir;

bool built(const std::string& file) { return fs::exists(std::string(KESTREL_PLUGIN_DIR) + "/" + file); }


// Flies the pipeline on `file` (in `d`), checks that every slot ran on its data.
void fly_on(const std::string& d, const std::string& file, const std::string& source) {
  std::ofstream(d + "/p.yaml")
      << "seed: 5\nplugin_paths: [" << KESTREL_TEST_PLUGIN_DIR << ", " << KESTREL_PLUGIN_DIR << "]\n"
      << "hardware: {plugin: replay, params: {bag: " << file << ", lidar_topic: /points, imu_topic: /imu,"
         " lidar_extrinsic: [0, 0, 0, 1, 0, 0, 0]}}\n"
         "odometry: {plugin: mars}\nmapping: {plugin: point_map}\nestimation: {plugin: passthrough}\n"
         "planning: {plugin: straight_line, latency: 0.1}\ntracking: {plugin: follow}\ncontrol: {plugin: pd}\n"
         "recorder: {scan_decimation: 1}\n"
         "mission:\n  max_time: 30\n  tasks:\n    - {type: goto, position: [4, 0, 0]}\n";
  run(d + "/p.yaml", d + "/out");  // the recorded vehicle flies its own path: the mission's outcome is not the point
  std::ifstream sum(d + "/out/summary.json");
  ASSERT_TRUE(sum) << "no summary; log in " << d << "/out.log";
  const nlohmann::json s = nlohmann::json::parse(sum);
  const nlohmann::json& hw = s["modules"]["hardware"];
  EXPECT_EQ(hw.value("scans_replayed", 0), 40) << hw.dump();
  EXPECT_GT(hw.value("imu_replayed", 0), 700) << hw.dump();
  EXPECT_NE(hw.value("source", "").find(source), std::string::npos) << hw.dump();
  // Every slot ran on the recording's data.
  std::map<std::string, int> channels;
  std::ifstream log(d + "/out/flight.jsonl");
  for (std::string line; std::getline(log, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.contains("ch")) ++channels[j["ch"].get<std::string>()];
  }
  EXPECT_GE(channels["odometry"], 35);
  EXPECT_GT(channels["imu"], 0);
  EXPECT_GT(channels["plan"], 0);
  EXPECT_GT(channels["command"], 0);
  EXPECT_EQ(channels["truth"], 0);  // a real recording has none
}

kestrel::testing::SyntheticRecording recording() {
  kestrel::testing::RecordingSpec spec;
  spec.scans = 40;
  return kestrel::testing::make_recording(spec);
}
}  // namespace

TEST(ReplayBag, FliesTheExecutiveOnARos1Bag) {
#ifndef KESTREL_TEST_ROSBAG
  GTEST_SKIP() << "built without librosbag";
#endif
  if (!built("libkestrel_odometry_mars.so")) GTEST_SKIP() << "mars not built";
  const std::string d = tmpdir("bag-fly");
  ASSERT_TRUE(kestrel::testing::write_ros1_bag(d + "/flight.bag", recording(), "/points", "/imu"));
  fly_on(d, "flight.bag", "ROS 1 bag");
}

TEST(ReplayBag, FliesTheExecutiveOnAnMcapFile) {
  if (!built("libkestrel_odometry_mars.so")) GTEST_SKIP() << "mars not built";
  const std::string d = tmpdir("mcap-fly");
  ASSERT_EQ(kestrel::testing::write_ros2_mcap(d + "/flight.mcap", recording(), "/points", "/imu", "lz4"), "");
  fly_on(d, "flight.mcap", "MCAP file");
}

TEST(ReplayBag, BagAndRecordingTogetherAreAnError) {
  const std::string d = tmpdir("bag-both");
  std::ofstream(d + "/p.yaml")
      << "seed: 5\nplugin_paths: [" << KESTREL_TEST_PLUGIN_DIR << "]\n"
      << "hardware: {plugin: replay, params: {bag: x.bag, recording: rec, lidar_topic: /points}}\n"
         "odometry: {plugin: truth_echo}\nmapping: {plugin: point_map}\nestimation: {plugin: passthrough}\n"
         "planning: {plugin: straight_line}\ntracking: {plugin: follow}\ncontrol: {plugin: pd}\n"
         "mission:\n  max_time: 5\n  tasks:\n    - {type: takeoff}\n";
  EXPECT_NE(run(d + "/p.yaml", d + "/out"), 0);
  std::ifstream in(d + "/out.log");
  const std::string s((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(s.find("set exactly one of 'recording'"), std::string::npos) << s;
}
