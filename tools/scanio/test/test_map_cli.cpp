// `kestrel map` through the CLI on sweeps of a box room: the files it writes
// are readable by PCL and OctoMap and put every occupied voxel on the room's
// faces (so poses and extrinsic were applied), and every bad input stops it
// with its message and a non-zero exit before anything is mapped.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "box_room_scans.hpp"
#include "cli_runner.hpp"
#include "kitti_io.hpp"
#include "sequence.hpp"
#include "tum_io.hpp"

#ifdef KESTREL_TEST_OCTOMAP
#include <octomap/OcTree.h>
#endif

using namespace kestrel;
using kestrel::testing::plugin_built;
using kestrel::testing::run_cli;
namespace fs = std::filesystem;

namespace {
std::string temp_dir(const std::string& name) { return kestrel::testing::fresh_test_dir("map_cli", name); }

// The LiDAR 12 cm below and 5 cm ahead of the base, yawed by 45 degrees.
Iso3 mount() {
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(0.05, 0.0, -0.12);
  T.linear() = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix();
  return T;
}

// base_link in map at time t: 0.5 m/s along x, turning at 0.4 rad/s.
Pose base_at(double t) {
  Pose p;
  p.position = Vec3(-3.0 + 0.5 * t, 0.5, 1.5);
  p.orientation = Quat(Eigen::AngleAxisd(0.4 * t, Vec3::UnitZ()));
  return p;
}

// `n` sweeps of the box room and the base poses at 20 Hz (so that each
// sweep's end is interpolated between two of them), as groundtruth.txt.
struct RoomSequence {
  std::string dir, poses;
  std::vector<Scan> scans;
};

RoomSequence room_sequence(const std::string& dir, int n, scanio::ScanFormat format = scanio::ScanFormat::Pcd) {
  const kestrel::testing::BoxRoom room;
  scanio::SequenceMeta meta;
  meta.lidar_extrinsic = mount();
  RoomSequence seq{dir + "/scans", dir + "/scans/groundtruth.txt", {}};
  scanio::SequenceWriter w(seq.dir, format, meta);
  for (int k = 0; k < n; ++k) {
    const double stamp = 0.1 * k;
    seq.scans.push_back(room.sweep(base_at(stamp + 0.1).iso() * mount(), stamp));
    w.write(seq.scans.back());
  }
  w.finish();
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 2 * n + 2; ++k) poses.push_back({0.05 * k + 0.025, base_at(0.05 * k + 0.025)});
  odom::write_tum(seq.poses, poses);
  return seq;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return in ? nlohmann::json::parse(in) : nlohmann::json();
}

std::vector<Vec3f> read_points(const std::string& path, scanio::ScanFormat format) {
  std::vector<Vec3f> out;
  const scanio::CloudFile c =
      format == scanio::ScanFormat::Pcd ? scanio::read_pcd_cloud(path) : scanio::read_ply_cloud(path);
  for (const LidarPoint& p : c.points) out.emplace_back(p.x, p.y, p.z);
  return out;
}

void expect_on_faces(const std::vector<Vec3f>& centres, double resolution) {
  const kestrel::testing::BoxRoom room;
  size_t off = 0;
  // A face's voxels have their centres within half a voxel of it (one voxel at an edge of the grid).
  for (const Vec3f& c : centres) off += room.distance_to_faces(c.cast<double>()) > resolution ? 1 : 0;
  EXPECT_EQ(off, 0u) << "of " << centres.size() << " occupied voxels";
}

// Nothing was written: the run stopped before mapping.
void expect_nothing_written(const std::string& out) {
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  EXPECT_FALSE(fs::exists(out + "/occupied.pcd"));
}
}  // namespace

