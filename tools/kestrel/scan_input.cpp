// The offline commands' input options (see scan_input.hpp).
#include "scan_input.hpp"

#include <sstream>
#include <stdexcept>
#include <vector>

#include "offline_support.hpp"

namespace kestrel::cli {
namespace {

Iso3 parse_extrinsic(const std::string& text) {
  std::string t = text;
  for (char& c : t)
    if (c == ',' || c == '[' || c == ']') c = ' ';
  std::istringstream is(t);
  double v[7];
  for (double& x : v)
    if (!(is >> x)) throw std::invalid_argument("--lidar-extrinsic wants 7 numbers \"x y z qw qx qy qz\", got '" + text + "'");
  std::string extra;
  if (is >> extra) throw std::invalid_argument("--lidar-extrinsic wants 7 numbers, got more: '" + text + "'");
  const Quat q(v[3], v[4], v[5], v[6]);
  if (q.norm() < 1e-6) throw std::invalid_argument("--lidar-extrinsic: the quaternion is zero");
  Pose p;
  p.position = Vec3(v[0], v[1], v[2]);
  p.orientation = q.normalized();
  return p.iso();
}

double positive(const std::string& text, const std::string& option) {
  const double v = number(text, option);
  if (!(v > 0)) throw std::invalid_argument(option + " wants a positive number, got '" + text + "'");
  return v;
}

std::optional<RecordingInput> take_recording(Args& args) {
  RecordingInput in;
  in.file = take_option(args, "--bag");
  in.lidar_topic = take_option(args, "--lidar-topic");
  in.imu_topic = take_option(args, "--imu-topic");
  const std::string extrinsic = take_option(args, "--lidar-extrinsic");
  const std::string gap = take_option(args, "--max-gap");
  if (in.file.empty()) {
    if (!in.lidar_topic.empty() || !in.imu_topic.empty() || !extrinsic.empty() || !gap.empty())
      throw std::invalid_argument("--lidar-topic, --imu-topic, --lidar-extrinsic and --max-gap go with --bag FILE");
    return std::nullopt;
  }
  if (in.lidar_topic.empty()) throw std::invalid_argument("--bag needs --lidar-topic T (the sensor_msgs PointCloud2 topic)");
  if (!extrinsic.empty()) in.lidar_extrinsic = parse_extrinsic(extrinsic);
  if (!gap.empty()) in.max_gap = positive(gap, "--max-gap");
  return in;
}

// "give the scans either as --scans DIR or as --pcap FILE, not both" for the inputs given.
void require_one_input(const ScanInput& in) {
  std::vector<std::string> given;
  if (!in.scans.empty()) given.push_back("--scans DIR");
  if (!in.pcap.empty()) given.push_back("--pcap FILE");
  if (in.recording) given.push_back("--bag FILE");
  if (given.size() == 2)
    throw std::invalid_argument("give the scans either as " + given[0] + " or as " + given[1] + ", not both");
  if (given.size() > 2)
    throw std::invalid_argument("give the scans as one of --scans DIR, --pcap FILE and --bag FILE, not all three");
}

}  // namespace

const std::string& ScanInput::path() const {
  if (!pcap.empty()) return pcap;
  if (recording) return recording->file;
  return scans;
}

ScanInput take_scan_input(Args& args) {
  ScanInput in;
  in.scans = take_option(args, "--scans");
  in.pcap = take_option(args, "--pcap");
  in.metadata = take_option(args, "--metadata");
  in.recording = take_recording(args);
  return in;
}

std::unique_ptr<ScanFeed> open_scan_feed(const ScanInput& in, std::optional<double> period,
                                         const std::string& imu_file) {
  require_one_input(in);
  if (!in.metadata.empty() && in.pcap.empty()) throw std::invalid_argument("--metadata goes with --pcap");
  std::unique_ptr<ScanFeed> feed;
  if (!in.pcap.empty()) {
    if (in.metadata.empty()) throw std::invalid_argument("--pcap needs the sensor's metadata JSON: --metadata FILE");
    if (period)
      throw std::invalid_argument(
          "--period is for scan folders and ROS recordings: a capture's sweep period is its lidar_mode's");
    feed = open_pcap_feed(in.pcap, in.metadata);
  } else if (in.recording) {
    if (!imu_file.empty()) throw std::invalid_argument("--imu goes with --scans or --pcap; a ROS recording's IMU is --imu-topic");
    RecordingInput r = *in.recording;
    if (period) r.period = positive(std::to_string(*period), "--period");
    return open_recording_feed(r);
  } else {
    feed = open_folder_feed(in.scans, period);
  }
  return imu_file.empty() ? std::move(feed) : with_imu_file(std::move(feed), imu_file);
}

}  // namespace kestrel::cli
