#pragma once
// A sensor_msgs/PointCloud2 as both ROS generations define it (the ROS 1
// bag's and the ROS 2 CDR message carry the same fields), and its
// conversion to a kestrel::Scan with per-point times.
//
// Per-point time fields recognised, by name (the drivers' layouts):
//   t          uint32, ns after the header stamp        (Ouster's ouster-ros)
//   time       float32, s after the header stamp        (Velodyne's velodyne_pointcloud; also
//              float64 where a driver writes that)
//   timestamp  float64, absolute: s since the epoch, or ns if above 1e12
//              (Hesai's HesaiLidar driver writes s, Livox's livox_ros_driver2 ns)
// A cloud with none of them gets times from its azimuth (azimuth_times.hpp).
// intensity (or reflectivity) and ring are optional.
#include <cstdint>
#include <string>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::recordings {

/// sensor_msgs/PointField: datatype as the message defines it (1 INT8 ... 8 FLOAT64).
struct PointField {
  std::string name;
  uint32_t offset = 0;
  uint8_t datatype = 0;
  uint32_t count = 1;
};

struct PointCloudMessage {
  double stamp = 0;  ///< header stamp, s
  uint32_t height = 0, width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  uint32_t point_step = 0, row_step = 0;
  const uint8_t* data = nullptr;  ///< row_step * height bytes, owned by the caller
  size_t data_size = 0;
};

/// How the points got their times (for the caller's one warning).
enum class PointTimes { RelativeNs, RelativeSeconds, Absolute, Azimuth };
const char* to_string(PointTimes t);

struct CloudConversion {
  Scan scan;
  PointTimes times = PointTimes::Azimuth;
  size_t dropped = 0;          ///< returns without a range (NaN or at the origin)
  std::string rotation_note;   ///< with azimuth times: the sense of rotation found
};

/// The scan of one cloud. Scan::stamp is the earliest point's time, the
/// points' times count from there; Scan::period is `sweep_period`, or the
/// points' span where that is longer. Throws std::invalid_argument naming
/// the field for a layout it cannot read: no float x/y/z, a field past the
/// point's end, data shorter than the rows, an unknown datatype.
CloudConversion cloud_to_scan(const PointCloudMessage& cloud, double sweep_period);

}  // namespace kestrel::recordings
