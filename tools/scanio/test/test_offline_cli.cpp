// `kestrel eval-poses` against known answers, and the offline commands'
// error cases: each gives its message and a non-zero exit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "cli_runner.hpp"
#include "kitti_io.hpp"
#include "sequence.hpp"
#include "tum_io.hpp"

using namespace kestrel;
using kestrel::testing::run_cli;
namespace fs = std::filesystem;

namespace {
std::string temp_dir(const std::string& name) {
  const fs::path p = fs::path(KESTREL_BINARY_DIR) / "tests" / "offline_cli" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// A 3-D figure eight, 60 s at 10 Hz (about 50 m of path).
std::vector<StampedPose> figure_eight() {
  std::vector<StampedPose> out;
  for (int i = 0; i <= 600; ++i) {
    const double t = 0.1 * i, a = 2 * M_PI * t / 60.0;
    StampedPose s;
    s.t = 1000.0 + t;
    s.pose.position = Vec3(8 * std::sin(a), 4 * std::sin(2 * a), 2 + 0.5 * std::sin(3 * a));
    s.pose.orientation = Quat(Eigen::AngleAxisd(0.8 * std::sin(a), Vec3::UnitZ()) *
                              Eigen::AngleAxisd(0.05 * std::cos(a), Vec3::UnitX()));
    out.push_back(s);
  }
  return out;
}

std::vector<StampedPose> transformed(const std::vector<StampedPose>& in, const Iso3& T) {
  std::vector<StampedPose> out = in;
  for (auto& s : out) s.pose = Pose::from_iso(T * s.pose.iso());
  return out;
}

Iso3 some_transform() {
  Iso3 T = Iso3::Identity();
  T.linear() = (Eigen::AngleAxisd(1.1, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3::UnitY())).toRotationMatrix();
  T.translation() = Vec3(12.0, -3.0, 0.7);
  return T;
}

nlohmann::json eval(const std::string& ref, const std::string& est, const std::string& dir, const std::string& extra = "") {
  const auto r = run_cli("eval-poses " + ref + " " + est + " --json " + dir + "/eval.json " + extra);
  EXPECT_EQ(r.status, 0) << r.output;
  std::ifstream in(dir + "/eval.json");
  return in ? nlohmann::json::parse(in) : nlohmann::json();
}
}  // namespace

TEST(EvalPoses, AnExactlyTransformedCopyHasZeroErrorAndItsPlotIsMade) {
  const std::string dir = temp_dir("exact");
  const auto ref = figure_eight();
  odom::write_tum(dir + "/ref.tum", ref);
  odom::write_tum(dir + "/est.tum", transformed(ref, some_transform()));
  const auto j = eval(dir + "/ref.tum", dir + "/est.tum", dir, "--plot " + dir + "/plot.png");
  ASSERT_TRUE(j.contains("ate"));
  EXPECT_LT(j["ate"]["rmse"].get<double>(), 1e-6);
  EXPECT_LT(j["rpe"]["trans_rmse"].get<double>(), 1e-6);
  EXPECT_LT(j["drift"]["trans_percent"].get<double>(), 1e-6);
  EXPECT_EQ(j["pairs"].get<size_t>(), ref.size());
  EXPECT_GT(fs::file_size(dir + "/plot.png"), 1000u);
}

TEST(EvalPoses, PositionNoiseOfKnownSizeGivesItsRmse) {
  const std::string dir = temp_dir("noise");
  const auto ref = figure_eight();
  auto est = transformed(ref, some_transform());
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 0.02);
  for (auto& s : est) s.pose.position += Vec3(n(rng), n(rng), n(rng));
  odom::write_tum(dir + "/ref.tum", ref);
  odom::write_tum(dir + "/est.tum", est);
  const auto j = eval(dir + "/ref.tum", dir + "/est.tum", dir);
  // Isotropic 2 cm per axis: 2 sqrt(3) cm RMS.
  EXPECT_NEAR(j["ate"]["rmse"].get<double>(), 0.02 * std::sqrt(3.0), 0.003);
}

TEST(EvalPoses, KittiFilesPairByRowOrWithATimesFile) {
  const std::string dir = temp_dir("kitti");
  const auto ref = figure_eight();
  std::vector<Pose> a, b;
  for (const auto& s : ref) a.push_back(s.pose);
  for (const auto& s : transformed(ref, some_transform())) b.push_back(s.pose);
  odom::write_kitti(dir + "/ref.txt", a);
  odom::write_kitti(dir + "/est.txt", b);
  EXPECT_LT(eval(dir + "/ref.txt", dir + "/est.txt", dir)["ate"]["rmse"].get<double>(), 1e-6);
  // A TUM estimate against a KITTI reference stamped by a times file.
  std::ofstream times(dir + "/times.txt");
  times.precision(12);
  for (const auto& s : ref) times << s.t << "\n";
  times.close();
  odom::write_tum(dir + "/est.tum", transformed(ref, some_transform()));
  EXPECT_LT(eval(dir + "/ref.txt", dir + "/est.tum", dir, "--times " + dir + "/times.txt")["ate"]["rmse"].get<double>(),
            1e-6);
}

TEST(EvalPoses, MismatchedCountsUncoveredTimesAndUnreadableFilesAreErrors) {
  const std::string dir = temp_dir("errors");
  const auto ref = figure_eight();
  std::vector<Pose> a, b;
  for (const auto& s : ref) a.push_back(s.pose);
  b.assign(a.begin(), a.begin() + 100);
  odom::write_kitti(dir + "/ref.txt", a);
  odom::write_kitti(dir + "/short.txt", b);
  auto r = run_cli("eval-poses " + dir + "/ref.txt " + dir + "/short.txt");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("mismatched counts"), std::string::npos) << r.output;

  // The estimate runs 5 s past the reference's end.
  odom::write_tum(dir + "/ref.tum", std::vector<StampedPose>(ref.begin(), ref.end() - 50));
  odom::write_tum(dir + "/est.tum", ref);
  r = run_cli("eval-poses " + dir + "/ref.tum " + dir + "/est.tum");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("do not cover"), std::string::npos) << r.output;

  r = run_cli("eval-poses " + dir + "/missing.tum " + dir + "/est.tum");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("missing.tum' cannot be opened"), std::string::npos) << r.output;
}

TEST(OdometryCli, SequenceErrorsStopBeforeAnyScan) {
  const std::string dir = temp_dir("odometry_errors");
  scanio::SequenceWriter w(dir + "/scans", scanio::ScanFormat::Pcd, scanio::SequenceMeta{});
  Scan s;
  s.points.resize(10);
  for (int k = 0; k < 3; ++k) {
    s.stamp = 0.1 * k;
    w.write(s);
  }
  w.finish();
  std::ofstream(dir + "/scans/times.txt") << "0.0\n0.1\n";
  auto r = run_cli("odometry --plugin mars --scans " + dir + "/scans --out " + dir + "/poses.tum");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("has 2 stamps but"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mismatched counts"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/poses.tum"));

  r = run_cli("odometry --plugin mars --scans " + dir + "/nothing --out " + dir + "/poses.tum");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("nothing' does not exist"), std::string::npos) << r.output;

  r = run_cli("export-sequence " + dir + " --out " + dir + "/seq");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("flight.jsonl"), std::string::npos) << r.output;
}
