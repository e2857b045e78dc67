#pragma once
// A plain IMU file, for running a recording's IMU with its scans
// (`kestrel odometry --imu FILE`): one sample per line,
//   t gx gy gz ax ay az [qx qy qz qw]
// t in seconds on the scans' clock (the stamps of times.txt or of the
// points), the gyro's rate in rad/s and the accelerometer's specific force
// in m/s^2 (+g up at rest), both in the IMU's body frame (base_link), and
// optionally the flight controller's fused attitude (body to world). Numbers
// are separated by spaces, tabs or commas; lines starting with '#' and empty
// lines are skipped. Times must not go back.
#include <string>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::scanio {

/// Throws std::runtime_error naming the file and the line for anything malformed.
std::vector<ImuSample> read_imu_file(const std::string& path);

/// Writes samples in the same format (with the attitude where a sample has one).
void write_imu_file(const std::string& path, const std::vector<ImuSample>& samples);

}  // namespace kestrel::scanio