TEST(MapCli, OctomapWritesReadableBtPcdAndPlyOnTheRoomsFaces) {
  if (!plugin_built("mapping", "octomap")) GTEST_SKIP() << "octomap plugin not built";
  const std::string dir = temp_dir("octomap");
  const RoomSequence seq = room_sequence(dir, 20);
  const std::string out = dir + "/out";
  const auto r = run_cli("map --plugin octomap --scans " + seq.dir + " --poses " + seq.poses + " --out " + out +
                         " resolution=0.2 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("20 of 20 scans mapped"), std::string::npos) << r.output;

  // PCL reads both files back, with the same points.
  const std::vector<Vec3f> pcd = read_points(out + "/occupied.pcd", scanio::ScanFormat::Pcd);
  const std::vector<Vec3f> ply = read_points(out + "/occupied.ply", scanio::ScanFormat::Ply);
  ASSERT_GT(pcd.size(), 2000u);
  ASSERT_EQ(ply.size(), pcd.size());
  for (size_t i = 0; i < pcd.size(); ++i) ASSERT_EQ(pcd[i], ply[i]) << "point " << i;
  expect_on_faces(pcd, 0.2);

  const nlohmann::json s = read_json(out + "/summary.json");
  ASSERT_TRUE(s.contains("voxels_occupied")) << s.dump();
  EXPECT_EQ(s["voxels_occupied"].get<size_t>(), pcd.size());
  EXPECT_EQ(s["scans_mapped"].get<size_t>(), 20u);
  EXPECT_GT(s["insert_ms"]["median"].get<double>(), 0.0);
  EXPECT_GE(s["insert_ms"]["p95"].get<double>(), s["insert_ms"]["median"].get<double>());

#ifdef KESTREL_TEST_OCTOMAP
  // OctoMap reads the tree back, and it holds the same occupied voxels.
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(out + "/map.bt"));
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.2);
  size_t occupied = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    if (tree.isNodeOccupied(*it)) occupied += static_cast<size_t>(std::lround(std::pow(it.getSize() / 0.2, 3)));
  EXPECT_EQ(occupied, pcd.size());
  for (const Vec3f& c : pcd) {
    const octomap::OcTreeNode* node = tree.search(c.x(), c.y(), c.z());
    ASSERT_TRUE(node && tree.isNodeOccupied(node)) << c.transpose();
  }
#endif
}

TEST(MapCli, KittiPosesPairWithScansByRow) {
  if (!plugin_built("mapping", "voxel_window")) GTEST_SKIP() << "voxel_window plugin not built";
  const std::string dir = temp_dir("kitti");
  const RoomSequence seq = room_sequence(dir, 12, scanio::ScanFormat::Bin);
  std::vector<Pose> rows;
  for (const Scan& s : seq.scans) rows.push_back(base_at(s.end_time()));
  odom::write_kitti(dir + "/poses.txt", rows);
  const std::string out = dir + "/out";
  auto r = run_cli("map --plugin voxel_window --scans " + seq.dir + " --poses " + dir + "/poses.txt --out " + out +
                   " resolution=0.2 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<Vec3f> pcd = read_points(out + "/occupied.pcd", scanio::ScanFormat::Pcd);
  ASSERT_GT(pcd.size(), 1000u);
  expect_on_faces(pcd, 0.2);
  EXPECT_FALSE(fs::exists(out + "/map.bt")) << "voxel_window has no native format";

  rows.pop_back();
  odom::write_kitti(dir + "/short.txt", rows);
  r = run_cli("map --plugin voxel_window --scans " + seq.dir + " --poses " + dir + "/short.txt --out " + dir +
              "/out_short --quiet");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("has 11 poses but the sequence has 12 scans: mismatched counts"), std::string::npos)
      << r.output;
  expect_nothing_written(dir + "/out_short");
}

