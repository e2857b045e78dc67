#pragma once
// A recording's LiDAR sweeps and IMU samples, in time order, for the offline
// tools and the replay plugin, whatever file they come from: a ROS 1 bag
// (ros1_bag_reader.cpp) or a ROS 2 MCAP file (mcap_source.cpp), told apart by
// their first bytes.
//
// Time: every stamp is the message's header stamp, i.e. the sensor's clock,
// never the time the recorder received the message. A PTP-synchronised sensor
// stamps in the host's (UTC) time; a free-running one counts from its own
// boot. Either works as long as the LiDAR and the IMU stamp on one clock; a
// recording whose two topics start more than kClockMismatch apart is not, and
// is an error, as are stamps that go backwards on a topic or jump forward by
// more than the allowed gap.
#include <memory>
#include <string>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::recordings {

struct SourceOptions {
  std::string lidar_topic;  ///< required
  std::string imu_topic;    ///< empty: scans only
  double sweep_period = 0.1;  ///< s; the sweep's duration where points span less (or carry no time)
  double max_gap = 1.0;       ///< s; a longer step between two stamps of one topic is an error
};

/// Two topics whose first stamps are further apart are not on one clock.
constexpr double kClockMismatch = 30.0;

/// One event of a recording: a sweep (available at its end) or an IMU sample.
struct SensorEvent {
  enum class Kind { Scan, Imu } kind = Kind::Scan;
  Scan scan;
  ImuSample imu;
  size_t index = 0;  ///< the message's number on its topic, from 1, for messages
  double time() const { return kind == Kind::Scan ? scan.end_time() : imu.t; }
};

class SensorSource {
 public:
  virtual ~SensorSource() = default;
  /// The next event in time order (sweeps by their end time); false at the
  /// end. Throws std::runtime_error naming the file and the topic.
  virtual bool next(SensorEvent* event) = 0;
  /// "ROS 1 bag 'F'" or "MCAP file 'F'".
  virtual std::string describe() const = 0;
  /// Warnings collected so far (each said once: the azimuth fallback, dropped returns).
  virtual std::vector<std::string> take_warnings() = 0;
};

/// Opens `path` by its magic (ROS 1 bag "#ROSBAG V2.0", MCAP "\x89MCAP0\r\n")
/// and checks that the topics exist with the right message types. Throws
/// std::runtime_error naming the file: unreadable, not a recording, a
/// missing topic (listing those there are), a type other than
/// sensor_msgs PointCloud2 / Imu, ROS 1 bags where Kestrel was built without
/// librosbag.
std::unique_ptr<SensorSource> open_sensor_source(const std::string& path, const SourceOptions& options);

}  // namespace kestrel::recordings
