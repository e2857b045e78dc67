// `kestrel export-sequence RECORDING --out DIR`: a flight recording's sweeps
// (scans.bin, with per-point times) as a scan sequence of PCD, PLY or .bin
// files, plus the simulator's truth as groundtruth.txt (TUM, base_link in
// map, at each scan's end: the time odometry estimates refer to) and the
// IMU the loop was given as imu.txt (kestrel odometry --imu). With an
// input of the other offline commands (--pcap, --bag, --scans: scan_input.hpp)
// its sweeps and IMU instead (export_feed.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "kestrel/recording_meta.hpp"
#include "export_feed.hpp"
#include "imu_file.hpp"
#include "recording_stream.hpp"
#include "scan_input.hpp"
#include "sequence.hpp"
#include "tum_io.hpp"

namespace kestrel::cli {

namespace {
constexpr const char* kUsage =
    "usage: kestrel export-sequence (RECORDING_DIR | --pcap FILE --metadata FILE | --bag FILE --lidar-topic T\n"
    "                               [--imu-topic T] [--lidar-extrinsic \"x y z qw qx qy qz\"] [--max-gap S] [--period S])\n"
    "                               --out DIR [--format pcd|ply|bin] [--start S] [--duration S]";

struct FlightLog {
  Iso3 lidar_extrinsic = Iso3::Identity();
  int scan_decimation = 1;
  std::vector<StampedPose> truth;  ///< base_link in map, in time order
  std::vector<ImuSample> imu;      ///< as the flight loop received it, in time order
};

// Only the meta record, the truth and the IMU channels: the rest of flight.jsonl is not needed here.
FlightLog read_flight_log(const std::string& dir) {
  const std::string f = dir + "/flight.jsonl";
  std::ifstream in(f);
  if (!in) throw std::runtime_error("cannot open flight recording '" + f + "'");
  FlightLog log;
  bool meta = false;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find("\"meta\"") == std::string::npos && line.find("\"truth\"") == std::string::npos &&
        line.find("\"imu\"") == std::string::npos)
      continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const std::exception&) {
      if (in.peek() == EOF) break;  // torn last line of a crashed run
      throw std::runtime_error(f + ":" + std::to_string(n) + ": malformed line");
    }
    try {
      const std::string ch = j.at("ch");
      if (ch == "meta") {
        meta = true;
        const RecordingMeta m = read_recording_meta(j);
        if (m.lidar_extrinsic) log.lidar_extrinsic = m.lidar_extrinsic->iso();
        log.scan_decimation = m.scan_decimation;
      } else if (ch == "truth" && j.contains("q")) {
        StampedPose s;
        s.t = j.at("t");
        const auto& p = j.at("p");
        const auto& q = j.at("q");
        s.pose.position = Vec3(p.at(0), p.at(1), p.at(2));
        s.pose.orientation = Quat(q.at(0), q.at(1), q.at(2), q.at(3)).normalized();
        if (log.truth.empty() || s.t > log.truth.back().t) log.truth.push_back(s);
      } else if (ch == "imu") {
        ImuSample m;
        m.t = j.at("t");
        const auto& f = j.at("f");
        const auto& w = j.at("w");
        m.specific_force = Vec3(f.at(0), f.at(1), f.at(2));
        m.angular_velocity = Vec3(w.at(0), w.at(1), w.at(2));
        m.has_orientation = j.contains("q");
        if (m.has_orientation) {
          const auto& q = j.at("q");
          m.orientation = Quat(q.at(0), q.at(1), q.at(2), q.at(3)).normalized();
        }
        const bool finite = std::isfinite(m.t) && m.specific_force.allFinite() && m.angular_velocity.allFinite();
        if (finite && (log.imu.empty() || m.t > log.imu.back().t)) log.imu.push_back(m);
      }
    } catch (const std::exception& e) {  // a field of this line: nlohmann's or the meta reader's
      throw std::runtime_error(f + ":" + std::to_string(n) + ": " + e.what());
    }
  }
  if (!meta) throw std::runtime_error(f + ": no meta record: not a Kestrel flight recording");
  if (log.truth.size() < 2)
    throw std::runtime_error(f + ": no ground truth (truth channel): only simulated flights can be exported with it");
  return log;
}

