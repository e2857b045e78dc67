#include "kestrel/telemetry/live_console.hpp"

#include <iostream>

#include "kestrel/telemetry/operator_input.hpp"

namespace kestrel::telemetry {

EncoderOptions LiveConsole::live_encoder_options() {
  EncoderOptions o;
  o.scan_every = 2;
  return o;
}

LiveConsole::LiveConsole(const ServerOptions& server, OperatorCommands& commands, EncoderOptions enc) {
  // Runs on the server's thread: parse, queue for the mission, done.
  auto on_client = [&commands](const std::string& topic, const std::string& /*schema*/, const std::string& payload) {
    commands.push(read_operator_message(topic, payload));
  };
  server_ = std::make_unique<FoxgloveServer>(kestrel_channels(), server, on_client);
  encoder_ = std::make_unique<FlightEncoder>(*server_, enc);
  async_ = std::make_unique<AsyncObserver>(*encoder_, kQueueCalls);
}

LiveConsole::~LiveConsole() {
  const size_t unencoded = async_->dropped();
  async_.reset();  // replays what is queued into the server first
  encoder_.reset();
  const uint64_t unsent = server_->dropped();
  server_.reset();
  if (unencoded + unsent > 0)
    std::cerr << "kestrel: live console dropped " << unsent << " messages for slow clients and " << unencoded
              << " updates it could not encode in time (the flight was not affected)\n";
}

}  // namespace kestrel::telemetry
