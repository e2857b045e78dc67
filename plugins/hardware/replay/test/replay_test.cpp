// Replay: a recorded flight played back gives the odometry the same scans and
// the estimator the same IMU stream as during the flight.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "kestrel/recorder.hpp"
#include "recording_reader.hpp"
#include "replay_test_support.hpp"

namespace fs = std::filesystem;

namespace {
using kestrel::replay::testing::run;
using kestrel::replay::testing::tmpdir;

std::string pipeline(const std::string& hw) {
  return std::string("seed: 5\nplugin_paths: [") + KESTREL_TEST_PLUGIN_DIR + "]\n" + hw +
         "odometry: {plugin: truth_echo, latency: 0.02}\nmapping: {plugin: point_map}\n"
         "estimation: {plugin: passthrough}\nplanning: {plugin: straight_line, latency: 0.1}\n"
         "tracking: {plugin: follow}\ncontrol: {plugin: pd}\nrecorder: {scan_decimation: 1}\n"
         "mission:\n  max_time: 30\n  tasks:\n    - {type: takeoff}\n    - {type: goto, position: [2, 0, 1.5]}\n"
         "    - {type: land}\n";
}

// Records a flight once for all tests.
const std::string& recorded() {
  static const std::string dir = [] {
    const std::string d = tmpdir("flight");
    std::ofstream(d + "/p.yaml") << pipeline("hardware: {plugin: testbed}\n");
    EXPECT_EQ(run(d + "/p.yaml", d + "/rec"), 0);
    return d + "/rec";
  }();
  return dir;
}
}  // namespace

TEST(Replay, LoadsEveryChannelOfARecording) {
  const auto r = kestrel::replay::load_recording(recorded());
  EXPECT_GT(r.imu.size(), 200u);
  EXPECT_GT(r.scans.size(), 40u);
  EXPECT_FALSE(r.truth.empty());
  for (size_t i = 1; i < r.imu.size(); ++i) EXPECT_GT(r.imu[i].t, r.imu[i - 1].t);
}

TEST(Replay, ReplayedFlightFeedsTheSameScansToOdometry) {
  const std::string d = tmpdir("again");
  std::ofstream(d + "/p.yaml") << pipeline("hardware: {plugin: replay, params: {recording: " + recorded() + "}}\n");
  run(d + "/p.yaml", d + "/out");  // the mission cannot be flown on a replay: exit status is not the point
  const auto original = kestrel::read_scans(recorded() + "/scans.bin");
  const auto again = kestrel::read_scans(d + "/out/scans.bin");
  ASSERT_GE(again.size(), original.size() - 1);
  for (size_t i = 0; i < again.size() && i < original.size(); ++i) {
    EXPECT_EQ(again[i].seq, original[i].seq);
    EXPECT_EQ(again[i].points.size(), original[i].points.size());
  }
  std::ifstream in(d + "/out/summary.json");
  const std::string s((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(s.find("\"scans_replayed\""), std::string::npos);
}

TEST(Replay, MissingRecordingIsAClearError) {
  try {
    kestrel::replay::load_recording("/nonexistent/recording");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open flight recording '/nonexistent/recording/flight.jsonl'"),
              std::string::npos);
  }
}

// Found by the recording fuzzer: a float where an integer belongs was
// converted to int, which is undefined for 1e30.
TEST(Replay, MetaFieldsOutOfRangeNameTheField) {
  const std::string d = tmpdir("meta");
  const std::pair<std::string, std::string> cases[] = {
      {"\"scan_decimation\":1e30", "scan_decimation is not an integer in [0, 1000]"},
      {"\"scan_decimation\":-1", "scan_decimation is not an integer in [0, 1000]"},
      {"\"scan_decimation\":2.5", "scan_decimation is not an integer in [0, 1000]"},
      {"\"initial_pose\":[0,0,0,0,0,0,0]", "initial_pose: pose quaternion has zero length"},
      {"\"lidar_extrinsic\":[0,0,\"x\",1,0,0,0]", "lidar_extrinsic: pose element 2 is not a finite number"},
      {"\"lidar_extrinsic\":[0,0,0,1,0,0]", "lidar_extrinsic: a pose is 7 numbers"}};
  for (const auto& [field, message] : cases) {
    std::ofstream(d + "/flight.jsonl") << "{\"t\":0,\"ch\":\"meta\"," << field << "}\n";
    try {
      kestrel::replay::load_recording(d);
      ADD_FAILURE() << field << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("flight.jsonl:1: " + message), std::string::npos) << e.what();
    }
  }
}

TEST(Replay, MalformedLineNamesFileAndLine) {
  const std::string d = tmpdir("bad");
  std::ofstream(d + "/flight.jsonl") << "{\"t\":0,\"ch\":\"meta\"}\nnot json\n{\"t\":1,\"ch\":\"imu\"}\n";
  try {
    kestrel::replay::load_recording(d);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("flight.jsonl:2: malformed line"), std::string::npos) << e.what();
  }
}
