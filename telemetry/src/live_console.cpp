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
    OperatorCommand c = topic == topic::kGoal      ? parse_goal(payload)
                        : topic == topic::kCommand ? parse_command(payload)
                                                   : OperatorCommand{};
    if (topic != topic::kGoal && topic != topic::kCommand) {
      c.kind = OperatorCommand::Invalid;
      c.problem = "operator message on '" + topic + "' ignored: publish goals on " + topic::kGoal + ", commands on " +
                  topic::kCommand;
    }
    c.origin = "live console " + topic;
    commands.push(std::move(c));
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
