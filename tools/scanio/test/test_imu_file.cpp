// The plain IMU file of `kestrel odometry --imu`: round trip, optional
// attitude, and errors that name the file and the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "imu_file.hpp"

using namespace kestrel;
using namespace kestrel::scanio;
namespace fs = std::filesystem;

namespace {
std::string temp_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(KESTREL_BINARY_DIR) / "tests" / "scanio";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}
void expect_error(const std::string& path, const std::string& fragment) {
  try {
    read_imu_file(path);
    FAIL() << "expected an error containing '" << fragment << "'";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(ImuFile, RoundTripsWithAndWithoutAttitude) {
  std::vector<ImuSample> in(2);
  in[0].t = 10.0;
  in[0].angular_velocity = Vec3(0.1, -0.2, 0.3);
  in[0].specific_force = Vec3(0.5, 0.0, 9.81);
  in[0].has_orientation = false;
  in[1].t = 10.01;
  in[1].orientation = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  const std::string path = temp_file("imu_roundtrip.txt", "");
  write_imu_file(path, in);
  const std::vector<ImuSample> out = read_imu_file(path);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[0].has_orientation);
  EXPECT_TRUE(out[1].has_orientation);
  EXPECT_NEAR(out[0].angular_velocity.z(), 0.3, 1e-9);
  EXPECT_NEAR(out[0].specific_force.z(), 9.81, 1e-9);
  EXPECT_NEAR(out[1].t, 10.01, 1e-9);
  EXPECT_NEAR(out[1].orientation.angularDistance(in[1].orientation), 0.0, 1e-8);
}

TEST(ImuFile, ReadsCommasTabsAndComments) {
  const std::string path = temp_file("imu_csv.txt", "# t,gx,gy,gz,ax,ay,az\n\n1.0,0,0,0.5,\t0,0,9.8\n1.1 0 0 0.5 0 0 9.8\n");
  const std::vector<ImuSample> s = read_imu_file(path);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[1].angular_velocity.z(), 0.5, 1e-12);
  EXPECT_FALSE(s[0].has_orientation);
}

TEST(ImuFile, ErrorsNameTheFileAndTheLine) {
  expect_error(temp_file("imu_short.txt", "1 0 0 0 0 0 9.8\n2 0 0 0 0 9.8\n"), "line 2: expected 7 numbers");
  expect_error(temp_file("imu_word.txt", "# header\n1 0 0 x 0 0 9.8\n"), "line 2: 'x' is not a finite number");
  expect_error(temp_file("imu_back.txt", "2 0 0 0 0 0 9.8\n1 0 0 0 0 0 9.8\n"), "line 2: time 1.000000 is before");
  expect_error(temp_file("imu_zeroq.txt", "1 0 0 0 0 0 9.8 0 0 0 0\n"), "line 1: the attitude quaternion is zero");
  expect_error(temp_file("imu_empty.txt", "# nothing\n"), "no samples");
  expect_error((fs::path(KESTREL_BINARY_DIR) / "no_such_imu.txt").string(), "cannot be read");
}
