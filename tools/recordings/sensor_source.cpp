#include "sensor_source.hpp"

#include <cstring>
#include <fstream>
#include <stdexcept>

#include "kestrel/telemetry/mcap_format.hpp"
#include "recording_files.hpp"

namespace kestrel::recordings {

std::unique_ptr<SensorSource> open_sensor_source(const std::string& path, const SourceOptions& options) {
  if (options.lidar_topic.empty()) throw std::invalid_argument("recording '" + path + "': no LiDAR topic given");
  if (!(options.sweep_period > 0) || !(options.max_gap > 0))
    throw std::invalid_argument("recording '" + path + "': the sweep period and the largest gap must be positive");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open recording '" + path + "'");
  char head[13] = {};
  in.read(head, sizeof head);
  const std::string start(head, static_cast<size_t>(in.gcount()));
  if (start.size() >= 8 && std::memcmp(start.data(), mcap::kMagic, mcap::kMagicSize) == 0)
    return open_mcap_source(path, options);
  if (start.rfind("#ROSBAG V2.0\n", 0) == 0) return open_ros1_bag_source(path, options);
  if (start.rfind("#ROSBAG V", 0) == 0)
    throw std::runtime_error("'" + path + "' is a ROS bag of a version other than 2.0: only ROS 1 bags (V2.0) are read");
  throw std::runtime_error("'" + path + "' is neither a ROS 1 bag (#ROSBAG V2.0) nor an MCAP file (\\x89MCAP0\\r\\n); "
                           "a ROS 2 bag folder's .db3 (SQLite) is not read: convert it with `ros2 bag convert` to MCAP");
}

}  // namespace kestrel::recordings
