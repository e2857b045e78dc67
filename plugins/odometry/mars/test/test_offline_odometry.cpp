// `kestrel odometry` end to end, through the CLI and the plugin loader: the
// deskewed output of sweeps distorted by a known motion matches the
// undistorted sweeps; unreadable scans and bad parameters stop the run with
// a message naming them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"
#include "flight.hpp"
#include "imu_file.hpp"
#include "pose_file.hpp"
#include "sequence.hpp"

using namespace kestrel;
using kestrel::testing::run_cli;
namespace fs = std::filesystem;

namespace {
// One folder per process: two runs of the suite at once (a check running
// ctest beside a developer's) wrote into the same folders and read each
// other's half-written sequences.
std::string temp_dir(const std::string& name) {
  const fs::path p =
      fs::path(KESTREL_BINARY_DIR) / "tests" / "offline_odometry" / (name + "." + std::to_string(::getpid()));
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
  EXPECT_NE(r.output.find("000003.pcd': header has no 'DATA' line"), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(dir + "/poses.tum"), 0u) << "no half-written poses";
}

namespace {
// A short flight through the room, written as a sequence into a fresh folder (returned).
std::string room_sequence(const std::string& name, int scans, scanio::ScanFormat format) {
  const std::string dir = temp_dir(name);
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec = fast_flight(&world);
  write_sequence(&rec, scans, dir + "/scans", format);
  return dir;
}
}  // namespace

TEST(OfflineOdometry, UnknownOrOutOfRangeParametersAreRejected) {
  if (!plugin_built("mars")) GTEST_SKIP() << "mars plugin not built";
  const std::string dir = room_sequence("params", 2, scanio::ScanFormat::Bin);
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

// --params with a config that includes another, as the profiles and the
// paper pipeline do: the includes are merged as a flight merges them.
TEST(OfflineOdometry, ParameterFileIncludesAreMerged) {
  if (!plugin_built("mars")) GTEST_SKIP() << "mars plugin not built";
  const std::string dir = room_sequence("params_include", 3, scanio::ScanFormat::Pcd);
  const std::string base = "odometry --plugin mars --scans " + dir + "/scans --out " + dir + "/poses.tum --quiet ";
  // The bad value lives in the included file only: the error shows it was read.
  std::ofstream(dir + "/base.yaml") << "odometry:\n  params:\n    window_scans: 0\n    iterations: 2\n";
  std::ofstream(dir + "/top.yaml") << "include: base.yaml\nodometry:\n  params:\n    segments: 8\n";
  auto r = run_cli(base + "--params " + dir + "/top.yaml");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("window_scans: 0 is outside"), std::string::npos) << r.output;
  // The including file overrides the included one, and the flights' own configs load.
  std::ofstream(dir + "/fix.yaml") << "include: top.yaml\nodometry:\n  params:\n    window_scans: 3\n";
  r = run_cli(base + "--params " + dir + "/fix.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  // A mission config, two levels of includes down to the realistic profile.
  r = run_cli(base + "--params " + std::string(KESTREL_SOURCE_DIR) + "/configs/indoor_gate.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  std::ofstream(dir + "/cycle.yaml") << "include: cycle.yaml\n";
  r = run_cli(base + "--params " + dir + "/cycle.yaml");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("cycle.yaml"), std::string::npos) << r.output;
}

namespace {
std::string vec_words(const Iso3& T) {
  const Quat q(T.rotation());
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f", T.translation().x(), T.translation().y(),
                T.translation().z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}
// The "x y z qx qy qz qw:" line kestrel register prints.
Iso3 printed_pose(const std::string& out) {
  const size_t at = out.find("x y z qx qy qz qw:");
  EXPECT_NE(at, std::string::npos) << out;
  double v[7] = {0, 0, 0, 0, 0, 0, 1};
  if (at != std::string::npos)
    std::sscanf(out.c_str() + at, "x y z qx qy qz qw: %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4],
                &v[5], &v[6]);
  Iso3 T = Iso3::Identity();
  T.linear() = Quat(v[6], v[3], v[4], v[5]).normalized().toRotationMatrix();
  T.translation() = Vec3(v[0], v[1], v[2]);
  return T;
}
}  // namespace

// kestrel register: two sweeps of the room from known poses, a guess 0.5 m
// and 10 degrees off, through the CLI and the loader, for each plugin.
TEST(RegisterCli, TwoSweepsFromAGuessOffByHalfAMetreAndTenDegrees) {
  const synth::BoxWorld world = synth::box_room();
  Iso3 A = Iso3::Identity(), B = Iso3::Identity();
  A.translation() = Vec3(-2, 0, 1.5);
  B.translation() = Vec3(-1.4, 0.3, 1.55);
  B.linear() = Eigen::AngleAxisd(0.2, Vec3::UnitZ()).toRotationMatrix();
  synth::Flight fa, fb;
  fa.base = [A](double) { return A; };
  fb.base = [B](double) { return B; };
  synth::Recorder ra{&world, {}, fa}, rb{&world, {}, fb};
  rb.rng.seed(3);
  const std::string dir = temp_dir("register");
  scanio::write_scan(dir + "/target.pcd", ra.scan(0));
  scanio::write_scan(dir + "/source.pcd", rb.scan(0));
  const Iso3 truth = A.inverse() * B;
  Iso3 off = Iso3::Identity();
  off.linear() = Eigen::AngleAxisd(10 * M_PI / 180, Vec3::UnitZ()).toRotationMatrix();
  off.translation() = Vec3(0.3, -0.4, 0.0);
  for (const std::string plugin : {"mars", "gicp"}) {
    if (!plugin_built(plugin)) continue;
    const auto r = run_cli("register " + dir + "/target.pcd " + dir + "/source.pcd --plugin " + plugin +
                           " --initial " + vec_words(truth * off) + " --aligned-out " + dir + "/aligned_" + plugin +
                           ".pcd");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("register_scans"), std::string::npos) << r.output;  // the plugin's own pair registration
    const Iso3 d = truth.inverse() * printed_pose(r.output);
    EXPECT_LT(d.translation().norm(), 0.03) << plugin << "\n" << r.output;
    EXPECT_LT(Eigen::AngleAxisd(d.rotation()).angle(), 0.3 * M_PI / 180) << plugin << "\n" << r.output;
    EXPECT_TRUE(fs::exists(dir + "/aligned_" + plugin + ".pcd"));
  }
}

TEST(RegisterCli, BadArgumentsAreNamed) {
  const std::string dir = temp_dir("register_bad");
  EXPECT_NE(run_cli("register " + dir + "/a.pcd --plugin mars").status, 0);
  const auto few = run_cli("register a.pcd b.pcd --plugin mars --initial 1 2 3");
  EXPECT_NE(few.status, 0);
  EXPECT_NE(few.output.find("--initial takes 7 numbers"), std::string::npos) << few.output;
  const auto word = run_cli("register a.pcd b.pcd --plugin mars --initial 1 2 3 0 0 x 1");
  EXPECT_NE(word.output.find("'x' is not a finite number"), std::string::npos) << word.output;
  const auto missing = run_cli("register " + dir + "/none.pcd " + dir + "/none2.pcd --plugin mars");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.output.find("none.pcd"), std::string::npos) << missing.output;
}

