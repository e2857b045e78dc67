// A simulated flight's sweeps mapped offline by `kestrel map` give the same
// occupied voxels as the same mapping plugin gave during the flight.
//
// The flight runs in-process (run_pipeline) with an observer: it keeps every
// sweep exactly as the mapping slot received it and the last obstacle map
// the flight delivered. The sweeps become a PCD sequence (float32: the values
// the flight registered, where scans.bin keeps them on a 2 mm grid), the
// recording's odometry channel (the map-frame poses the flight's mapping
// used, full precision) becomes the TUM file. The offline run thus sees the
// flight's inputs and nothing else: any difference is the tool's.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "cli_runner.hpp"
#include "imu_file.hpp"
#include "kestrel/config.hpp"
#include "kestrel/executive.hpp"
#include "kestrel/flight_observer.hpp"
#include "scan_file.hpp"
#include "sequence.hpp"

using namespace kestrel;
using kestrel::testing::plugin_built;
using kestrel::testing::run_cli;
namespace fs = std::filesystem;

namespace {
std::string temp_dir(const std::string& name) { return kestrel::testing::fresh_test_dir("map_flight", name); }

// What the flight's mapping saw and gave.
class FlightCapture final : public FlightObserver {
 public:
  Iso3 T_base_lidar = Iso3::Identity();
  std::vector<Scan> scans;
  std::vector<Vec3f> centres;  ///< of the last map delivered
  double map_stamp = -1, resolution = 0;

  void on_start(const FlightInfo& info) override { T_base_lidar = info.T_base_lidar; }
  void on_scan(double, const ScanPtr& scan) override { scans.push_back(*scan); }
  void on_map(double, const ObstacleMapPtr& map) override { last_ = map; }
  void on_end(double) override {
    // The snapshot may live in plugin code: copy it out and let go of it.
    if (last_) {
      centres = last_->centres();
      map_stamp = last_->stamp();
      resolution = last_->resolution();
    }
    last_.reset();
  }

 private:
  ObstacleMapPtr last_;
};

// A short flight in the industrial hall (take-off and a half turn): the
// paper's pipeline with the simulator's ground-truth odometry, the mapping
// plugin under test and a small LiDAR so that it flies fast. Written out in
// full (no include) so that the mapping section holds all its parameters.
std::string write_config(const std::string& dir, const std::string& mapping) {
  const std::string src = KESTREL_SOURCE_DIR;
  const std::string path = dir + "/flight.yaml";
  std::ofstream(path) << "name: map_flight\nseed: 7\n"
                      << "world: " << src << "/configs/worlds/indoor_gate.yaml\n"
                      << "rates: {scan: 10, imu: 50, estimator: 50, planner: 1, tracker: 10, controller: 50}\n"
                      << "hardware:\n  plugin: sim\n  params: {lidar_rings: 32, lidar_columns: 256}\n"
                      << "odometry:\n  plugin: ground_truth\n  latency: 0.05\n"
                      << "mapping:\n  plugin: " << mapping << "\n  latency: 0.01\n  params: {resolution: 0.25}\n"
                      << "estimation:\n  plugin: ekf\n"
                      << "tracking:\n  plugin: waypoint_sampler\n"
                      << "planning:\n  plugin: lattice\n  latency: 1.0\n"
                      << "control:\n  plugin: time_optimal\n"
                      << "timing: {charge: fixed}\n"
                      << "recorder: {scan_decimation: 1}\n"
                      << "mission:\n  name: map_flight\n  max_time: 7\n  tasks:\n"
                      << "    - {type: takeoff, altitude: 1.5}\n    - {type: rotate, angle: 3.14, rate: 0.6}\n";
  return path;
}

// The odometry channel: base_link in map as the flight's mapping registered each sweep.
std::vector<StampedPose> recorded_odometry(const std::string& flight_jsonl) {
  std::vector<StampedPose> out;
  std::ifstream in(flight_jsonl);
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"odometry\"") == std::string::npos) continue;
    const nlohmann::json j = nlohmann::json::parse(line);
    if (j.at("ch") != "odometry") continue;
    StampedPose s;
    s.t = j.at("t");
    s.pose.position = Vec3(j["p"][0], j["p"][1], j["p"][2]);
    s.pose.orientation = Quat(j["q"][0], j["q"][1], j["q"][2], j["q"][3]);
    out.push_back(s);
  }
  return out;
}

// TUM with every digit a double has, so the offline run registers with the flight's very poses.
void write_exact_tum(const std::string& path, const std::vector<StampedPose>& poses) {
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  for (const StampedPose& s : poses) {
    const Vec3& p = s.pose.position;
    const Quat& q = s.pose.orientation;
    std::fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", s.t, p.x(), p.y(), p.z(), q.x(), q.y(), q.z(),
                 q.w());
  }
  std::fclose(f);
}

using Key = std::tuple<int, int, int>;
std::set<Key> voxel_keys(const std::vector<Vec3f>& centres, double res) {
  std::set<Key> out;
  for (const Vec3f& c : centres)
    out.insert({static_cast<int>(std::floor(c.x() / res)), static_cast<int>(std::floor(c.y() / res)),
                static_cast<int>(std::floor(c.z() / res))});
  return out;
}

class MapFlight : public ::testing::TestWithParam<std::string> {};
}  // namespace

