// The synthetic Ouster (see synthetic_ouster.hpp).
#include "synthetic_ouster.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pcap_writer.hpp"

namespace kestrel::ouster::testing {

std::vector<double> SyntheticSensor::altitude_deg() const {
  std::vector<double> a;
  for (int i = 0; i < beams; ++i) a.push_back(fov_deg / 2 - fov_deg * i / (beams - 1));
  return a;
}

std::vector<double> SyntheticSensor::azimuth_deg() const {
  const double stagger[4] = {4.2, 1.4, -1.4, -4.2};
  std::vector<double> a;
  for (int i = 0; i < beams; ++i) a.push_back(stagger[i % 4]);
  return a;
}

Iso3 SyntheticSensor::lidar_to_sensor() const {
  Iso3 T = Iso3::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = Vec3(0, 0, 0.03618);
  return T;
}

std::string SyntheticSensor::metadata_json(bool nested) const {
  using nlohmann::json;
  const json l2s = {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1};
  const json i2s = {1, 0, 0, 6.253, 0, 1, 0, -11.775, 0, 0, 1, 7.645, 0, 0, 0, 1};
  const std::string profile = this->profile == WireProfile::Legacy ? "LEGACY" : "RNG19_RFL8_SIG16_NIR16";
  const std::string mode = std::to_string(columns) + "x" + std::to_string(rate);
  json format = {{"columns_per_frame", columns},
                 {"columns_per_packet", this->profile == WireProfile::Legacy ? 16 : columns_per_packet},
                 {"pixels_per_column", beams},
                 {"column_window", {window[0], window[1]}},
                 {"udp_profile_lidar", profile},
                 {"pixel_shift_by_row", std::vector<int>(size_t(beams), 0)}};
  if (!nested)
    return json{{"prod_line", "OS-1-" + std::to_string(beams)},
                {"lidar_mode", mode},
                {"beam_altitude_angles", altitude_deg()},
                {"beam_azimuth_angles", azimuth_deg()},
                {"lidar_origin_to_beam_origin_mm", n_mm},
                {"lidar_to_sensor_transform", l2s},
                {"imu_to_sensor_transform", i2s},
                {"data_format", format},
                {"udp_port_lidar", lidar_port},
                {"udp_port_imu", imu_port}}
        .dump(2);
  return json{{"sensor_info", {{"prod_line", "OS-1-" + std::to_string(beams)}}},
              {"config_params",
               {{"lidar_mode", mode}, {"udp_port_lidar", lidar_port}, {"udp_port_imu", imu_port},
                {"udp_profile_lidar", profile}}},
              {"beam_intrinsics",
               {{"beam_altitude_angles", altitude_deg()},
                {"beam_azimuth_angles", azimuth_deg()},
                {"lidar_origin_to_beam_origin_mm", n_mm}}},
              {"lidar_intrinsics", {{"lidar_to_sensor_transform", l2s}}},
              {"imu_intrinsics", {{"imu_to_sensor_transform", i2s}}},
              {"lidar_data_format", format}}
      .dump(2);
}

std::string SyntheticSensor::write_metadata(const std::string& path, bool nested) const {
  std::ofstream(path) << metadata_json(nested);
  return path;
}

void SyntheticOuster::beam(int i, int mid, Vec3* origin, Vec3* dir) const {
  // Encoder angle: 360 deg at measurement id 0, falling as the head turns.
  const double encoder = 2 * M_PI * (s_.columns - mid) / s_.columns;
  const double azimuth = encoder - s_.azimuth_deg()[size_t(i)] * M_PI / 180;
  const double altitude = s_.altitude_deg()[size_t(i)] * M_PI / 180;
  *origin = 1e-3 * s_.n_mm * Vec3(std::cos(encoder), std::sin(encoder), 0);
  *dir = Vec3(std::cos(altitude) * std::cos(azimuth), std::cos(altitude) * std::sin(azimuth), std::sin(altitude));
}

WireColumn SyntheticOuster::column(int k, int mid) const {
  WireColumn c;
  const double t = column_time(k, mid);
  c.timestamp_ns = ns(t);
  c.measurement_id = uint16_t(mid);
  c.frame_id = uint16_t(first_frame_id + k);
  c.encoder_count = uint32_t(mid * (90112 / s_.columns));
  const int a = s_.window[0], b = s_.window[1];
  c.valid = a <= b ? (mid >= a && mid <= b) : (mid >= a || mid <= b);
  const Iso3 T_world_lidar = pose_(t) * s_.lidar_to_sensor();
  for (int i = 0; i < s_.beams; ++i) {
    Vec3 o, d;
    beam(i, mid, &o, &d);
    const double r = scene_(T_world_lidar * o, T_world_lidar.linear() * d);
    c.range_mm.push_back(r > 0 ? uint32_t(std::llround(s_.n_mm + r * 1000)) : 0u);
    c.reflectivity.push_back(uint16_t(10 + i));
    c.signal.push_back(uint16_t(100 + i));
    c.near_ir.push_back(uint16_t(200 + i));
  }
  return c;
}

std::vector<TimedPacket> SyntheticOuster::lidar_packets(int frames) const {
  const int per = s_.profile == WireProfile::Legacy ? 16 : s_.columns_per_packet;
  std::vector<TimedPacket> out;
  for (int k = 0; k < frames; ++k)
    for (int m0 = 0; m0 < s_.columns; m0 += per) {
      std::vector<WireColumn> cols;
      for (int m = m0; m < m0 + per; ++m) cols.push_back(column(k, m));
      // A packet is sent once its last column is measured.
      out.push_back({column_time(k, m0 + per - 1), uint16_t(s_.lidar_port), lidar_packet(s_.profile, s_.beams, cols)});
    }
  return out;
}

std::vector<TimedPacket> SyntheticOuster::imu_packets(double duration, double rate_hz) const {
  std::vector<TimedPacket> out;
  const double h = 1e-3, g = 9.80665;
  for (int k = 0; k * (1.0 / rate_hz) < duration; ++k) {
    const double t = k / rate_hz;
    auto imu_pose = [&](double u) { return pose_(u) * imu_to_sensor; };
    const Iso3 A = imu_pose(t - h), B = imu_pose(t), C = imu_pose(t + h);
    const Eigen::AngleAxisd turn(A.linear().transpose() * C.linear());
    const Vec3 w = turn.axis() * turn.angle() / (2 * h);  // body rates
    const Vec3 acc = (A.translation() - 2 * B.translation() + C.translation()) / (h * h);
    const Vec3 f = B.linear().transpose() * (acc + Vec3(0, 0, g));  // specific force: +g up at rest
    WireImu p;
    p.sys_ns = p.accel_ns = p.gyro_ns = ns(t);
    for (int a = 0; a < 3; ++a) {
      p.accel_g[a] = float(f[a] / g);
      p.gyro_dps[a] = float(w[a] * 180 / M_PI);
    }
    out.push_back({t, uint16_t(s_.imu_port), imu_packet(p)});
  }
  return out;
}

std::vector<TimedPacket> SyntheticOuster::capture(int frames) const {
  std::vector<TimedPacket> all = lidar_packets(frames);
  const std::vector<TimedPacket> imu = imu_packets(double(frames) / s_.rate);
  all.insert(all.end(), imu.begin(), imu.end());
  std::stable_sort(all.begin(), all.end(), [](const TimedPacket& a, const TimedPacket& b) { return a.t < b.t; });
  return all;
}

void write_pcap(const std::string& path, const std::vector<TimedPacket>& packets, double t0) {
  PcapWriter w(path);
  w.arp(t0);
  for (const TimedPacket& p : packets) w.udp(p.port, p.payload, t0 + p.t);
}

}  // namespace kestrel::ouster::testing
