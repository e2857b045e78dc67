#pragma once
// Pose files in KITTI format: one pose per line, the first three rows of the
// 4x4 matrix, row-major: "r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz".
// The file has no time stamps: the n-th row belongs to the n-th scan.
#include <string>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::odom {

/// Reads a KITTI file. Throws std::invalid_argument naming file and line for a
/// malformed line, a non-finite value or a matrix that is not a rotation.
std::vector<Pose> read_kitti(const std::string& path);
/// Writes poses with 9 decimals. Throws std::runtime_error if the file cannot be written.
void write_kitti(const std::string& path, const std::vector<Pose>& poses);

}  // namespace kestrel::odom
