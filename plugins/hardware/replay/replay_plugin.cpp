// Hardware `replay`: plays a recorded flight's IMU and LiDAR channels through
// the pipeline again, so odometry, mapping and estimation can be re-run (and
// A/B-compared) on a recorded flight. Commands are ignored: the recorded
// vehicle already flew. A recording of a simulated flight also carries its
// truth, which replay hands on for evaluation. With `bag` instead, it plays a
// recording made with ROS (a ROS 1 bag or an MCAP file, bag_replay.hpp): the
// planner and controller then run on the real sensor data.
#include <algorithm>
#include <iostream>

#include "bag_replay.hpp"
#include "kestrel/slots/hardware.hpp"
#include "recording_reader.hpp"

namespace kestrel::replay {
namespace {

class RecordedTruth final : public GroundTruthSource {
 public:
  const std::vector<TruthState>* states = nullptr;
  double now = 0;
  TruthState truth() const override { return truth_at(now); }
  TruthState truth_at(double t) const override {
    const auto& v = *states;
    auto it = std::lower_bound(v.begin(), v.end(), t, [](const TruthState& s, double x) { return s.t < x; });
    if (it == v.begin()) return v.front();
    if (it == v.end()) return v.back();
    const TruthState& b = *it;
    const TruthState& a = *(it - 1);
    const double u = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
    TruthState s = a;
    s.t = t;
    s.pose.position = a.pose.position + u * (b.pose.position - a.pose.position);
    s.pose.orientation = a.pose.orientation.slerp(u, b.pose.orientation);
    s.velocity = a.velocity + u * (b.velocity - a.velocity);
    return s;
  }
  // Clearance and collisions are properties of the original flight, not of a replay.
  double clearance() const override { return std::numeric_limits<double>::infinity(); }
  int collisions() const override { return 0; }
};

class Replay final : public Hardware {
 public:
  void configure(const Params& p, Context& ctx) override {
    const std::string recording = p.get_string("recording"), bag = p.get_string("bag");
    if (recording.empty() == bag.empty())
      throw std::invalid_argument("replay: set exactly one of 'recording' (a Kestrel flight recording) and 'bag' "
                                  "(a ROS 1 bag or an MCAP file)");
    if (!bag.empty()) {
      configure_bag(p, ctx);
      return;
    }
    rec_ = load_recording(ctx.resolve_path(p.get_string("recording")));
    if (rec_.scans.empty()) throw std::runtime_error("recording '" + p.get_string("recording") + "' holds no LiDAR scans");
    if (rec_.scan_decimation != 1)
      ctx.log(LogLevel::Warn, "the recording kept only every " + std::to_string(rec_.scan_decimation) +
                                  "-th scan (recorder.scan_decimation); odometry on it sees larger gaps than the flight");
    offset_ = p.get_double("start_offset");
    truth_.states = &rec_.truth;
  }
  void advance(double t_end, SensorSink& sink) override {
    if (bag_) {
      bag_->advance(t_end, sink);
      return;
    }
    const double t = t_end + offset_;
    truth_.now = t;
    while (imu_i_ < rec_.imu.size() && rec_.imu[imu_i_].t <= t) sink.on_imu(rec_.imu[imu_i_++]);
    while (scan_i_ < rec_.scans.size() && rec_.scans[scan_i_].end_time() <= t)
      sink.on_scan(std::make_shared<Scan>(rec_.scans[scan_i_++]));
  }
  void command(const AttitudeCommand&) override {}
  Iso3 lidar_extrinsic() const override { return bag_ ? bag_extrinsic_ : rec_.lidar_extrinsic; }
  Pose initial_pose() const override { return rec_.initial_pose; }
  const GroundTruthSource* ground_truth() const override { return rec_.truth.empty() ? nullptr : &truth_; }
  bool finished() const override {
    if (bag_) return bag_->finished();
    return scan_i_ >= rec_.scans.size() && imu_i_ >= rec_.imu.size();
  }
  Json report() const override {
    if (bag_) return bag_->report();
    return {{"scans_replayed", scan_i_}, {"imu_replayed", imu_i_}, {"scans_in_recording", rec_.scans.size()}};
  }

 private:
  void configure_bag(const Params& p, Context& ctx) {
    recordings::SourceOptions o;
    o.lidar_topic = p.get_string("lidar_topic");
    o.imu_topic = p.get_string("imu_topic");
    o.sweep_period = p.get_double("sweep_period");
    o.max_gap = p.get_double("max_gap");
    if (o.lidar_topic.empty()) throw std::invalid_argument("replay: 'bag' needs 'lidar_topic' (its PointCloud2 topic)");
    const std::vector<double>& e = p.get_vector("lidar_extrinsic");
    Pose x;
    x.position = Vec3(e[0], e[1], e[2]);
    x.orientation = Quat(e[3], e[4], e[5], e[6]);
    if (x.orientation.norm() < 1e-6) throw std::invalid_argument("replay: lidar_extrinsic has a zero quaternion");
    bag_extrinsic_ = x.iso();
    bag_ = std::make_unique<BagReplay>(ctx.resolve_path(p.get_string("bag")), o, p.get_double("start_offset"), ctx);
  }

  std::unique_ptr<BagReplay> bag_;
  Iso3 bag_extrinsic_ = Iso3::Identity();
  Recording rec_;
  RecordedTruth truth_;
  size_t imu_i_ = 0, scan_i_ = 0;
  double offset_ = 0;
};

ParamSchema schema() {
  return ParamSchema()
      .add_string("recording", "", "folder of a flight recording (kestrel run --out DIR), relative to the config")
      .add_double("start_offset", 0.0, "s", 0, std::nullopt, "skip this much of the recording")
      .add_string("bag", "", "instead of `recording`: a ROS 1 bag or an MCAP file, relative to the config")
      .add_string("lidar_topic", "", "with `bag`: the sensor_msgs PointCloud2 topic")
      .add_string("imu_topic", "", "with `bag`: the sensor_msgs Imu topic (taken to be in base_link); empty: none")
      .add_vector("lidar_extrinsic", {0, 0, 0, 1, 0, 0, 0}, "", 7, std::nullopt, std::nullopt,
                  "with `bag`: the LiDAR in base_link, x y z (m) qw qx qy qz")
      .add_double("sweep_period", 0.1, "s", 0.001, 10, "with `bag`: a sweep's duration (clouds without point times)")
      .add_double("max_gap", 1.0, "s", 0.001, std::nullopt,
                  "with `bag`: a longer step between two stamps of a topic is an error");
}

}  // namespace
}  // namespace kestrel::replay

KESTREL_PLUGIN(hardware, replay, "1.0.0", "Plays a flight recording's IMU and LiDAR back through the pipeline",
               kestrel::replay::Replay, kestrel::replay::schema)
