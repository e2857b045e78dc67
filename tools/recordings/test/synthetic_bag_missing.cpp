// Built without librosbag: no ROS 1 bag can be written (the bag tests skip).
#include "synthetic_recording.hpp"

namespace kestrel::testing {

bool write_ros1_bag(const std::string&, const SyntheticRecording&, const std::string&, const std::string&) {
  return false;
}

}  // namespace kestrel::testing
