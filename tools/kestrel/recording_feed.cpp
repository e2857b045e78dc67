// The offline commands' input from a recording made with ROS: --bag FILE
// (a ROS 1 bag or an MCAP file) and its topics.
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "offline_support.hpp"
#include "scan_feed.hpp"
#include "sensor_source.hpp"

namespace kestrel::cli {

const char* const kRecordingUsage =
    "--bag FILE --lidar-topic T [--imu-topic T] [--lidar-extrinsic \"x y z qw qx qy qz\"] [--max-gap S]";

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

class RecordingFeed final : public ScanFeed {
 public:
  explicit RecordingFeed(const RecordingInput& in) : in_(in) {
    recordings::SourceOptions o;
    o.lidar_topic = in.lidar_topic;
    o.imu_topic = in.imu_topic;
    o.sweep_period = in.period;
    o.max_gap = in.max_gap;
    source_ = recordings::open_sensor_source(in.file, o);
    meta_.period = in.period;
    meta_.lidar_extrinsic = in.lidar_extrinsic;
    meta_.bin_layout = scanio::BinLayout::Xyzit;  // keeps the per-point times
  }
  bool next(Scan* scan, std::vector<ImuSample>* imu) override {
    imu->clear();
    recordings::SensorEvent e;
    while (source_->next(&e)) {
      for (const std::string& w : source_->take_warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
      if (e.kind == recordings::SensorEvent::Kind::Imu) {
        imu->push_back(e.imu);
        ++imu_count_;
        continue;
      }
      *scan = std::move(e.scan);
      index_ = e.index;
      return true;
    }
    return false;
  }
  std::string where() const override {
    return source_->describe() + ", topic '" + in_.lidar_topic + "', message " + std::to_string(index_);
  }
  std::string label() const override {
    return "message " + std::to_string(index_) + " of topic " + in_.lidar_topic;
  }
  std::string imu_where() const override { return source_->describe() + ", topic '" + in_.imu_topic + "'"; }
  size_t size_hint() const override { return 0; }
  const scanio::SequenceMeta& meta() const override { return meta_; }
  scanio::ScanFormat format() const override { return scanio::ScanFormat::Bin; }
  std::string describe() const override { return source_->describe() + ", topic '" + in_.lidar_topic + "'"; }
  size_t imu_count() const override { return imu_count_; }

 private:
  RecordingInput in_;
  std::unique_ptr<recordings::SensorSource> source_;
  scanio::SequenceMeta meta_;
  size_t index_ = 0, imu_count_ = 0;
};

}  // namespace

std::optional<RecordingInput> take_recording_input(Args& args, std::optional<double> period) {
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
  if (period) in.period = positive(std::to_string(*period), "--period");
  return in;
}

std::unique_ptr<ScanFeed> open_recording_feed(const RecordingInput& input) {
  return std::make_unique<RecordingFeed>(input);
}

}  // namespace kestrel::cli
