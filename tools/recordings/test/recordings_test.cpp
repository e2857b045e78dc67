// Reading recordings made with ROS: the point layouts of the drivers, the
// azimuth fallback in either sense of rotation, ROS 1 bags written by
// librosbag and MCAP files written by @mcap/core, and each bad input's error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"
#include "kestrel/telemetry/mcap_writer.hpp"
#include "azimuth_times.hpp"
#include "mcap_reader.hpp"
#include "point_cloud.hpp"
#include "sensor_source.hpp"
#include "synthetic_recording.hpp"

namespace fs = std::filesystem;
using namespace kestrel;
using kestrel::testing::make_recording;
using kestrel::testing::RecordingSpec;
using kestrel::testing::SyntheticRecording;
using kestrel::testing::TimeLayout;

namespace {

constexpr const char* kLidar = "/os_cloud_node/points";
constexpr const char* kImu = "/os_cloud_node/imu";

std::string test_dir(const std::string& name) { return kestrel::testing::fresh_test_dir("recordings", name); }

struct Read {
  std::vector<Scan> scans;
  std::vector<ImuSample> imu;
  std::vector<double> times;  ///< every event's, in the order given
  std::vector<std::string> warnings;
};

Read read_all(const std::string& path, const std::string& imu_topic = kImu) {
  recordings::SourceOptions o;
  o.lidar_topic = kLidar;
  o.imu_topic = imu_topic;
  auto src = recordings::open_sensor_source(path, o);
  Read r;
  recordings::SensorEvent e;
  while (src->next(&e)) {
    r.times.push_back(e.time());
    if (e.kind == recordings::SensorEvent::Kind::Scan) r.scans.push_back(e.scan);
    else r.imu.push_back(e.imu);
  }
  r.warnings = src->take_warnings();
  return r;
}

// The error text of reading the whole file, "" if it reads.
std::string read_error(const std::string& path, const std::string& imu_topic = kImu) {
  try {
    read_all(path, imu_topic);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

enum class Format { Bag, McapNone, McapLz4 };

// Writes `rec` in one of the formats; skips the test where its writer is missing.
std::string write(const SyntheticRecording& rec, Format f, const std::string& dir, const std::string& imu_topic = kImu) {
  if (f == Format::Bag) {
    const std::string path = dir + "/rec.bag";
    if (!kestrel::testing::write_ros1_bag(path, rec, kLidar, imu_topic)) return "";
    return path;
  }
  const std::string path = dir + "/rec.mcap";
  const std::string err =
      kestrel::testing::write_ros2_mcap(path, rec, kLidar, imu_topic, f == Format::McapLz4 ? "lz4" : "none");
  EXPECT_EQ(err, "");
  return path;
}

void expect_times(const recordings::CloudConversion& c, const kestrel::testing::CloudRecord& truth, double tol) {
  ASSERT_EQ(c.scan.points.size(), truth.times.size());
  EXPECT_NEAR(c.scan.stamp, truth.stamp, 1e-6);
  for (size_t i = 0; i < truth.times.size(); ++i)
    ASSERT_NEAR(c.scan.points[i].time, truth.times[i], tol) << "point " << i;
}

}  // namespace

TEST(RecordingPointLayouts, EachDriversTimeFieldGivesThePointTimes) {
  for (TimeLayout l : {TimeLayout::OusterT, TimeLayout::VelodyneTime, TimeLayout::HesaiTimestamp,
                       TimeLayout::LivoxTimestampNs}) {
    RecordingSpec s;
    s.layout = l;
    s.scans = 1;
    const SyntheticRecording rec = make_recording(s);
    const recordings::CloudConversion c = recordings::cloud_to_scan(rec.clouds[0].msg, 0.1);
    SCOPED_TRACE(recordings::to_string(c.times));
    EXPECT_NE(c.times, recordings::PointTimes::Azimuth);
    // Absolute float64 stamps near 1.7e9 s (or ns) hold about a microsecond.
    expect_times(c, rec.clouds[0], 2e-6);
    EXPECT_NEAR(c.scan.period, 0.1, 1e-6);
    EXPECT_FLOAT_EQ(c.scan.points[5].intensity, 15.f);  // ring 5 of the first column
  }
}

TEST(RecordingPointLayouts, NegativeTimesBeforeAnEndStampCountFromTheSweepsStart) {
  RecordingSpec s;
  s.layout = TimeLayout::VelodyneTime;
  s.scans = 1;
  s.stamp_at_end = true;
  const SyntheticRecording rec = make_recording(s);
  const recordings::CloudConversion c = recordings::cloud_to_scan(rec.clouds[0].msg, 0.1);
  EXPECT_NEAR(c.scan.stamp, s.t0, 1e-6);  // the header says t0 + 0.1
  for (size_t i = 0; i < rec.clouds[0].times.size(); ++i)
    ASSERT_NEAR(c.scan.points[i].time, rec.clouds[0].times[i], 1e-6) << "point " << i;
}

TEST(RecordingPointLayouts, AzimuthFallbackFollowsEitherSenseOfRotation) {
  for (bool clockwise : {false, true})
    for (bool organised : {false, true}) {
      RecordingSpec s;
      s.layout = TimeLayout::None;
      s.scans = 1;
      s.clockwise = clockwise;
      s.organised = organised;
      const SyntheticRecording rec = make_recording(s);
      const recordings::CloudConversion c = recordings::cloud_to_scan(rec.clouds[0].msg, 0.1);
      SCOPED_TRACE(std::string(clockwise ? "clockwise" : "counter-clockwise") + (organised ? ", organised" : ""));
      EXPECT_EQ(c.times, recordings::PointTimes::Azimuth);
      EXPECT_EQ(c.rotation_note.rfind(clockwise ? "clockwise" : "counter-clockwise", 0), 0u) << c.rotation_note;
      // The head moves a little while it turns: a column's azimuth in the
      // LiDAR frame is off by the yaw turned so far (0.3 rad/s), at most a
      // column or two.
      expect_times(c, rec.clouds[0], 2.5 * 0.1 / s.columns);
    }
}

TEST(RecordingPointLayouts, TheWrongSenseWouldPutTheSweepBackwards) {
  // The check the fallback relies on: read the other way round, a
  // counter-clockwise sweep's times would run from the end to the start.
  RecordingSpec s;
  s.layout = TimeLayout::None;
  s.scans = 1;
  const SyntheticRecording rec = make_recording(s);
  recordings::CloudConversion c = recordings::cloud_to_scan(rec.clouds[0].msg, 0.1);
  std::vector<LidarPoint> pts = c.scan.points;
  recordings::times_from_azimuth(&pts, recordings::Rotation::Clockwise, 0.1);
  EXPECT_NEAR(pts[16 * 270].time, 0.025, 1e-3);  // three quarters of a turn in reads as one quarter
  EXPECT_NEAR(c.scan.points[16 * 270].time, 0.075, 1e-3);
}

TEST(RecordingPointLayouts, CloudWithoutFloatXyzIsAnUnknownLayout) {
  RecordingSpec s;
  s.scans = 1;
  s.drop_z = true;
  const SyntheticRecording rec = make_recording(s);
  try {
    recordings::cloud_to_scan(rec.clouds[0].msg, 0.1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown point layout: no float32 or float64 field 'z'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("t:uint32@20"), std::string::npos) << e.what();
  }
}

TEST(RecordingPointLayouts, DataShorterThanItsRowsIsAnError) {
  RecordingSpec s;
  s.scans = 1;
  SyntheticRecording rec = make_recording(s);
  rec.clouds[0].msg.data_size -= 1;
  EXPECT_THROW(recordings::cloud_to_scan(rec.clouds[0].msg, 0.1), std::invalid_argument);
}

class RecordingFiles : public ::testing::TestWithParam<Format> {
 protected:
  std::string dir_ = test_dir(std::string("files_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::string make(const RecordingSpec& s, const std::string& imu_topic = kImu) {
    const std::string p = write(make_recording(s), GetParam(), dir_, imu_topic);
    if (p.empty()) ADD_FAILURE() << "no writer";
    return p;
  }
  void SetUp() override {
#ifndef KESTREL_TEST_ROSBAG
    if (GetParam() == Format::Bag) GTEST_SKIP() << "built without librosbag";
#endif
  }
};

TEST_P(RecordingFiles, ReadsScansAndImuInTimeOrder) {
  RecordingSpec s;
  const std::string path = make(s);
  const Read r = read_all(path);
  ASSERT_EQ(r.scans.size(), 20u);
  EXPECT_GT(r.imu.size(), 400u);
  for (size_t i = 1; i < r.times.size(); ++i) ASSERT_GE(r.times[i], r.times[i - 1]) << "event " << i;
  for (size_t k = 0; k < r.scans.size(); ++k) {
    EXPECT_NEAR(r.scans[k].stamp, s.t0 + 0.1 * k, 1e-6);
    EXPECT_EQ(r.scans[k].points.size(), 360u * 16u);
    EXPECT_EQ(r.scans[k].seq, k);
  }
  EXPECT_NEAR(r.scans[3].points[100].time, 0.1 * (100 / 16) / 360.0, 1e-6);
  for (const ImuSample& m : r.imu) {
    EXPECT_FALSE(m.has_orientation);  // covariance[0] = -1
    EXPECT_NEAR(m.angular_velocity.z(), 0.3, 1e-12);
    EXPECT_NEAR(m.specific_force.z(), 9.81, 1e-12);
  }
  EXPECT_TRUE(r.warnings.empty());
}

TEST_P(RecordingFiles, ScansAloneWithoutAnImuTopic) {
  RecordingSpec s;
  s.imu_rate = 0;
  const Read r = read_all(make(s, ""), "");
  EXPECT_EQ(r.scans.size(), 20u);
  EXPECT_TRUE(r.imu.empty());
}

TEST_P(RecordingFiles, CloudsWithoutTimesGetThemFromTheAzimuthWithAWarning) {
  RecordingSpec s;
  s.layout = TimeLayout::None;
  s.clockwise = true;
  const Read r = read_all(make(s));
  ASSERT_EQ(r.scans.size(), 20u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("no per-point time field"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("clockwise seen from above"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find(kLidar), std::string::npos) << r.warnings[0];
  EXPECT_NEAR(r.scans[0].points[16 * 180].time, 0.05, 1e-3);
}

TEST_P(RecordingFiles, MissingTopicNamesTheFileAndListsTheTopics) {
  const std::string path = make(RecordingSpec());
  const std::string err = read_error(path, "/imu/data");
  EXPECT_NE(err.find("'" + path + "' has no topic '/imu/data'"), std::string::npos) << err;
  EXPECT_NE(err.find(kLidar), std::string::npos) << err;
  EXPECT_NE(err.find(std::string(kImu) + " (sensor_msgs/"), std::string::npos) << err;
}

TEST_P(RecordingFiles, ATopicOfAnotherTypeIsAnError) {
  const std::string path = make(RecordingSpec());
  recordings::SourceOptions o;
  o.lidar_topic = kImu;  // swapped
  o.imu_topic = kLidar;
  try {
    recordings::open_sensor_source(path, o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("topic '" + std::string(kImu) + "' carries sensor_msgs/"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("not sensor_msgs/"), std::string::npos) << e.what();
  }
}

TEST_P(RecordingFiles, UnknownPointLayoutNamesTheFileAndTopic) {
  RecordingSpec s;
  s.drop_z = true;
  const std::string path = make(s);
  const std::string err = read_error(path);
  EXPECT_NE(err.find("'" + path + "', topic '" + kLidar + "', message 1: unknown point layout"), std::string::npos)
      << err;
}

TEST_P(RecordingFiles, StampsGoingBackwardsAreAnError) {
  RecordingSpec s;
  s.backwards_at = 7;
  const std::string path = make(s);
  const std::string err = read_error(path);
  EXPECT_NE(err.find("topic '" + std::string(kLidar) + "', message 8: header stamp"), std::string::npos) << err;
  EXPECT_NE(err.find("the stamps go backwards"), std::string::npos) << err;
}

TEST_P(RecordingFiles, StampsJumpingAheadAreAnError) {
  RecordingSpec s;
  s.jump_at = 5;
  s.imu_rate = 0;
  const std::string err = read_error(make(s, ""), "");
  EXPECT_NE(err.find("message 6: header stamp"), std::string::npos) << err;
  EXPECT_NE(err.find("jump by more than the allowed 1 s"), std::string::npos) << err;
}

TEST_P(RecordingFiles, TruncatedFileIsAnErrorNamingIt) {
  const std::string path = make(RecordingSpec());
  fs::resize_file(path, fs::file_size(path) / 2);
  const std::string err = read_error(path);
  EXPECT_NE(err.find(path), std::string::npos) << err;
  EXPECT_TRUE(err.find("truncated") != std::string::npos || err.find("cannot be read") != std::string::npos) << err;
}

TEST_P(RecordingFiles, ImuOnAnotherClockIsAnError) {
  // A free-running LiDAR (stamps from its boot) with a host-stamped IMU.
  RecordingSpec s;
  SyntheticRecording rec = make_recording(s);
  for (auto& m : rec.imu) m.stamp -= 1000;
  const std::string path = write(rec, GetParam(), dir_);
  const std::string err = read_error(path);
  EXPECT_NE(err.find("do not stamp on one clock"), std::string::npos) << err;
}

INSTANTIATE_TEST_SUITE_P(Formats, RecordingFiles, ::testing::Values(Format::Bag, Format::McapNone, Format::McapLz4),
                         [](const ::testing::TestParamInfo<Format>& i) {
                           return i.param == Format::Bag ? "Ros1Bag" : i.param == Format::McapNone ? "Mcap" : "McapLz4";
                         });

TEST(McapReader, ReadsTheZstdChunksOfKestrelsOwnWriter) {
  const std::string path = test_dir("zstd") + "/log.mcap";
  {
    telemetry::McapWriter w(path, telemetry::McapCompression::Zstd, 4096);
    const uint16_t ch = w.add_json_channel("/numbers", "n", "{}");
    for (int i = 0; i < 2000; ++i) w.write(ch, 1000 + i, "{\"n\":" + std::to_string(i) + "}");
    w.close();
  }
  recordings::McapReader r(path);
  recordings::McapMessage m;
  int n = 0;
  while (r.next(&m)) {
    ASSERT_EQ(std::string(reinterpret_cast<const char*>(m.data), m.size), "{\"n\":" + std::to_string(n) + "}");
    ++n;
  }
  EXPECT_EQ(n, 2000);
  const recordings::McapDefinitions defs = r.all_definitions();  // from the summary
  ASSERT_EQ(defs.channels.size(), 1u);
  EXPECT_EQ(defs.channels.begin()->second.topic, "/numbers");
}

TEST(McapReader, AChunkCompressionItLacksIsNamed) {
  RecordingSpec s;
  s.scans = 2;
  const std::string path = test_dir("bz2") + "/rec.mcap";
  ASSERT_EQ(kestrel::testing::write_ros2_mcap(path, make_recording(s), kLidar, kImu, "bz2"), "");
  const std::string err = read_error(path);
  EXPECT_NE(err.find("MCAP file '" + path + "', byte "), std::string::npos) << err;
  EXPECT_NE(err.find("chunk compression 'bz2' is not supported (only none, zstd and lz4)"), std::string::npos) << err;
}

TEST(McapReader, AFileThatIsNoRecordingSaysSo) {
  const std::string path = test_dir("not") + "/x.mcap";
  std::ofstream(path) << "hello, world";
  recordings::SourceOptions o;
  o.lidar_topic = kLidar;
  try {
    recordings::open_sensor_source(path, o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("neither a ROS 1 bag"), std::string::npos) << e.what();
  }
}
