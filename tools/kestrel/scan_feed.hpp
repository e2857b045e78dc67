#pragma once
// The scans an offline command (odometry, map) works through, each with the
// IMU samples stamped up to its end, as the flight loop hands them over:
// from a scan sequence folder (with an optional IMU file) or from a
// recording (a ROS 1 bag or an MCAP file, recording_feed.cpp).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sequence.hpp"

namespace kestrel::cli {

class ScanFeed {
 public:
  virtual ~ScanFeed() = default;
  /// The next scan, and in `imu` the samples stamped after the previous
  /// scan's end up to this one's (time order). False after the last scan.
  virtual bool next(Scan* scan, std::vector<ImuSample>* imu) = 0;
  /// Where the last scan came from, for errors: "scan file 'F'" or
  /// "ROS 1 bag 'F', topic 'T', message N".
  virtual std::string where() const = 0;
  /// The last scan's name: its file, or "message N of topic T".
  virtual std::string label() const = 0;
  /// Where the IMU samples come from, for errors.
  virtual std::string imu_where() const = 0;
  /// The last scan's file name in a sequence written from it ("": numbered).
  virtual std::string file_name() const { return ""; }
  /// How many scans there are, 0 where unknown before reading them.
  virtual size_t size_hint() const = 0;
  /// The sweep period and the LiDAR extrinsic.
  virtual const scanio::SequenceMeta& meta() const = 0;
  /// The format of the scans, for a sequence written alongside.
  virtual scanio::ScanFormat format() const = 0;
  /// "12 .pcd scans in DIR" or "ROS 1 bag 'F', topic 'T'".
  virtual std::string describe() const = 0;
  /// IMU samples in the input (so far, for a recording).
  virtual size_t imu_count() const = 0;
};

/// A scan sequence folder (sequence.hpp) and, if `imu_file` is not empty, its IMU file.
std::unique_ptr<ScanFeed> open_sequence_feed(const std::string& dir, std::optional<double> period,
                                             const std::string& imu_file);

/// The recording options of the offline commands:
///   --bag FILE --lidar-topic T [--imu-topic T] [--lidar-extrinsic "x y z qw qx qy qz"] [--max-gap S]
struct RecordingInput {
  std::string file, lidar_topic, imu_topic;
  Iso3 lidar_extrinsic = Iso3::Identity();
  double max_gap = 1.0;
  double period = 0.1;
};
/// Takes them out of `args`; nullopt without --bag. Throws
/// std::invalid_argument for --bag without --lidar-topic, a malformed extrinsic.
std::optional<RecordingInput> take_recording_input(Args& args, std::optional<double> period);
/// The usage lines of those options, for the commands' own.
extern const char* const kRecordingUsage;

/// Opens the recording (checks its topics). Throws std::runtime_error naming the file.
std::unique_ptr<ScanFeed> open_recording_feed(const RecordingInput& input);

}  // namespace kestrel::cli
