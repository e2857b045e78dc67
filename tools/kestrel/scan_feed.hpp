#pragma once
// The scans an offline command (odometry, map, export-sequence) works
// through, each with the IMU samples stamped up to its end, as the flight
// loop hands them over. Streamed: no input is held in memory whole. Three
// inputs (scan_input.hpp picks one from the command line):
//   a scan sequence folder (folder_feed.cpp), optionally with an IMU file,
//   an Ouster pcap capture with its metadata (pcap_feed.cpp),
//   a recording made with ROS: a ROS 1 bag or an MCAP file (recording_feed.cpp).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sequence.hpp"

namespace kestrel::cli {

class ScanFeed {
 public:
  virtual ~ScanFeed() = default;
  /// The next scan, and in `imu` the samples stamped after the previous
  /// scan's end up to this one's (time order). False after the last scan.
  /// Throws std::runtime_error naming the file and the place in it.
  virtual bool next(Scan* scan, std::vector<ImuSample>* imu) = 0;
  /// Where the last scan came from, for errors: "scan file 'F'",
  /// "pcap 'F', sweep N" or "ROS 1 bag 'F', topic 'T', message N".
  virtual std::string where() const = 0;
  /// Where the IMU samples come from, for errors (", sample N" follows).
  virtual std::string imu_where() const = 0;
  /// The last scan's file name in a sequence written from it ("": numbered).
  virtual std::string file_name() const { return ""; }
  /// How many scans there are, 0 where unknown before reading them.
  virtual size_t size_hint() const = 0;
  /// The sweep period and the LiDAR extrinsic.
  virtual const scanio::SequenceMeta& meta() const = 0;
  /// The format of the scans, for a sequence written alongside.
  virtual scanio::ScanFormat format() const = 0;
  /// One line for the progress log: "12 .pcd scans in DIR", "ROS 1 bag 'F', topic 'T'".
  virtual std::string describe() const = 0;
  /// IMU samples in the input (so far, where not known before reading).
  virtual size_t imu_count() const = 0;
};

/// A scan sequence folder (sequence.hpp); it holds no IMU.
std::unique_ptr<ScanFeed> open_folder_feed(const std::string& dir, std::optional<double> period);

/// `feed`'s scans with the IMU of `imu_file` (imu_file.hpp) in place of its own.
std::unique_ptr<ScanFeed> with_imu_file(std::unique_ptr<ScanFeed> feed, const std::string& imu_file);

/// An Ouster capture: its sweeps as the `ouster` hardware plugin assembles
/// them (the first packet is t = 0) and its IMU packets. The whole capture
/// is checked once on opening (sweep count, any error), then streamed.
/// Throws std::runtime_error naming the file and the record, or saying that
/// this kestrel was built without libpcap.
std::unique_ptr<ScanFeed> open_pcap_feed(const std::string& pcap, const std::string& metadata);

/// A recording made with ROS and what to read of it.
struct RecordingInput {
  std::string file, lidar_topic, imu_topic;
  Iso3 lidar_extrinsic = Iso3::Identity();
  double max_gap = 1.0;
  double period = 0.1;
};
/// Opens the recording (checks its topics). Throws std::runtime_error naming the file.
std::unique_ptr<ScanFeed> open_recording_feed(const RecordingInput& input);

}  // namespace kestrel::cli
