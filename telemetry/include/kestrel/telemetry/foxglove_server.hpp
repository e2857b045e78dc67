#pragma once
// A Foxglove WebSocket server (ws-protocol v1, subprotocol
// foxglove.websocket.v1) on websocketpp's asio transport, in a thread of its
// own. It advertises the given channels, streams what is published to the
// clients that subscribed, and hands what clients publish (clientPublish,
// JSON) to a handler.
//
// Off the control path: publish() only posts to the server's thread. Each
// client has a bounded queue; a client that cannot keep up (or stops reading)
// loses its oldest messages, nobody else is affected, and nothing waits.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kestrel/telemetry/channels.hpp"
#include "kestrel/telemetry/flight_encoder.hpp"

namespace kestrel::telemetry {

struct ServerOptions {
  std::string host = "127.0.0.1";        ///< localhost by default: the console is not a public service
  uint16_t port = 8765;                  ///< 0 picks a free port (see port())
  size_t client_queue_bytes = 4u << 20;  ///< per client: beyond this the oldest messages are dropped (seconds of data)
  size_t socket_high_water = 1u << 20;    ///< bytes in a socket's send buffer before the server waits for it
};

class FoxgloveServer : public MessageSink {
 public:
  /// Called on the server's thread with each client message: topic, schema name, payload.
  using ClientMessageHandler = std::function<void(const std::string&, const std::string&, const std::string&)>;
  /// Starts listening; throws std::runtime_error naming the address if it cannot.
  FoxgloveServer(std::vector<ChannelSpec> channels, ServerOptions opts, ClientMessageHandler on_client);
  ~FoxgloveServer() override;  ///< closes every connection and joins the thread
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  uint16_t port() const;
  /// Thread-safe; never blocks on a client.
  void publish(const std::string& topic, uint64_t log_time_ns, std::string payload) override;
  /// Messages dropped for slow clients so far.
  uint64_t dropped() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kestrel::telemetry
