// Reads an Ouster sensor's metadata JSON into SensorInfo (layouts in
// sensor_info.hpp). Every field is looked up where either layout keeps it,
// so that a message can say where it was expected.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "sensor_info.hpp"

namespace kestrel::ouster {

const char* to_string(Profile p) {
  switch (p) {
    case Profile::Legacy:
      return "LEGACY";
    case Profile::Rng19Rfl8Sig16Nir16:
      return "RNG19_RFL8_SIG16_NIR16";
  }
  return "?";
}

int SensorInfo::window_columns() const {
  const int a = column_window[0], b = column_window[1];
  return a <= b ? b - a + 1 : columns_per_frame - a + b + 1;
}

int SensorInfo::window_position(int mid) const {
  return ((mid - column_window[0]) % columns_per_frame + columns_per_frame) % columns_per_frame;
}

namespace {
using nlohmann::json;

struct Fields {
  const json& root;
  const std::string& source;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("Ouster metadata '" + source + "': " + what);
  }
  // The field at the top level (flat layout) or inside `group` (nested layout).
  const json* find(const std::string& key, const std::string& group) const {
    if (root.contains(key)) return &root[key];
    if (!group.empty() && root.contains(group) && root[group].is_object() && root[group].contains(key))
      return &root[group][key];
    return nullptr;
  }
  std::string where(const std::string& key, const std::string& group) const {
    return "'" + key + "'" + (group.empty() ? "" : " (at the top level or in '" + group + "')");
  }
  const json& need(const std::string& key, const std::string& group) const {
    const json* j = find(key, group);
    if (!j) fail("missing " + where(key, group));
    return *j;
  }
  std::vector<double> numbers(const std::string& key, const std::string& group, size_t n_expected = 0) const {
    const json& j = need(key, group);
    if (!j.is_array()) fail(where(key, group) + " is not an array of numbers");
    std::vector<double> v;
    for (const json& x : j) {
      if (!x.is_number()) fail(where(key, group) + " holds a non-number: " + x.dump());
      v.push_back(x.get<double>());
      if (!std::isfinite(v.back())) fail(where(key, group) + " holds a non-finite number");
    }
    if (n_expected && v.size() != n_expected)
      fail(where(key, group) + " has " + std::to_string(v.size()) + " values, expected " + std::to_string(n_expected));
    return v;
  }
  double number(const std::string& key, const std::string& group) const {
    const json& j = need(key, group);
    if (!j.is_number()) fail(where(key, group) + " is not a number: " + j.dump());
    return j.get<double>();
  }
  int integer(const std::string& key, const std::string& group, int def, bool required) const {
    const json* j = find(key, group);
    if (!j) {
      if (required) fail("missing " + where(key, group));
      return def;
    }
    if (!j->is_number_integer()) fail(where(key, group) + " is not an integer: " + j->dump());
    return j->get<int>();
  }
  // A 4x4 row-major homogeneous matrix with its translation in mm, as metres.
  Iso3 transform(const std::string& key, const std::string& group, bool required) const {
    if (!find(key, group)) {
      if (required) fail("missing " + where(key, group));
      return Iso3::Identity();
    }
    const std::vector<double> m = numbers(key, group, 16);
    Iso3 T = Iso3::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) T.linear()(r, c) = m[size_t(4 * r + c)];
    T.translation() = Vec3(m[3], m[7], m[11]) * 1e-3;
    const Mat3 R = T.linear();
    if ((R * R.transpose() - Mat3::Identity()).norm() > 1e-3 || R.determinant() < 0)
      fail(where(key, group) + " is not a rigid transform (its 3x3 part is not a rotation)");
    return T;
  }
};

Profile parse_profile(const Fields& f, const json* j) {
  if (!j) return Profile::Legacy;  // FW before 2.2 has no profiles: its packets are what LEGACY names
  if (!j->is_string()) f.fail("'udp_profile_lidar' is not a string");
  const std::string s = j->get<std::string>();
  if (s == "LEGACY") return Profile::Legacy;
  if (s == "RNG19_RFL8_SIG16_NIR16") return Profile::Rng19Rfl8Sig16Nir16;
  f.fail("udp_profile_lidar '" + s + "' is not supported: Kestrel reads LEGACY and RNG19_RFL8_SIG16_NIR16 packets");
}
}  // namespace

