#pragma once
// What `kestrel run` attaches to a flight besides the recorder: the live
// operator console (--live) and the MCAP flight log (recorder key `mcap`).
#include <memory>
#include <optional>

#include "kestrel/config.hpp"
#include "kestrel/executive.hpp"
#include "kestrel/telemetry/live_console.hpp"
#include "kestrel/telemetry/mcap_recorder.hpp"

namespace kestrel::cli {

class RunTelemetry {
 public:
  /// Adds the observers (and the operator queue) to `opts`; throws
  /// std::runtime_error if the console cannot listen or the log cannot be created.
  RunTelemetry(const PipelineConfig& cfg, RunOptions& opts, std::optional<uint16_t> live_port);
  ~RunTelemetry();  ///< the MCAP file is complete (summary, footer) when this returns

 private:
  OperatorCommands commands_;
  std::unique_ptr<telemetry::LiveConsole> live_;
  std::unique_ptr<telemetry::McapRecorder> mcap_;
};

/// "--live", "--live PORT" or "--live=PORT" (removed from args); nullopt if absent.
std::optional<uint16_t> take_live_port(std::vector<std::string>& args, uint16_t default_port);

}  // namespace kestrel::cli
