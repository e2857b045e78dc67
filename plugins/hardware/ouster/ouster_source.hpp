#pragma once
// One Ouster sensor as a source of sweeps and IMU samples, from a pcap
// capture or the live UDP stream: what the `ouster` hardware plugin wraps,
// and what another hardware plugin (a vehicle's autopilot plugin that also
// carries the LiDAR) or the offline tools can own in the same way.
//
// Time (sensor_clock.hpp): the first packet's sensor time is flight time 0
// for a pcap, and the flight clock of the advance() that drained it for a
// live sensor; stamps keep the sensor's intervals from there.
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "datagram.hpp"
#include "imu_packet.hpp"
#include "kestrel/slots/hardware.hpp"
#include "sensor_clock.hpp"
#include "sensor_info.hpp"
#include "sweep_assembler.hpp"

namespace kestrel::ouster {

struct OusterSourceConfig {
  enum class Input { Udp, Pcap };
  std::string metadata;  ///< the sensor's metadata JSON
  Input input = Input::Udp;
  std::string pcap;      ///< Input::Pcap
  int lidar_port = 0;    ///< 0: the metadata's udp_port_lidar (7502 if it has none)
  int imu_port = 0;      ///< 0: the metadata's udp_port_imu (7503)
  std::string bind_address;  ///< live: empty = all interfaces
  Iso3 lidar_extrinsic = Iso3::Identity();  ///< the sensor frame in base_link (IMU samples are rotated by it)
  double max_time_jump = 1.0;  ///< s between consecutive stamps of a stream before it is an error; 0: off
  bool imu = true;             ///< decode the IMU port
};

class OusterSource {
 public:
  /// Reads the metadata and opens the capture or binds the ports; throws
  /// std::runtime_error naming the file or port.
  explicit OusterSource(const OusterSourceConfig& config);
  /// The same over any feed (tests, another plugin's transport).
  OusterSource(const OusterSourceConfig& config, SensorInfo sensor, std::unique_ptr<PacketFeed> feed);

  /// Delivers every sweep (at its end time) and IMU sample stamped at or
  /// before t_end: a pcap is decoded up to there, a live feed drained.
  /// Throws std::runtime_error naming the file and record (or port) for a
  /// packet that is malformed, does not fit the metadata, or whose stamps go
  /// backwards or jump.
  void advance(double t_end, SensorSink& sink);
  /// Decodes one datagram and appends what it completed; false once a
  /// capture has ended (the last sweep then flushed). For the offline tools.
  bool step(std::vector<Scan>* scans, std::vector<ImuSample>* imu);
  /// A capture whose every sweep and sample was delivered.
  bool finished() const;

  const SensorInfo& sensor() const { return sensor_; }
  const SweepStats& sweep_stats() const { return assembler_->stats(); }
  uint64_t imu_packets() const { return imu_packets_; }
  uint64_t other_datagrams() const { return other_datagrams_; }
  const SensorClock& clock() const { return clock_; }
  Json report() const;

 private:
  // Decodes `d` (starting the clock at `t_start` if it is the first) and
  // returns its time; nullopt for a packet with no valid column.
  std::optional<double> decode(const Datagram& d, double t_start);
  void absorb(const Datagram& d);  // feeds the decoded packet to the assembler / IMU queue

  OusterSourceConfig config_;
  SensorInfo sensor_;
  std::unique_ptr<PacketFeed> feed_;
  SensorClock clock_;
  std::unique_ptr<SweepAssembler> assembler_;
  StampCheck imu_stamps_;
  Mat3 R_base_imu_;
  uint16_t lidar_port_, imu_port_;
  LidarPacket lidar_;
  ImuPacket imu_packet_;
  std::optional<Datagram> pending_;  ///< decoded, later than the last t_end
  double pending_t_ = 0;
  bool flushed_ = false;
  std::vector<Scan> done_scans_;
  std::vector<ImuSample> done_imu_;
  std::deque<Scan> scan_queue_;
  std::deque<ImuSample> imu_queue_;
  uint64_t imu_packets_ = 0, other_datagrams_ = 0;
};

/// The ports the source listens on, from its config and the metadata.
uint16_t lidar_port_of(const OusterSourceConfig& c, const SensorInfo& s);
uint16_t imu_port_of(const OusterSourceConfig& c, const SensorInfo& s);

}  // namespace kestrel::ouster
