// Built where librosbag-dev was not found (tools/setup.sh installs it).
#include <stdexcept>

#include "recording_files.hpp"

namespace kestrel::recordings {

std::unique_ptr<SensorSource> open_ros1_bag_source(const std::string& path, const SourceOptions&) {
  throw std::runtime_error("'" + path + "' is a ROS 1 bag, and this Kestrel was built without librosbag "
                           "(install librosbag-dev and libsensor-msgs-dev, as tools/setup.sh does, and configure again)");
}

}  // namespace kestrel::recordings