// Truth at t, interpolated between its two neighbours (50 Hz: linear and slerp suffice).
std::optional<Pose> truth_at(const std::vector<StampedPose>& truth, double t) {
  if (t < truth.front().t || t > truth.back().t) return std::nullopt;
  const auto it = std::lower_bound(truth.begin(), truth.end(), t,
                                   [](const StampedPose& s, double x) { return s.t < x; });
  if (it == truth.begin()) return it->pose;
  const StampedPose& a = *(it - 1);
  const StampedPose& b = *it;
  const double u = (t - a.t) / (b.t - a.t);
  Pose p;
  p.position = (1 - u) * a.pose.position + u * b.pose.position;
  p.orientation = a.pose.orientation.slerp(u, b.pose.orientation);
  return p;
}
}  // namespace

int cmd_export_sequence(const Args& in) {
  Args args = in;
  const std::string out = take_option(args, "--out");
  const scanio::ScanFormat format = scanio::parse_format(take_option(args, "--format", "pcd"));
  const double start = std::stod(take_option(args, "--start", "0"));
  const double duration = std::stod(take_option(args, "--duration", "1e9"));
  const std::string period_text = take_option(args, "--period");
  std::optional<double> period;
  if (!period_text.empty()) period = std::stod(period_text);
  const ScanInput input = take_scan_input(args);
  if (input.given()) {  // a capture, a ROS recording (or a scan folder): sweeps and IMU, no ground truth
    if (!args.empty() || out.empty()) throw std::invalid_argument(kUsage);
    const std::unique_ptr<ScanFeed> feed = open_scan_feed(input, period);
    return export_feed(*feed, out, format, start, duration);
  }
  if (period)
    throw std::invalid_argument("--period goes with --scans or --bag (a flight recording's sweeps carry their period)");
  if (args.size() != 1 || out.empty()) throw std::invalid_argument(kUsage);
  const std::string& rec = args[0];

  const FlightLog log = read_flight_log(rec);
  if (log.scan_decimation != 1)
    std::fprintf(stderr,
                 "kestrel export-sequence: warning: the recording kept every %d-th sweep (recorder.scan_decimation); "
                 "odometry needs every sweep: fly with scan_decimation: 1\n",
                 log.scan_decimation);
  scanio::RecordingScanReader reader(rec + "/scans.bin");
  scanio::SequenceMeta meta;
  meta.lidar_extrinsic = log.lidar_extrinsic;
  // .bin keeps per-point times as a 5th float (KITTI's 4 would lose them).
  meta.bin_layout = scanio::BinLayout::Xyzit;
  std::optional<scanio::SequenceWriter> writer;
  std::vector<StampedPose> ground_truth;
  double t_first = NAN, max_speed = 0, length = 0;
  Scan scan;
  size_t skipped = 0;
  while (reader.next(&scan)) {
    if (scan.stamp < start || scan.end_time() > start + duration) continue;
    const std::optional<Pose> truth = truth_at(log.truth, scan.end_time());
    if (!truth) {
      ++skipped;  // the sweep ended after the last truth record (a run cut short)
      continue;
    }
    if (!writer) {
      meta.period = scan.period;
      writer.emplace(out, format, meta);
      t_first = scan.stamp;
    }
    writer->write(scan);
    if (!ground_truth.empty()) {
      const double d = (truth->position - ground_truth.back().pose.position).norm();
      length += d;
      max_speed = std::max(max_speed, d / (scan.end_time() - ground_truth.back().t));
    }
    ground_truth.push_back({scan.end_time(), *truth});
    if (writer->written() % 100 == 0) std::fprintf(stderr, "\r  %zu scans exported", writer->written());
  }
  if (!writer) throw std::runtime_error("'" + rec + "/scans.bin' has no sweep in the chosen time range with ground truth");
  writer->finish();
  odom::write_tum(out + "/groundtruth.txt", ground_truth);
  // The IMU over the exported sweeps, from the first sweep's start.
  std::vector<ImuSample> imu;
  for (const ImuSample& m : log.imu)
    if (m.t >= t_first && m.t <= ground_truth.back().t) imu.push_back(m);
  if (!imu.empty()) scanio::write_imu_file(out + "/imu.txt", imu);
  std::printf("\nexported %zu sweeps (%.1f s from t = %.1f s, %.1f m flown, peak %.2f m/s) as .%s to %s%s, "
              "%zu IMU samples to imu.txt\n",
              writer->written(), ground_truth.back().t - t_first, t_first, length, max_speed,
              scanio::to_string(format), out.c_str(),
              skipped ? (" (" + std::to_string(skipped) + " sweeps without truth skipped)").c_str() : "", imu.size());
  return 0;
}

}  // namespace kestrel::cli
