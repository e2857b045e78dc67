#pragma once
// sensor_msgs/msg/PointCloud2 and sensor_msgs/msg/Imu from their CDR bytes
// (field order as the .msg files of ROS 2's common_interfaces define them).
#include <cstdint>

#include "imu_message.hpp"
#include "point_cloud.hpp"

namespace kestrel::recordings {

/// `cloud.data` points into `data`. Throws std::invalid_argument naming what
/// is cut short or malformed.
PointCloudMessage decode_point_cloud2(const uint8_t* data, size_t size);
ImuMessage decode_imu(const uint8_t* data, size_t size);

}  // namespace kestrel::recordings
