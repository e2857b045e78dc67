// `kestrel odometry` end to end, through the CLI and the plugin loader: the
// deskewed output of sweeps distorted by a known motion matches the
// undistorted sweeps; unreadable scans and bad parameters stop the run with
// a message naming them.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"
#include "flight.hpp"
#include "pose_file.hpp"
#include "sequence.hpp"

using namespace kestrel;
using kestrel::testing::run_cli;
namespace fs = std::filesystem;

namespace {
std::string temp_dir(const std::string& name) {
  const fs::path p = fs::path(KESTREL_BINARY_DIR) / "tests" / "offline_odometry" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

bool plugin_built(const std::string& name) {
  return fs::exists(std::string(KESTREL_PLUGIN_DIR) + "/libkestrel_odometry_" + name + ".so");
}

// The LiDAR 12 cm below and 5 cm ahead of the base, yawed by 45 degrees.
Iso3 mount() {
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(0.05, 0.0, -0.12);
  T.linear() = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix();
  return T;
}

// 1 m/s and 0.8 rad/s of yaw through a room: 10 cm and 4.6 deg per sweep.
synth::Recorder fast_flight(const synth::BoxWorld* world) {
  synth::Flight f = synth::line(Vec3(-4, -1, 1.5), Vec3(1, 0.2, 0), 1.0, 0.8);
  f.T_base_lidar = mount();
  return synth::Recorder{world, {}, f};
}

std::vector<Scan> write_sequence(synth::Recorder* rec, int n, const std::string& dir, scanio::ScanFormat format) {
  scanio::SequenceMeta meta;
  meta.lidar_extrinsic = mount();
  meta.bin_layout = scanio::BinLayout::Xyzit;
  scanio::SequenceWriter w(dir, format, meta);
  std::vector<Scan> scans;
  for (int k = 0; k < n; ++k) {
    scans.push_back(rec->scan(k));
    w.write(scans.back());
  }
  w.finish();
  return scans;
}

struct Case {
  std::string plugin, format;
};
class OfflineDeskew : public ::testing::TestWithParam<Case> {};
}  // namespace

TEST_P(OfflineDeskew, DeskewedOutputMatchesTheUndistortedScan) {
  const Case c = GetParam();
  if (!plugin_built(c.plugin)) GTEST_SKIP() << c.plugin << " plugin not built";
  const std::string dir = temp_dir(c.plugin + "_" + c.format);
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec = fast_flight(&world);
  const std::vector<Scan> scans = write_sequence(&rec, 25, dir + "/scans", scanio::parse_format(c.format));
  const auto r = run_cli("odometry --plugin " + c.plugin + " --scans " + dir + "/scans --out " + dir +
                         "/poses.tum --deskewed-out " + dir + "/deskewed --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(odom::read_pose_track(dir + "/poses.tum").poses.size(), scans.size());

  const scanio::ScanSequence desk(dir + "/deskewed");
  ASSERT_EQ(desk.size(), scans.size());
  EXPECT_EQ(desk.format(), scanio::parse_format(c.format));
  const synth::PoseFunction lidar = rec.flight.lidar();
  // The last sweeps, once the odometry knows the motion: every point where
  // the sensor at the sweep's end would have measured it.
  for (size_t k = scans.size() - 5; k < scans.size(); ++k) {
    const Scan& raw = scans[k];
    const Scan out = desk.read(k);
    ASSERT_EQ(out.points.size(), raw.points.size());
    const Iso3 T_end_inv = lidar(raw.end_time()).inverse();
    double sq = 0, sq_raw = 0;
    for (size_t i = 0; i < raw.points.size(); ++i) {
      const LidarPoint& p = raw.points[i];
      const Vec3 measured(p.x, p.y, p.z);
      const Vec3 truth = T_end_inv * lidar(raw.stamp + p.time) * measured;
      sq += (Vec3(out.points[i].x, out.points[i].y, out.points[i].z) - truth).squaredNorm();
      sq_raw += (measured - truth).squaredNorm();
    }
    const double rms = std::sqrt(sq / raw.points.size()), rms_raw = std::sqrt(sq_raw / raw.points.size());
    std::printf("%s scan %zu: deskewed %.4f m RMS from the undistorted scan, raw %.4f m\n", c.plugin.c_str(), k, rms,
                rms_raw);
    EXPECT_LT(rms, 0.02) << c.plugin << " scan " << k << ": raw distortion " << rms_raw << " m";
    EXPECT_GT(rms_raw, 0.1) << "the distortion was real";
  }
}

INSTANTIATE_TEST_SUITE_P(Plugins, OfflineDeskew,
                         ::testing::Values(Case{"mars", "pcd"}, Case{"gicp", "ply"}, Case{"mars", "bin"}),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.plugin + "_" + i.param.format; });

TEST(OfflineOdometry, UnreadableScanFileStopsTheRunNamingIt) {
  if (!plugin_built("mars")) GTEST_SKIP() << "mars plugin not built";
  const std::string dir = temp_dir("unreadable");
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec = fast_flight(&world);
  write_sequence(&rec, 5, dir + "/scans", scanio::ScanFormat::Pcd);
  std::ofstream(dir + "/scans/000003.pcd") << "not a point cloud\n";
  const auto r = run_cli("odometry --plugin mars --scans " + dir + "/scans --out " + dir + "/poses.tum --quiet");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("000003.pcd': PCL could not read it"), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(dir + "/poses.tum"), 0u) << "no half-written poses";
}

TEST(OfflineOdometry, UnknownOrOutOfRangeParametersAreRejected) {
  if (!plugin_built("mars")) GTEST_SKIP() << "mars plugin not built";
  const std::string dir = temp_dir("params");
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec = fast_flight(&world);
  write_sequence(&rec, 2, dir + "/scans", scanio::ScanFormat::Bin);
  const std::string base = "odometry --plugin mars --scans " + dir + "/scans --out " + dir + "/poses.tum ";
  auto r = run_cli(base + "bogus=1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("odometry plugin 'mars' has no parameter 'bogus'"), std::string::npos) << r.output;
  r = run_cli(base + "levels=99");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("levels: 99 is outside"), std::string::npos) << r.output;
  std::ofstream(dir + "/params.yaml") << "odometry:\n  plugin: mars\n  params:\n    window_scans: 0\n";
  r = run_cli(base + "--params " + dir + "/params.yaml");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("window_scans: 0 is outside"), std::string::npos) << r.output;
}
