// The sensor's metadata JSON in both layouts, and the messages for a file
// that lacks or garbles what Kestrel needs.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "sensor_info.hpp"
#include "synthetic_ouster.hpp"

using namespace kestrel;
using namespace kestrel::ouster;
using namespace kestrel::ouster::testing;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_metadata(text, "os1.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
std::string without(const std::string& key) {
  nlohmann::json j = nlohmann::json::parse(SyntheticSensor().metadata_json());
  j.erase(key);
  return j.dump();
}
std::string with(const std::string& key, const nlohmann::json& v) {
  nlohmann::json j = nlohmann::json::parse(SyntheticSensor().metadata_json());
  j[key] = v;
  return j.dump();
}
}  // namespace

TEST(OusterMetadata, FlatAndNestedLayoutsGiveTheSameSensor) {
  SyntheticSensor syn;
  syn.profile = WireProfile::Rng19;
  syn.window = {10, 400};
  for (bool nested : {false, true}) {
    const SensorInfo s = parse_metadata(syn.metadata_json(nested), "m.json");
    EXPECT_EQ(s.profile, Profile::Rng19Rfl8Sig16Nir16) << nested;
    EXPECT_EQ(s.columns_per_frame, 512);
    EXPECT_EQ(s.rate_hz, 10);
    EXPECT_EQ(s.pixels_per_column, 32);
    EXPECT_EQ(s.columns_per_packet, 16);
    EXPECT_EQ(s.column_window[0], 10);
    EXPECT_EQ(s.column_window[1], 400);
    EXPECT_EQ(s.window_columns(), 391);
    EXPECT_EQ(s.beam_altitude_deg, syn.altitude_deg());
    EXPECT_EQ(s.beam_azimuth_deg, syn.azimuth_deg());
    EXPECT_DOUBLE_EQ(s.lidar_origin_to_beam_origin_mm, 15.806);
    EXPECT_TRUE(s.lidar_to_sensor.isApprox(syn.lidar_to_sensor(), 1e-12));
    EXPECT_NEAR(s.imu_to_sensor.translation().y(), -0.011775, 1e-12);
    EXPECT_EQ(s.prod_line, "OS-1-32");
    EXPECT_EQ(s.udp_port_lidar, 7502);
  }
}

TEST(OusterMetadata, OldFirmwareWithoutAProfileIsLegacy) {
  nlohmann::json j = nlohmann::json::parse(SyntheticSensor().metadata_json());
  j["data_format"].erase("udp_profile_lidar");
  j["data_format"].erase("column_window");
  const SensorInfo s = parse_metadata(j.dump(), "old.json");
  EXPECT_EQ(s.profile, Profile::Legacy);
  EXPECT_EQ(s.window_columns(), 512);
}

TEST(OusterMetadata, AWrappingColumnWindowCountsAcrossMeasurementIdZero) {
  SyntheticSensor syn;
  syn.window = {500, 20};
  const SensorInfo s = parse_metadata(syn.metadata_json(), "m.json");
  EXPECT_EQ(s.window_columns(), 33);
  EXPECT_EQ(s.window_position(500), 0);
  EXPECT_EQ(s.window_position(0), 12);
  EXPECT_TRUE(s.in_window(20));
  EXPECT_FALSE(s.in_window(21));
}

TEST(OusterMetadata, MissingOrMalformedFieldsAreNamedWithTheFile) {
  struct Case {
    std::string text, expected;
  };
  const Case cases[] = {
      {without("beam_altitude_angles"), "missing 'beam_altitude_angles' (at the top level or in 'beam_intrinsics')"},
      {without("lidar_to_sensor_transform"), "missing 'lidar_to_sensor_transform'"},
      {without("lidar_mode"), "missing 'lidar_mode'"},
      {without("data_format"), "missing 'pixels_per_column'"},
      {with("beam_azimuth_angles", {1, 2, 3}), "'beam_azimuth_angles' (at the top level or in 'beam_intrinsics') has 3 values, expected 32"},
      {with("lidar_mode", "fast"), "lidar_mode \"fast\" is not of the form COLUMNSxRATE"},
      {with("lidar_mode", "1024x10"), "columns_per_frame 512 disagrees with lidar_mode '1024x10'"},
      {with("lidar_origin_to_beam_origin_mm", "far"), "'lidar_origin_to_beam_origin_mm' (at the top level or in 'beam_intrinsics') is not a number"},
      {with("lidar_to_sensor_transform", std::vector<double>(16, 2.0)), "is not a rigid transform"},
      {with("udp_profile_lidar", "RNG15_RFL8_NIR8"), "udp_profile_lidar 'RNG15_RFL8_NIR8' is not supported"},
      {"{ not json", "is not JSON"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_NE(e.find("os1.json"), std::string::npos) << e;
    EXPECT_NE(e.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << e;
  }
  try {
    load_metadata("/nonexistent/os1.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open Ouster metadata '/nonexistent/os1.json'"), std::string::npos);
  }
}
