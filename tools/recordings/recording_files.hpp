#pragma once
// The file formats behind open_sensor_source(), one source each.
#include "sensor_source.hpp"

namespace kestrel::recordings {

std::unique_ptr<SensorSource> open_mcap_source(const std::string& path, const SourceOptions& options);
/// Throws std::runtime_error where Kestrel was built without librosbag.
std::unique_ptr<SensorSource> open_ros1_bag_source(const std::string& path, const SourceOptions& options);

}  // namespace kestrel::recordings
