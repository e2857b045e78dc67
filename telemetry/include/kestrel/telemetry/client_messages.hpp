#pragma once
// What one Foxglove client may send (ws-protocol v1): subscribe, unsubscribe,
// advertise and unadvertise as JSON text, clientPublish as binary (opcode
// 0x01). Parsed here, away from the socket, so that the parsing is tested and
// fuzzed (tests/fuzz) without a connection; FoxgloveServer applies the reply.
// Nothing a client sends makes these throw: a bad message is a status reply.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace kestrel::telemetry {

struct ClientChannel {
  std::string topic, encoding, schema_name;
};

/// One connection's subscriptions and the channels it advertised.
struct ClientState {
  std::map<uint32_t, uint32_t> sub_to_channel;
  std::map<uint32_t, uint32_t> channel_to_sub;
  std::map<uint32_t, ClientChannel> published;
};

struct ClientReply {
  std::vector<std::pair<int, std::string>> status;        ///< (level 0..2, message) to send back, in order
  std::vector<std::pair<uint32_t, uint32_t>> subscribed;  ///< (subscription, channel) just added
  struct Publish {
    std::string topic, schema_name, payload;
  };
  std::optional<Publish> publish;  ///< a clientPublish message for the handler
};

/// A text message; `channel_count` is how many channels the server advertised.
ClientReply handle_client_text(ClientState& client, const std::string& text, size_t channel_count);
/// A binary message.
ClientReply handle_client_binary(const ClientState& client, const std::string& bytes);

}  // namespace kestrel::telemetry
