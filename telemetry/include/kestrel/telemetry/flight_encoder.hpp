#pragma once
// Turns what the executive observes into messages of the published channels
// (channels.hpp), JSON-encoded, time-stamped with the executive's clock, and
// hands them to a sink (the live server, the MCAP writer). Rates are thinned
// here, once, so that live and recorded views agree.
#include <cstdint>
#include <string>
#include <vector>

#include "kestrel/flight_observer.hpp"

namespace kestrel::telemetry {

class MessageSink {
 public:
  virtual ~MessageSink() = default;
  virtual void publish(const std::string& topic, uint64_t log_time_ns, std::string payload) = 0;
};

struct EncoderOptions {
  int scan_every = 1;          ///< publish every n-th LiDAR sweep (0 = none)
  /// A sweep is thinned (every k-th point) to at most this many points: a
  /// viewer's picture needs far fewer than odometry does, and JSON is large.
  size_t max_scan_points = 20000;
  double map_period = 1.0;     ///< s between obstacle-map messages
  double state_period = 0.05;  ///< s between pose / transform / estimator messages
  double path_period = 1.0;    ///< s between flown-path messages
  double path_spacing = 0.1;   ///< m the vehicle moves between poses kept in the flown path
};

uint64_t to_ns(double t);

class FlightEncoder : public FlightObserver {
 public:
  FlightEncoder(MessageSink& sink, EncoderOptions opts) : sink_(sink), opts_(opts) {}
  void on_start(const FlightInfo& info) override;
  void on_scan(double t, const ScanPtr& scan) override;
  void on_map(double t, const ObstacleMapPtr& map) override;
  void on_plan(double t, const std::vector<Vec3>& path) override;
  void on_state(double t, const VehicleState& state) override;
  void on_waypoint(double t, const Waypoint& wp, const std::string& phase, const std::string& mode) override;
  void on_event(double t, LogLevel level, const std::string& source, const std::string& msg) override;

 private:
  MessageSink& sink_;
  EncoderOptions opts_;
  FlightInfo info_;
  uint64_t scans_ = 0;
  double last_map_ = -1e9, last_state_ = -1e9, last_path_ = -1e9;
  std::vector<Pose> flown_;
};

/// The base64 alphabet of RFC 4648 (what Foxglove's JSON `bytes` fields use).
std::string base64(const void* data, size_t n);

}  // namespace kestrel::telemetry
