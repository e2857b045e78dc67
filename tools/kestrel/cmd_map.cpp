// `kestrel map`: runs a mapping plugin over a scan sequence (the formats of
// tools/scanio), an Ouster capture or a recording made with ROS (any
// ScanFeed, scan_input.hpp) registered by poses from a file or from an
// odometry plugin run alongside, and writes the map for the tools LiDAR users already have
// (PCD, PLY, OctoMap's .bt) with a summary.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "kestrel/loader.hpp"
#include "kestrel/slots/mapping.hpp"
#include "kestrel/slots/odometry.hpp"
#include "map_poses.hpp"
#include "map_writers.hpp"
#include "offline_progress.hpp"
#include "offline_support.hpp"
#include "scan_input.hpp"
#include "tum_io.hpp"

namespace kestrel::cli {

namespace {
namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: kestrel map --plugin NAME (--scans DIR | --pcap FILE --metadata FILE | --bag FILE --lidar-topic T\n"
    "                   [--imu-topic T] [--lidar-extrinsic \"x y z qw qx qy qz\"] [--max-gap S])\n"
    "                   (--poses POSES | --odometry NAME [--odometry-params FILE])\n"
    "                   [--out DIR] [--params FILE] [--period S] [--quiet] [key=value ...]";

// Every scan is read once before any is mapped: an unreadable file or a pose
// file that does not reach a scan stops the run before it has half a map.
ScanTimes check_scans(ScanFeed& feed) {
  ScanTimes t;
  Scan s;
  std::vector<ImuSample> imu;
  while (feed.next(&s, &imu)) {  // throws naming the file
    if (s.points.empty()) throw std::runtime_error(feed.where() + " has no points: a mapping plugin cannot insert it");
    t.files.push_back(feed.where());
    t.end.push_back(s.end_time());
  }
  if (t.end.empty()) throw std::runtime_error(feed.describe() + " holds no scan");
  return t;
}

// An odometry plugin run alongside: its estimate of each scan registers it.
struct OnlineOdometry {
  std::string name;
  std::shared_ptr<Odometry> plugin;
  std::unique_ptr<OfflineContext> ctx;
  std::vector<StampedPose> track;  ///< written as DIR/odometry.tum
};

OnlineOdometry make_odometry(const PluginRegistry& reg, const std::string& name, const std::string& params_file,
                             const Iso3& extrinsic) {
  const PluginInfo& info = reg.find("odometry", name);
  if (info.flags & kNeedsGroundTruth)
    throw std::invalid_argument("odometry plugin '" + name +
                                "' needs the simulator's ground truth; it cannot run on recorded scans (use --poses)");
  const Params params = plugin_params(*info.schema, "odometry", name, params_file, {});
  OnlineOdometry o;
  o.name = name;
  o.plugin = reg.create<Odometry>("odometry", name);
  o.ctx = std::make_unique<OfflineContext>(name, extrinsic);
  o.plugin->configure(params, *o.ctx);
  return o;
}

void require_writable_folder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const std::string probe = dir + "/summary.json";
  if (!fs::is_directory(dir) || !std::ofstream(probe))
    throw std::runtime_error("cannot write to output folder '" + dir + "'" + (ec ? ": " + ec.message() : ""));
  fs::remove(probe, ec);
}
}  // namespace

int cmd_map(const Args& in) {
  Args args = in;
  const std::string plugin = take_option(args, "--plugin");
  const ScanInput input = take_scan_input(args);
  const std::string poses_file = take_option(args, "--poses");
  const std::string odometry = take_option(args, "--odometry");
  const std::string odometry_params = take_option(args, "--odometry-params");
  const std::string out = take_option(args, "--out", "kestrel_map");
  const std::string params_file = take_option(args, "--params");
  const std::string period_text = take_option(args, "--period");
  const bool quiet = take_flag(args, "--quiet");
  std::optional<double> period;
  if (!period_text.empty()) period = std::stod(period_text);
  if (plugin.empty() || !input.given()) throw std::invalid_argument(kUsage);
  if (poses_file.empty() == odometry.empty())
    throw std::invalid_argument(std::string("give the poses either as --poses FILE or as --odometry NAME\n") + kUsage);
  if (!odometry_params.empty() && odometry.empty()) throw std::invalid_argument("--odometry-params needs --odometry");
  for (const std::string& a : args)
    if (a.rfind("--", 0) == 0) throw std::invalid_argument("unknown option '" + a + "'\n" + kUsage);
  // The input is read twice: once to check it all, once to map it.
  auto open_feed = [&] { return open_scan_feed(input, period); };

  // Everything that can be checked is checked before the first scan is mapped.
  std::unique_ptr<ScanFeed> feed = open_feed();
  PluginRegistry reg;
  const PluginInfo& info = reg.find("mapping", plugin);
  const Params params = plugin_params(*info.schema, "mapping", plugin, params_file, args);
  const Iso3 T_base_lidar = feed->meta().lidar_extrinsic;
  std::optional<OnlineOdometry> odo;
  if (!odometry.empty()) odo = make_odometry(reg, odometry, odometry_params, T_base_lidar);
  if (!quiet) std::fprintf(stderr, "kestrel map: checking %s\n", feed->describe().c_str());
  const ScanTimes times = check_scans(*feed);
  std::vector<Pose> poses;
  MapRun run;
  if (!poses_file.empty()) {
    odom::PoseFormat format = odom::PoseFormat::Tum;
    poses = poses_for_scans(poses_file, times, &format);
    run.pose_source = "poses " + poses_file + " (" + odom::to_string(format) + ")";
  } else {
    run.pose_source = "odometry " + odometry;
  }
  require_writable_folder(out);
  std::shared_ptr<Mapping> map = reg.create<Mapping>("mapping", plugin);
  OfflineContext ctx(plugin, T_base_lidar);
  map->configure(params, ctx);
  map->activate();
  if (odo) odo->plugin->activate();

  run.plugin = plugin;
  run.scans_dir = input.path();
  run.scans_in_sequence = times.end.size();
  Progress progress(times.end.size(), quiet, /*log_lines=*/false);
  feed = open_feed();
  Scan scan;
  std::vector<ImuSample> imu;
  for (size_t i = 0; i < times.end.size() && feed->next(&scan, &imu); ++i) {
    ctx.t = scan.end_time();
    std::optional<Pose> T_map_base;
    try {
      if (odo) {
        odo->ctx->t = ctx.t;
        for (const ImuSample& sample : imu) odo->plugin->on_imu(sample);
        if (const std::optional<OdometryEstimate> est = odo->plugin->on_scan(scan)) {
          T_map_base = est->pose;
          odo->track.push_back({est->t, est->pose});
        }
      } else {
        T_map_base = poses[i];
      }
      if (T_map_base) {
        const RegisteredScan rs = register_scan(scan, *T_map_base, T_base_lidar);
        const auto w0 = std::chrono::steady_clock::now();
        map->insert(rs);
        run.insert_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
        ++run.scans_mapped;
      } else {
        ++run.scans_without_pose;  // an odometry that is still initialising
      }
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(feed->where() + ": " + e.what());
    }
    progress.update(i + 1, run.insert_ms.empty() ? 0.0 : run.insert_ms.back(), percentile(run.insert_ms, 0.5));
  }
  map->deactivate();
  if (odo) {
    odo->plugin->deactivate();
    odom::write_tum(out + "/odometry.tum", odo->track);
    run.files.push_back(out + "/odometry.tum");
  }
  write_map_files(*map, out, &run);
  const Json summary = map_summary(*map, run);
  write_summary(summary, out);
  print_map_summary(summary);
  const int suppressed = ctx.suppressed() + (odo ? odo->ctx->suppressed() : 0);
  if (suppressed > 0) std::printf("  (%d further plugin messages not shown)\n", suppressed);
  std::printf("  summary in %s/summary.json\n", out.c_str());
  return 0;
}

}  // namespace kestrel::cli
