#pragma once
// A synthetic Ouster for tests: its metadata JSON (either layout) and the
// packets it would send flying along a pose function through a scene given
// as a ray caster. Beam geometry is the one Ouster documents (the beam
// leaves its origin n mm out from the spin axis at the encoder angle), set
// up here on its own so that the decoder's projection is checked against it.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kestrel/types.hpp"
#include "packet_writer.hpp"

namespace kestrel::ouster::testing {

struct SyntheticSensor {
  int columns = 512, rate = 10, beams = 32;
  WireProfile profile = WireProfile::Legacy;
  int columns_per_packet = 16;  ///< RNG19 only; LEGACY always has 16
  double fov_deg = 45;          ///< beams spread evenly over +-fov/2
  double n_mm = 15.806;         ///< lidar_origin_to_beam_origin_mm
  std::array<int, 2> window{0, 511};
  int lidar_port = 7502, imu_port = 7503;

  std::vector<double> altitude_deg() const;  ///< beam 0 the top one, as Ouster orders them
  std::vector<double> azimuth_deg() const;   ///< the staggered offsets of an OS1
  /// Ouster's usual lidar_to_sensor: 180 deg about z, 36.18 mm up.
  Iso3 lidar_to_sensor() const;
  std::string metadata_json(bool nested_layout = false) const;
  /// Writes metadata_json() to `path` and returns the path.
  std::string write_metadata(const std::string& path, bool nested_layout = false) const;
};

/// Metres along the unit ray to the first surface; negative: nothing.
using RayCaster = std::function<double(const Vec3& origin, const Vec3& dir)>;
/// The sensor frame in the world at t (s since the capture's first column).
using SensorTrajectory = std::function<Iso3(double t)>;

struct TimedPacket {
  double t = 0;  ///< s since the first column
  uint16_t port = 0;
  std::vector<uint8_t> payload;
};

class SyntheticOuster {
 public:
  SyntheticOuster(SyntheticSensor sensor, RayCaster scene, SensorTrajectory pose, uint64_t t0_ns = 1'700'000'000ull * 1'000'000'000ull)
      : s_(std::move(sensor)), scene_(std::move(scene)), pose_(std::move(pose)), t0_ns_(t0_ns) {}

  /// Column `mid` of frame k (frame id first_frame_id + k, wrapping).
  WireColumn column(int k, int mid) const;
  /// The lidar packets of frames [0, frames), in order.
  std::vector<TimedPacket> lidar_packets(int frames) const;
  /// IMU packets at `rate_hz` over [0, duration).
  std::vector<TimedPacket> imu_packets(double duration, double rate_hz = 100) const;
  /// Both, merged in time order.
  std::vector<TimedPacket> capture(int frames) const;

  double column_time(int k, int mid) const { return (k * s_.columns + mid) / double(s_.rate * s_.columns); }
  uint64_t ns(double t) const { return t0_ns_ + uint64_t(std::llround(t * 1e9)); }
  /// Beam i of column `mid` in the lidar frame: where it leaves (m) and its unit direction.
  void beam(int i, int mid, Vec3* origin, Vec3* dir) const;

  uint16_t first_frame_id = 100;
  /// The metadata's imu_to_sensor_transform (an OS1's lever arm).
  Iso3 imu_to_sensor = Iso3(Eigen::Translation3d(0.006253, -0.011775, 0.007645));
  const SyntheticSensor& sensor() const { return s_; }

 private:
  SyntheticSensor s_;
  RayCaster scene_;
  SensorTrajectory pose_;
  uint64_t t0_ns_;
};

/// Writes packets as an Ethernet/IPv4/UDP pcap (fragmented at 1500 bytes).
void write_pcap(const std::string& path, const std::vector<TimedPacket>& packets, double t0 = 1.7e9);

}  // namespace kestrel::ouster::testing
