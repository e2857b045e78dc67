#pragma once
// `kestrel export-sequence (--scans DIR | --pcap FILE --metadata FILE | --bag FILE ...) --out DIR`:
// any ScanFeed written out as a scan sequence, with the IMU it holds as
// DIR/imu.txt (the --imu format of kestrel odometry).
#include <string>

#include "scan_feed.hpp"

namespace kestrel::cli {

/// Writes the sweeps within [start, start + duration] s of the first
/// sweep's stamp, and the IMU samples over them. Returns the exit status;
/// throws std::runtime_error naming the input.
int export_feed(ScanFeed& feed, const std::string& out, scanio::ScanFormat format, double start, double duration);

}  // namespace kestrel::cli