TEST(MapCli, EveryBadInputStopsBeforeAnyScanIsMapped) {
  if (!plugin_built("mapping", "voxel_window")) GTEST_SKIP() << "voxel_window plugin not built";
  const std::string dir = temp_dir("errors");
  const RoomSequence seq = room_sequence(dir, 6);
  const std::string out = dir + "/out";
  const std::string base = "map --plugin voxel_window --scans " + seq.dir + " --out " + out + " ";
  struct Case {
    std::string args, message;
  };
  // Poses that end 0.15 s before the last scan does.
  std::vector<StampedPose> short_track;
  for (int k = 0; k <= 9; ++k) short_track.push_back({0.05 * k + 0.025, base_at(0.05 * k + 0.025)});
  odom::write_tum(dir + "/short.tum", short_track);
  std::ofstream(dir + "/bad.tum") << "0.1 0 0 0 0 0 0 1\n0.2 0 0 0 0 0 1\n";
  std::ofstream(dir + "/params.yaml") << "mapping:\n  plugin: voxel_window\n  params:\n    window_scans: 0\n";
  std::vector<Case> cases = {
      {"--poses " + dir + "/short.tum",
       "covers [0.025000, 0.475000] s but scan file '" + seq.dir + "/000004.pcd' ends at 0.500000 s: the time stamps do "
       "not cover the scans"},
      {"--poses " + dir + "/missing.tum", "missing.tum' cannot be opened"},
      {"--poses " + dir + "/bad.tum", "bad.tum' line 2: expected"},
      {"--poses " + seq.poses + " bogus=1", "mapping plugin 'voxel_window' has no parameter 'bogus'"},
      {"--poses " + seq.poses + " resolution=-1", "resolution: -1 is outside"},
      {"--poses " + seq.poses + " --params " + dir + "/params.yaml", "window_scans: 0 is outside"},
      {"--poses " + seq.poses + " --odometry mars", "either as --poses FILE or as --odometry NAME"},
      {"", "either as --poses FILE or as --odometry NAME"},
      {"--poses " + seq.poses + " --colour red", "unknown option '--colour'"},
  };
  if (plugin_built("odometry", "ground_truth"))
    cases.push_back({"--odometry ground_truth", "needs the simulator's ground truth"});
  for (const Case& c : cases) {
    const auto r = run_cli(base + c.args + " --quiet");
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    expect_nothing_written(out);
  }

  auto r = run_cli("map --plugin bogus --scans " + seq.dir + " --poses " + seq.poses + " --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("bogus"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("voxel_window"), std::string::npos) << "lists what there is:\n" << r.output;

  r = run_cli("map --plugin voxel_window --scans " + dir + "/nothing --poses " + seq.poses + " --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("nothing' does not exist"), std::string::npos) << r.output;

  // A scan file that is no PCD, after readable ones: found before the first is mapped
  // (its header is checked before PCL reads it).
  std::ofstream(seq.dir + "/000004.pcd") << "not a point cloud\n";
  r = run_cli(base + "--poses " + seq.poses);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("000004.pcd': header has no 'DATA' line"), std::string::npos) << r.output;
  expect_nothing_written(out);

  // times.txt with a stamp fewer than there are scans.
  fs::remove(seq.dir + "/000004.pcd");
  r = run_cli(base + "--poses " + seq.poses);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("mismatched counts"), std::string::npos) << r.output;
  expect_nothing_written(out);
}

// With --odometry the scans are mapped with the plugin's estimates (map =
// base_link at the first scan): moved into the room's frame by the first
// scan's true pose, the walls are where they are.
TEST(MapCli, OdometryRunAlongsideGivesTheTrajectoryAndAMapOnTheFaces) {
  if (!plugin_built("mapping", "voxel_window") || !plugin_built("odometry", "mars"))
    GTEST_SKIP() << "voxel_window or mars plugin not built";
  const std::string dir = temp_dir("odometry");
  const RoomSequence seq = room_sequence(dir, 20);
  const std::string out = dir + "/out";
  const auto r = run_cli("map --plugin voxel_window --scans " + seq.dir + " --odometry mars --out " + out +
                         " resolution=0.2 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto track = odom::read_tum(out + "/odometry.tum");
  const nlohmann::json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["scans_mapped"].get<size_t>(), track.size());
  EXPECT_EQ(s["scans_mapped"].get<size_t>() + s["scans_without_pose"].get<size_t>(), 20u);
  EXPECT_GE(track.size(), 15u);
  const Iso3 T_room_map = base_at(seq.scans.front().end_time()).iso();
  std::vector<Vec3f> in_room;
  for (const Vec3f& c : read_points(out + "/occupied.pcd", scanio::ScanFormat::Pcd))
    in_room.push_back((T_room_map * c.cast<double>()).cast<float>());
  ASSERT_GT(in_room.size(), 1000u);
  expect_on_faces(in_room, 0.3);
}
