#pragma once
// The input options the offline commands (odometry, map, export-sequence)
// share, and the ScanFeed (scan_feed.hpp) they name:
//   --scans DIR                            a scan sequence folder
//   --pcap FILE --metadata FILE            an Ouster capture
//   --bag FILE --lidar-topic T [--imu-topic T] [--lidar-extrinsic "x y z qw qx qy qz"] [--max-gap S]
//                                          a ROS 1 bag or a ROS 2 MCAP file
// A new kind of input adds its options here and a ScanFeed.
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "scan_feed.hpp"

namespace kestrel::cli {

struct ScanInput {
  std::string scans;     ///< --scans DIR
  std::string pcap;      ///< --pcap FILE
  std::string metadata;  ///< --metadata FILE (the sensor's, with --pcap)
  std::optional<RecordingInput> recording;  ///< --bag FILE and its topics
  bool given() const { return !scans.empty() || !pcap.empty() || recording; }
  /// The input as the user named it (a folder or a file).
  const std::string& path() const;
};

/// Takes the options out of `args`. Throws std::invalid_argument for a
/// recording's options without --bag, --bag without --lidar-topic, a
/// malformed --lidar-extrinsic or --max-gap.
ScanInput take_scan_input(Args& args);

/// Opens the one input the options name, with `imu_file` (if not empty) in
/// place of its IMU; `period` overrides a folder's and sets a recording's.
/// Throws std::invalid_argument for a contradictory set (two inputs,
/// --pcap without --metadata, --period with a capture, --imu with a
/// recording) and std::runtime_error naming an unreadable file.
std::unique_ptr<ScanFeed> open_scan_feed(const ScanInput& input, std::optional<double> period,
                                         const std::string& imu_file = "");

}  // namespace kestrel::cli
