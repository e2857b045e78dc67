#pragma once
// A recording the tests write themselves: a LiDAR moving through the box
// room of tools/scanio/test (constant velocity, constant yaw rate), each
// point measured from the pose at its own firing time, with the IMU that
// motion gives; written as a ROS 1 bag with librosbag's own writer or as a
// ROS 2 MCAP file with @mcap/core (tests/js/write_ros2_mcap.js).
#include <string>
#include <vector>

#include "kestrel/types.hpp"
#include "point_cloud.hpp"

namespace kestrel::testing {

/// The per-point time layouts of the drivers (point_cloud.hpp), and none.
enum class TimeLayout { OusterT, VelodyneTime, HesaiTimestamp, LivoxTimestampNs, None };

struct RecordingSpec {
  TimeLayout layout = TimeLayout::OusterT;
  int scans = 20;
  double t0 = 1.7e9;      ///< first sweep's start, s (a PTP-synchronised sensor's UTC)
  double period = 0.1;
  Vec3 start = Vec3(-2.0, -1.0, 1.5);
  Vec3 velocity = Vec3(0.5, 0.2, 0.0);  ///< m/s, in the room
  double yaw_rate = 0.3;                ///< rad/s
  double imu_rate = 200;                ///< Hz; 0: no IMU
  bool clockwise = false;               ///< the head's sense of rotation seen from above
  bool organised = false;               ///< Ouster's rows of beams, else Velodyne's column order
  bool drop_z = false;                  ///< a layout without z: unreadable
  bool stamp_at_end = false;            ///< the header stamps the sweep's end (Velodyne's time then < 0)
  int backwards_at = -1;                ///< this cloud's stamp 0.5 s before the previous one's
  int jump_at = -1;                     ///< this cloud and the later ones 5 s late
  int columns = 360, rings = 16;
};

struct CloudRecord {
  double stamp = 0;           ///< header stamp
  double received = 0;        ///< when the recorder got it (file order)
  recordings::PointCloudMessage msg;  ///< data points into `data`
  std::vector<uint8_t> data;
  std::vector<double> times;  ///< each point's true time after the sweep's start, in order
};

struct ImuRecord {
  double stamp = 0, received = 0;
  Vec3 gyro, accel;
};

struct SyntheticRecording {
  RecordingSpec spec;
  std::vector<CloudRecord> clouds;
  std::vector<ImuRecord> imu;
  Iso3 pose_at(double t) const;  ///< the LiDAR in the room at time t
};

SyntheticRecording make_recording(const RecordingSpec& spec);

/// librosbag's rosbag::Bag writer; false where Kestrel was built without it.
bool write_ros1_bag(const std::string& path, const SyntheticRecording& rec, const std::string& lidar_topic,
                    const std::string& imu_topic);

/// Through tests/js/write_ros2_mcap.js ("none" or "lz4"). Returns the
/// script's output on failure, "" on success.
std::string write_ros2_mcap(const std::string& path, const SyntheticRecording& rec, const std::string& lidar_topic,
                            const std::string& imu_topic, const std::string& compression = "none");

}  // namespace kestrel::testing
