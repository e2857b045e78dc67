#pragma once
// `kestrel run --live`: the flight, streamed to Foxglove / Lichtblick over the
// Foxglove WebSocket protocol, and the operator's goals and commands back into
// the mission. Encoding and sending run on threads of their own behind a
// bounded queue, so the flight loop only ever enqueues.
#include <memory>

#include "kestrel/telemetry/async_observer.hpp"
#include "kestrel/telemetry/flight_encoder.hpp"
#include "kestrel/telemetry/foxglove_server.hpp"

namespace kestrel::telemetry {

class LiveConsole {
 public:
  static constexpr size_t kQueueCalls = 512;  ///< observer calls waiting to be encoded before the oldest are dropped
  LiveConsole(const ServerOptions& server, OperatorCommands& commands, EncoderOptions enc = live_encoder_options());
  ~LiveConsole();
  FlightObserver& observer() { return *async_; }
  uint16_t port() const { return server_->port(); }
  /// Live defaults: every other sweep (5 Hz), the map each second, the pose at 20 Hz.
  static EncoderOptions live_encoder_options();

 private:
  std::unique_ptr<FoxgloveServer> server_;
  std::unique_ptr<FlightEncoder> encoder_;
  std::unique_ptr<AsyncObserver> async_;
};

}  // namespace kestrel::telemetry
