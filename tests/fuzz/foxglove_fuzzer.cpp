// What a Foxglove client sends the live console
// (telemetry/src/client_messages.cpp, operator_input.cpp): the input is a
// sequence of messages split by the part separator, each 'T' + JSON text
// or 'B' + binary, against one connection's state; what the client
// publishes goes on to the operator-command parser, as in LiveConsole.
// Nothing may throw: the server's thread would stop.
#include "fuzz_input.hpp"
#include "kestrel/telemetry/client_messages.hpp"
#include "kestrel/telemetry/operator_input.hpp"

namespace {
constexpr size_t kChannels = 16;  // about what the console advertises (kestrel_channels())
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kestrel::telemetry::ClientState client;
  for (std::string_view part : kestrel::fuzz::split_parts(data, size)) {
    if (part.empty()) continue;
    const std::string body(part.substr(1));
    const kestrel::telemetry::ClientReply r = part[0] == 'B'
                                                  ? kestrel::telemetry::handle_client_binary(client, body)
                                                  : kestrel::telemetry::handle_client_text(client, body, kChannels);
    for (const auto& [level, message] : r.status)
      if (level < 0 || level > 2 || message.empty()) std::abort();
    if (r.publish) {
      const kestrel::OperatorCommand c = kestrel::telemetry::read_operator_message(r.publish->topic, r.publish->payload);
      if (c.kind == kestrel::OperatorCommand::Invalid && c.problem.empty()) std::abort();
    }
  }
  return 0;
}