SensorInfo parse_metadata(const std::string& text, const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    throw std::runtime_error("Ouster metadata '" + source + "' is not JSON: " + e.what());
  }
  if (!root.is_object()) throw std::runtime_error("Ouster metadata '" + source + "' is not a JSON object");
  const Fields f{root, source};
  SensorInfo s;
  s.source = source;
  if (const json* p = f.find("prod_line", "sensor_info"); p && p->is_string()) s.prod_line = p->get<std::string>();

  // lidar_mode "WxR": columns per rotation and rotations per second.
  const json& mode = f.need("lidar_mode", "config_params");
  const std::string m = mode.is_string() ? mode.get<std::string>() : "";
  int w = 0, r = 0;
  char x = 0;
  std::istringstream ms(m);
  if (!(ms >> w >> x >> r) || x != 'x' || w <= 0 || r <= 0)
    f.fail("lidar_mode " + mode.dump() + " is not of the form COLUMNSxRATE (e.g. \"1024x10\")");
  // Ouster's modes are 512 to 2048 columns at 10 or 20 Hz; the bounds keep a
  // garbled file from sizing tables by it.
  if (w > 4096 || r > 100) f.fail("lidar_mode '" + m + "' is beyond any Ouster sensor's (at most 4096x100)");
  s.rate_hz = r;

  const std::string fmt = root.contains("data_format") ? "data_format" : "lidar_data_format";
  s.columns_per_frame = f.integer("columns_per_frame", fmt, w, false);
  if (s.columns_per_frame != w)
    f.fail("columns_per_frame " + std::to_string(s.columns_per_frame) + " disagrees with lidar_mode '" + m + "'");
  s.pixels_per_column = f.integer("pixels_per_column", fmt, 0, true);
  s.columns_per_packet = f.integer("columns_per_packet", fmt, 16, false);
  if (s.pixels_per_column <= 0 || s.pixels_per_column > 512)
    f.fail("pixels_per_column " + std::to_string(s.pixels_per_column) + " is out of range");
  if (s.columns_per_packet <= 0 || s.columns_per_packet > s.columns_per_frame)
    f.fail("columns_per_packet " + std::to_string(s.columns_per_packet) + " is out of range");
  s.column_window = {0, s.columns_per_frame - 1};
  if (f.find("column_window", fmt)) {
    const std::vector<double> cw = f.numbers("column_window", fmt, 2);
    for (int k = 0; k < 2; ++k) {
      if (cw[size_t(k)] < 0 || cw[size_t(k)] >= s.columns_per_frame || cw[size_t(k)] != std::floor(cw[size_t(k)]))
        f.fail("column_window [" + std::to_string(cw[0]) + ", " + std::to_string(cw[1]) +
               "] is not a pair of measurement ids below columns_per_frame");
      s.column_window[size_t(k)] = int(cw[size_t(k)]);
    }
  }
  const json* prof = f.find("udp_profile_lidar", fmt);
  if (!prof) prof = f.find("udp_profile_lidar", "config_params");
  s.profile = parse_profile(f, prof);

  const size_t beams = size_t(s.pixels_per_column);
  s.beam_altitude_deg = f.numbers("beam_altitude_angles", "beam_intrinsics", beams);
  s.beam_azimuth_deg = f.numbers("beam_azimuth_angles", "beam_intrinsics", beams);
  s.lidar_origin_to_beam_origin_mm = f.number("lidar_origin_to_beam_origin_mm", "beam_intrinsics");
  if (s.lidar_origin_to_beam_origin_mm < 0) f.fail("lidar_origin_to_beam_origin_mm is negative");
  s.beam_origin_radial_mm = s.lidar_origin_to_beam_origin_mm;
  if (f.find("beam_to_lidar_transform", "beam_intrinsics")) {
    // Newer sensors give the beam origin as a transform: its x is the radial
    // offset, its z an offset along the spin axis.
    const std::vector<double> bt = f.numbers("beam_to_lidar_transform", "beam_intrinsics", 16);
    s.beam_origin_radial_mm = bt[3];
    s.beam_z_offset_mm = bt[11];
  }
  s.lidar_to_sensor = f.transform("lidar_to_sensor_transform", "lidar_intrinsics", true);
  s.imu_to_sensor = f.transform("imu_to_sensor_transform", "imu_intrinsics", false);
  s.udp_port_lidar = f.integer("udp_port_lidar", "config_params", 7502, false);
  s.udp_port_imu = f.integer("udp_port_imu", "config_params", 7503, false);
  for (const int port : {s.udp_port_lidar, s.udp_port_imu})
    if (port < 1 || port > 65535) f.fail("UDP port " + std::to_string(port) + " is not a port number");
  return s;
}

SensorInfo load_metadata(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open Ouster metadata '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_metadata(ss.str(), path);
}

}  // namespace kestrel::ouster