// kestrel odometry --imu: the sequence's IMU file is read and handed over; a
// malformed one stops the run before any scan, naming the line.
TEST(OfflineOdometry, ImuFileIsUsedAndItsErrorsAreNamed) {
  if (!plugin_built("mars")) GTEST_SKIP() << "mars not built";
  const synth::BoxWorld world = synth::box_room();
  synth::Recorder rec = fast_flight(&world);
  const std::string dir = temp_dir("imu_seq");
  write_sequence(&rec, 6, dir + "/scans", scanio::ScanFormat::Bin);
  std::vector<ImuSample> imu;
  for (int i = 0; i <= 60; ++i) {
    ImuSample s;
    s.t = 0.01 * i;
    const Iso3 a = rec.flight.base(s.t), b = rec.flight.base(s.t + 1e-3);
    const Eigen::AngleAxisd w(a.rotation().transpose() * b.rotation());
    s.angular_velocity = w.axis() * (w.angle() / 1e-3);
    s.specific_force = a.rotation().transpose() * Vec3(0, 0, 9.81);
    s.has_orientation = false;
    imu.push_back(s);
  }
  scanio::write_imu_file(dir + "/imu.txt", imu);
  const auto ok = run_cli("odometry --plugin mars --scans " + dir + "/scans --out " + dir + "/poses.txt --imu " + dir +
                          "/imu.txt --quiet");
  ASSERT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("IMU samples used: 61 of 61"), std::string::npos) << ok.output;
  std::ofstream(dir + "/bad_imu.txt") << "0 0 0 0 0 0 9.8\n0.01 0 0 0 0 9.8\n";
  const auto bad = run_cli("odometry --plugin mars --scans " + dir + "/scans --out " + dir + "/poses2.txt --imu " +
                           dir + "/bad_imu.txt --quiet");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("bad_imu.txt', line 2"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir + "/poses2.txt"));
}
