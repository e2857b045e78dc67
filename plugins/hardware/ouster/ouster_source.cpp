// OusterSource: feed -> decoders -> sweep assembler and IMU samples, on the
// flight clock (see ouster_source.hpp).
#include "ouster_source.hpp"

#include "pcap_reader.hpp"
#include "udp_receiver.hpp"

namespace kestrel::ouster {

uint16_t lidar_port_of(const OusterSourceConfig& c, const SensorInfo& s) {
  return uint16_t(c.lidar_port > 0 ? c.lidar_port : s.udp_port_lidar);
}
uint16_t imu_port_of(const OusterSourceConfig& c, const SensorInfo& s) {
  return uint16_t(c.imu_port > 0 ? c.imu_port : s.udp_port_imu);
}

namespace {
std::vector<uint16_t> ports_of(const OusterSourceConfig& c, const SensorInfo& s) {
  const uint16_t lidar = lidar_port_of(c, s), imu = imu_port_of(c, s);
  if (c.imu && lidar == imu)
    throw std::runtime_error("the Ouster lidar and IMU ports are both " + std::to_string(lidar) + " (metadata '" +
                             s.source + "' and the configured ports)");
  return c.imu ? std::vector<uint16_t>{lidar, imu} : std::vector<uint16_t>{lidar};
}

std::unique_ptr<PacketFeed> open_feed(const OusterSourceConfig& c, const SensorInfo& s) {
  if (c.input == OusterSourceConfig::Input::Pcap) {
    if (c.pcap.empty()) throw std::runtime_error("the Ouster input reads a pcap but no pcap file was given");
    return std::make_unique<PcapReader>(c.pcap, ports_of(c, s));
  }
  return std::make_unique<UdpFeed>(ports_of(c, s), c.bind_address);
}
}  // namespace

OusterSource::OusterSource(const OusterSourceConfig& config)
    : OusterSource(config, load_metadata(config.metadata), nullptr) {}

OusterSource::OusterSource(const OusterSourceConfig& config, SensorInfo sensor, std::unique_ptr<PacketFeed> feed)
    : config_(config),
      sensor_(std::move(sensor)),
      feed_(feed ? std::move(feed) : open_feed(config, sensor_)),
      imu_stamps_("IMU", config.max_time_jump),
      R_base_imu_(config.lidar_extrinsic.linear() * sensor_.imu_to_sensor.linear()),
      lidar_port_(lidar_port_of(config, sensor_)),
      imu_port_(imu_port_of(config, sensor_)) {
  assembler_ = std::make_unique<SweepAssembler>(sensor_, clock_, config.max_time_jump);
}

std::optional<double> OusterSource::decode(const Datagram& d, double t_start) {
  try {
    uint64_t ns = 0;
    if (d.port == lidar_port_) {
      decode_lidar_packet(d.payload.data(), d.payload.size(), sensor_, &lidar_);
      bool any = false;
      for (const ColumnData& c : lidar_.columns)
        if (c.valid && sensor_.in_window(c.measurement_id)) {
          ns = c.timestamp_ns;
          any = true;
          break;
        }
      if (!any) return std::nullopt;
    } else if (config_.imu && d.port == imu_port_) {
      imu_packet_ = decode_imu_packet(d.payload.data(), d.payload.size());
      // The gyro's read time: the rate a deskew integrates is the gyro's.
      ns = imu_packet_.gyro_ns;
    } else {
      return std::nullopt;
    }
    if (!clock_.started()) clock_.start(ns, t_start);
    return clock_.to_flight(ns);
  } catch (const PacketError& e) {
    throw std::runtime_error("Ouster " + feed_->where(d) + ": " + e.what());
  }
}

void OusterSource::absorb(const Datagram& d) {
  try {
    if (d.port == lidar_port_) {
      if (!clock_.started()) return;  // no valid column yet: nothing to place in time
      assembler_->add(lidar_, &done_scans_);
    } else if (config_.imu && d.port == imu_port_) {
      ++imu_packets_;
      imu_stamps_.check(imu_packet_.gyro_ns);
      done_imu_.push_back(to_imu_sample(imu_packet_, clock_.to_flight(imu_packet_.gyro_ns), R_base_imu_));
    } else {
      ++other_datagrams_;
    }
  } catch (const TimeError& e) {
    throw std::runtime_error("Ouster " + feed_->where(d) + ": " + e.what());
  }
}

bool OusterSource::step(std::vector<Scan>* scans, std::vector<ImuSample>* imu) {
  if (pending_) {
    absorb(*pending_);
    pending_.reset();
  } else {
    Datagram d;
    if (!feed_->next(&d)) {
      if (feed_->ended() && !flushed_) {
        assembler_->finish(&done_scans_);
        flushed_ = true;
      }
      for (Scan& s : done_scans_) scans->push_back(std::move(s));
      done_scans_.clear();
      return false;
    }
    decode(d, 0.0);
    absorb(d);
  }
  for (Scan& s : done_scans_) scans->push_back(std::move(s));
  for (const ImuSample& s : done_imu_) imu->push_back(s);
  done_scans_.clear();
  done_imu_.clear();
  return true;
}

void OusterSource::advance(double t_end, SensorSink& sink) {
  const bool live = config_.input == OusterSourceConfig::Input::Udp;
  for (;;) {
    if (pending_) {
      if (pending_t_ > t_end) break;
      absorb(*pending_);
      pending_.reset();
    }
    Datagram d;
    if (!feed_->next(&d)) {
      if (feed_->ended() && !flushed_) {
        assembler_->finish(&done_scans_);
        flushed_ = true;
      }
      break;
    }
    // A capture is read no further than t_end; what a live socket holds has
    // already happened and is taken whole.
    const std::optional<double> t = decode(d, live ? t_end : 0.0);
    if (!live && t && *t > t_end) {
      pending_ = std::move(d);
      pending_t_ = *t;
      break;
    }
    absorb(d);
  }
  for (Scan& s : done_scans_) scan_queue_.push_back(std::move(s));
  for (const ImuSample& s : done_imu_) imu_queue_.push_back(s);
  done_scans_.clear();
  done_imu_.clear();
  // In time order, each when its stamp (a sweep: its end) is reached.
  for (;;) {
    const double ti = imu_queue_.empty() ? INFINITY : imu_queue_.front().t;
    const double ts = scan_queue_.empty() ? INFINITY : scan_queue_.front().end_time();
    if (std::min(ti, ts) > t_end) break;
    if (ti <= ts) {
      sink.on_imu(imu_queue_.front());
      imu_queue_.pop_front();
    } else {
      sink.on_scan(std::make_shared<Scan>(std::move(scan_queue_.front())));
      scan_queue_.pop_front();
    }
  }
}

bool OusterSource::finished() const {
  return feed_->ended() && flushed_ && !pending_ && scan_queue_.empty() && imu_queue_.empty() &&
         done_scans_.empty() && done_imu_.empty();
}

Json OusterSource::report() const {
  const SweepStats& s = assembler_->stats();
  return {{"profile", to_string(sensor_.profile)},
          {"lidar_mode", std::to_string(sensor_.columns_per_frame) + "x" + std::to_string(sensor_.rate_hz)},
          {"beams", sensor_.pixels_per_column},
          {"lidar_packets", s.packets},
          {"sweeps", s.sweeps},
          {"incomplete_sweeps", s.incomplete_sweeps},
          {"missing_columns", s.missing_columns},
          {"lost_sweeps", s.lost_sweeps},
          {"fragments_dropped", s.fragments_dropped},
          {"invalid_columns", s.invalid_columns},
          {"repeated_columns", s.repeated_columns},
          {"imu_packets", imu_packets_},
          {"sensor_time_origin_ns", clock_.origin_ns()}};
}

}  // namespace kestrel::ouster
