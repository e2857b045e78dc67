#pragma once
// `kestrel export-sequence --bag FILE --lidar-topic T [--imu-topic T] --out DIR`:
// a recording's sweeps as a scan sequence folder, its IMU as DIR/imu.txt.
#include <string>

#include "scan_feed.hpp"

namespace kestrel::cli {

/// `start` and `duration` (s) count from the recording's first sweep.
/// Returns the exit status; throws std::runtime_error naming the file.
int export_recording(const RecordingInput& input, const std::string& out, scanio::ScanFormat format, double start,
                     double duration);

}  // namespace kestrel::cli
