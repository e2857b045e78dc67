#pragma once
// `kestrel export-sequence --pcap FILE --metadata FILE --out DIR`: any
// ScanSource written out as a scan sequence, with the IMU it holds as
// DIR/imu.txt (the --imu format of kestrel odometry).
#include <string>

#include "scan_source.hpp"

namespace kestrel::cli {

/// Writes the sweeps stamped in [start, start + duration]; returns 0.
int export_scan_source(scanio::ScanSource& source, const std::string& out, scanio::ScanFormat format, double start,
                       double duration);

}  // namespace kestrel::cli
