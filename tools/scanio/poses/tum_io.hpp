#pragma once
// Pose files in TUM format: one line "t x y z qx qy qz qw", '#' comments.
#include <string>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::odom {

/// Reads a TUM file. Throws std::invalid_argument naming file and line for a
/// malformed line, a non-finite value, a zero quaternion or decreasing time.
std::vector<StampedPose> read_tum(const std::string& path);
/// Writes poses with 9 significant decimals. Throws std::runtime_error if the file cannot be written.
void write_tum(const std::string& path, const std::vector<StampedPose>& poses);

}  // namespace kestrel::odom
