// `kestrel odometry`: runs an odometry plugin over a scan sequence (the
// formats of tools/scanio), an Ouster capture or a recording made with ROS
// (a ROS 1 bag or an MCAP file): any ScanFeed (scan_input.hpp),
// writes its poses as TUM and, on request, every scan motion-compensated by
// the plugin's trajectory.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "kestrel/loader.hpp"
#include "kestrel/slots/odometry.hpp"
#include "offline_progress.hpp"
#include "offline_support.hpp"
#include "scan_input.hpp"
#include "tum_io.hpp"

namespace kestrel::cli {

namespace {
constexpr const char* kUsage =
    "usage: kestrel odometry --plugin NAME (--scans DIR | --pcap FILE --metadata FILE | --bag FILE --lidar-topic T\n"
    "                        [--imu-topic T] [--lidar-extrinsic \"x y z qw qx qy qz\"] [--max-gap S]) --out POSES.txt\n"
    "                        [--params FILE] [key=value ...] [--imu FILE] [--deskewed-out DIR] [--period S]\n"
    "                        [--timing FILE.csv] [--quiet]\n"
    "  a capture's IMU is used unless --imu gives another";

// The plugin's deskewed points (base_link at the scan's end) back in the
// LiDAR frame of the input, all at the reference time.
Scan deskewed_copy(const Scan& scan, const std::vector<Vec3f>& base_points, const Iso3& T_lidar_base) {
  Scan out = scan;
  for (size_t k = 0; k < out.points.size(); ++k) {
    const Vec3 p = T_lidar_base * base_points[k].cast<double>();
    LidarPoint& lp = out.points[k];
    lp.x = static_cast<float>(p.x());
    lp.y = static_cast<float>(p.y());
    lp.z = static_cast<float>(p.z());
    lp.time = static_cast<float>(scan.period);
  }
  return out;
}

}  // namespace

int cmd_odometry(const Args& in) {
  Args args = in;
  const std::string plugin = take_option(args, "--plugin");
  const ScanInput input = take_scan_input(args);
  const std::string out = take_option(args, "--out");
  const std::string params_file = take_option(args, "--params");
  const std::string deskew_dir = take_option(args, "--deskewed-out");
  const std::string period_text = take_option(args, "--period");
  const std::string timing_file = take_option(args, "--timing");
  const std::string imu_file = take_option(args, "--imu");
  const bool quiet = take_flag(args, "--quiet");
  std::optional<double> period;
  if (!period_text.empty()) period = std::stod(period_text);
  if (plugin.empty() || !input.given() || out.empty()) throw std::invalid_argument(kUsage);
  for (const std::string& a : args)
    if (a.rfind("--", 0) == 0) throw std::invalid_argument("unknown option '" + a + "'\n" + kUsage);

  // Everything that can be checked is checked before the first scan.
  const std::unique_ptr<ScanFeed> feed = open_scan_feed(input, period, imu_file);
  PluginRegistry reg;
  const PluginInfo& info = reg.find("odometry", plugin);
  if (info.flags & kNeedsGroundTruth)
    throw std::invalid_argument("odometry plugin '" + plugin +
                                "' needs the simulator's ground truth; it cannot run on recorded scans");
  const Params params = plugin_params(*info.schema, "odometry", plugin, params_file, args);
  if (!std::ofstream(out)) throw std::runtime_error("cannot write pose file '" + out + "'");
  std::optional<scanio::SequenceWriter> deskewed;
  if (!deskew_dir.empty()) {
    namespace fs = std::filesystem;
    if (fs::weakly_canonical(deskew_dir) == fs::weakly_canonical(input.path()))
      throw std::invalid_argument("--deskewed-out must not be the input folder");
    deskewed.emplace(deskew_dir, feed->format(), feed->meta());
  }

  std::shared_ptr<Odometry> odo = reg.create<Odometry>("odometry", plugin);
  OfflineContext ctx(plugin, feed->meta().lidar_extrinsic);
  odo->configure(params, ctx);
  odo->activate();
  const Iso3 T_lidar_base = feed->meta().lidar_extrinsic.inverse();

  std::vector<StampedPose> poses;
  std::vector<double> wall_ms, cpu_ms_list;
  std::ofstream timing;
  if (!timing_file.empty()) {
    timing.open(timing_file);
    if (!timing) throw std::runtime_error("cannot write timing file '" + timing_file + "'");
    timing << "scan,stamp,wall_ms,cpu_ms,degenerate\n";
  }
  int degenerate = 0;
  Progress progress(feed->size_hint(), quiet);
  if (!quiet) std::fprintf(stderr, "kestrel odometry: %s over %s\n", plugin.c_str(), feed->describe().c_str());
  size_t next_imu = 0;
  Scan scan;
  std::vector<ImuSample> imu;
  for (size_t i = 0; feed->next(&scan, &imu); ++i) {
    ctx.t = scan.end_time();
    // Every IMU sample up to the sweep's end first, as the flight loop hands them over.
    for (const ImuSample& sample : imu) {
      try {
        odo->on_imu(sample);
        ++next_imu;
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(feed->imu_where() + ", sample " + std::to_string(next_imu + 1) + ": " + e.what());
      }
    }
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = cpu_ms();
    std::optional<OdometryEstimate> est;
    try {
      est = odo->on_scan(scan);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(feed->where() + ": " + e.what());
    }
    cpu_ms_list.push_back(cpu_ms() - c0);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
    if (est) {
      poses.push_back({est->t, est->pose});
      degenerate += est->degenerate ? 1 : 0;
    }
    if (timing)
      timing << i << ',' << std::fixed << scan.stamp << ',' << wall_ms.back() << ',' << cpu_ms_list.back() << ','
             << (est && est->degenerate ? 1 : 0) << '\n';
    if (deskewed) {
      std::vector<Vec3f> points;
      if (!odo->deskewed_last_scan(scan, &points))
        throw std::runtime_error("odometry plugin '" + plugin +
                                 "' cannot give its deskewed scan (Odometry::deskewed_last_scan), so "
                                 "--deskewed-out is not available with it");
      if (points.size() != scan.points.size())
        throw std::runtime_error("odometry plugin '" + plugin + "' gave " + std::to_string(points.size()) +
                                 " deskewed points for a scan of " + std::to_string(scan.points.size()));
      deskewed->write(deskewed_copy(scan, points, T_lidar_base), feed->file_name());
    }
    progress.update(i + 1, wall_ms.back(), percentile(wall_ms, 0.5));
  }
  odo->deactivate();
  odom::write_tum(out, poses);
  if (deskewed) deskewed->finish();

  std::printf("odometry %s: %zu scans, %zu poses -> %s\n", plugin.c_str(), wall_ms.size(), poses.size(), out.c_str());
  std::printf("  time per scan: median %.1f ms, p95 %.1f ms, max %.1f ms (wall); median %.1f ms CPU\n",
              percentile(wall_ms, 0.5), percentile(wall_ms, 0.95), percentile(wall_ms, 1.0),
              percentile(cpu_ms_list, 0.5));
  std::printf("  degenerate scans: %d\n", degenerate);
  if (feed->imu_count() > 0) std::printf("  IMU samples used: %zu of %zu\n", next_imu, feed->imu_count());
  if (ctx.suppressed() > 0) std::printf("  (%d further plugin messages not shown)\n", ctx.suppressed());
  if (deskewed) std::printf("  deskewed scans in %s\n", deskew_dir.c_str());
  std::printf("  plugin report: %s\n", odo->report().dump().c_str());
  return 0;
}

}  // namespace kestrel::cli
