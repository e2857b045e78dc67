#include "run_telemetry.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <stdexcept>

namespace kestrel::cli {
namespace {
uint16_t parse_port(const std::string& s) {
  const bool digits = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
  if (!digits || s.size() > 5 || std::stoul(s) > 65535)
    throw std::invalid_argument("--live expects a TCP port 0-65535 (0 = any free port), got '" + s + "'");
  return static_cast<uint16_t>(std::stoul(s));
}
}  // namespace

std::optional<uint16_t> take_live_port(std::vector<std::string>& args, uint16_t default_port) {
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i].rfind("--live=", 0) == 0) {
      const uint16_t p = parse_port(args[i].substr(7));
      args.erase(args.begin() + static_cast<long>(i));
      return p;
    }
    if (args[i] != "--live") continue;
    // The port is optional: only a number right after --live is one.
    const bool has_port = i + 1 < args.size() && !args[i + 1].empty() && std::isdigit(static_cast<unsigned char>(args[i + 1][0]));
    const uint16_t p = has_port ? parse_port(args[i + 1]) : default_port;
    args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + (has_port ? 2 : 1));
    return p;
  }
  return std::nullopt;
}

RunTelemetry::RunTelemetry(const PipelineConfig& cfg, RunOptions& opts, std::optional<uint16_t> live_port) {
  if (live_port) {
    telemetry::ServerOptions so;
    so.port = *live_port;
    live_ = std::make_unique<telemetry::LiveConsole>(so, commands_);
    opts.observers.push_back(&live_->observer());
    opts.commands = &commands_;
    std::cerr << "kestrel: live console on ws://" << so.host << ":" << live_->port()
              << " (Foxglove / Lichtblick: open connection, Foxglove WebSocket)" << std::endl;
  }
  if (!opts.out_dir.empty() && cfg.recorder.get_bool("enabled") && cfg.recorder.get_bool("mcap")) {
    std::filesystem::create_directories(opts.out_dir);
    telemetry::EncoderOptions enc;
    enc.scan_every = static_cast<int>(cfg.recorder.get_int("scan_decimation"));
    mcap_ = std::make_unique<telemetry::McapRecorder>(
        opts.out_dir + "/flight.mcap", telemetry::parse_mcap_compression(cfg.recorder.get_string("mcap_compression")),
        static_cast<size_t>(cfg.recorder.get_int("mcap_chunk_kb")) * 1024, enc, background_nice(cfg, opts));
    opts.observers.push_back(&mcap_->observer());
  }
}

RunTelemetry::~RunTelemetry() {
  live_.reset();
  mcap_.reset();
}

}  // namespace kestrel::cli