TEST_P(MapFlight, OfflineMapEqualsTheMapOfTheFlight) {
  const std::string mapping = GetParam();
  for (const auto& [slot, name] : std::vector<std::pair<std::string, std::string>>{
           {"hardware", "sim"}, {"odometry", "ground_truth"}, {"mapping", mapping}, {"estimation", "ekf"},
           {"tracking", "waypoint_sampler"}, {"planning", "lattice"}, {"control", "time_optimal"}})
    if (!plugin_built(slot, name)) GTEST_SKIP() << slot << " plugin " << name << " not built";
  const std::string dir = temp_dir(mapping);
  PluginRegistry reg;
  const PipelineConfig cfg = load_pipeline(write_config(dir, mapping), reg);
  FlightCapture capture;
  RunOptions opts;
  opts.out_dir = dir + "/recording";
  opts.progress = false;
  opts.observers = {&capture};
  run_pipeline(cfg, reg, opts);
  ASSERT_GT(capture.map_stamp, 0.0) << "the flight delivered no map";

  // The sweeps the last map holds: those that ended by its stamp, each with its recorded pose.
  const std::vector<StampedPose> poses = recorded_odometry(opts.out_dir + "/flight.jsonl");
  scanio::SequenceMeta meta;
  meta.lidar_extrinsic = capture.T_base_lidar;
  meta.period = capture.scans.at(0).period;
  scanio::SequenceWriter w(dir + "/scans", scanio::ScanFormat::Pcd, meta);
  size_t k = 0;
  for (const Scan& s : capture.scans) {
    if (s.end_time() > capture.map_stamp + 1e-9) break;
    while (k < poses.size() && poses[k].t < s.end_time() - 1e-9) ++k;
    ASSERT_LT(k, poses.size());
    ASSERT_NEAR(poses[k].t, s.end_time(), 1e-9) << "sweep " << s.seq << " has no odometry record: it was not mapped";
    w.write(s);
  }
  w.finish();
  ASSERT_GT(w.written(), 40u);
  write_exact_tum(dir + "/poses.tum", poses);

  const auto r = run_cli("map --plugin " + mapping + " --scans " + dir + "/scans --poses " + dir +
                         "/poses.tum --params " + dir + "/flight.yaml --out " + dir + "/map --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto offline = scanio::read_pcd_cloud(dir + "/map/occupied.pcd").points;
  std::vector<Vec3f> offline_centres;
  for (const LidarPoint& p : offline) offline_centres.emplace_back(p.x, p.y, p.z);
  const std::set<Key> flight = voxel_keys(capture.centres, capture.resolution);
  const std::set<Key> tool = voxel_keys(offline_centres, capture.resolution);
  std::printf("%s: %zu sweeps, flight map %zu occupied voxels, offline %zu\n", mapping.c_str(), w.written(),
              flight.size(), tool.size());
  ASSERT_GT(flight.size(), 1000u) << "the flight saw too little to compare";
  EXPECT_EQ(tool.size(), flight.size());
  EXPECT_TRUE(tool == flight) << "the offline map differs from the flight's";

  // The user's route: the recording exported as a sequence. scans.bin keeps
  // points on a 2 mm grid, so a voxel can change where its points lie within
  // 1 mm of a voxel face. The hall's floor, z = 0, is such a face: its returns
  // fall on either side. Above it nearly all voxels agree.
  char duration[32];
  std::snprintf(duration, sizeof(duration), "%.6f", capture.map_stamp + 1e-6);
  auto e = run_cli("export-sequence " + opts.out_dir + " --out " + dir + "/exported --duration " + duration);
  ASSERT_EQ(e.status, 0) << e.output;
  // The IMU the loop was given comes along (kestrel odometry --imu): every
  // 50 Hz sample over the exported sweeps, in order, with its attitude.
  const std::vector<ImuSample> imu = scanio::read_imu_file(dir + "/exported/imu.txt");
  ASSERT_GT(imu.size(), 10u) << e.output;
  EXPECT_NEAR(imu.back().t - imu.front().t, capture.map_stamp, 0.15);
  EXPECT_NEAR(static_cast<double>(imu.size()), 50.0 * (imu.back().t - imu.front().t) + 1.0, 2.0);
  for (size_t i = 1; i < imu.size(); ++i) ASSERT_GT(imu[i].t, imu[i - 1].t);
  EXPECT_TRUE(imu.front().has_orientation);
  EXPECT_NEAR(imu.front().specific_force.norm(), 9.81, 1.0);
  e = run_cli("map --plugin " + mapping + " --scans " + dir + "/exported --poses " + dir + "/poses.tum --params " +
              dir + "/flight.yaml --out " + dir + "/map_exported --quiet");
  ASSERT_EQ(e.status, 0) << e.output;
  std::vector<Vec3f> exported_centres;
  for (const LidarPoint& p : scanio::read_pcd_cloud(dir + "/map_exported/occupied.pcd").points)
    exported_centres.emplace_back(p.x, p.y, p.z);
  auto above_floor = [](const std::set<Key>& keys) {
    std::set<Key> out;
    for (const Key& k : keys)
      if (std::get<2>(k) >= 1) out.insert(k);
    return out;
  };
  const std::set<Key> exported = above_floor(voxel_keys(exported_centres, capture.resolution));
  const std::set<Key> flown = above_floor(flight);
  size_t common = 0;
  for (const Key& key : exported) common += flown.count(key);
  const double jaccard = static_cast<double>(common) / static_cast<double>(exported.size() + flown.size() - common);
  std::printf("%s: from the exported recording %zu occupied voxels above the floor, the flight %zu, %zu in common "
              "(Jaccard %.4f)\n", mapping.c_str(), exported.size(), flown.size(), common, jaccard);
  ASSERT_GT(flown.size(), 500u);
  EXPECT_GT(jaccard, 0.98);
}

INSTANTIATE_TEST_SUITE_P(Plugins, MapFlight, ::testing::Values("voxel_window", "octomap"));
