#include <csignal>
#include <iostream>

#include "commands.hpp"
#include "kestrel/config.hpp"
#include "kestrel/executive.hpp"
#include "kestrel/stop_signal.hpp"
#include "run_telemetry.hpp"

namespace kestrel::cli {

int cmd_run(const Args& in) {
  Args args = in;
  RunOptions opts;
  const std::string seed = take_option(args, "--seed");
  if (!seed.empty()) {
    try {
      opts.seed = std::stoull(seed);
    } catch (const std::exception&) {
      throw std::invalid_argument("--seed expects a non-negative integer, got '" + seed + "'");
    }
  }
  opts.out_dir = take_option(args, "--out", "out/run");
  opts.realtime = take_flag(args, "--realtime");
  opts.progress = !take_flag(args, "--quiet");
  const bool report = !take_flag(args, "--no-report");
  const std::string mt = take_option(args, "--max-time");
  if (!mt.empty()) opts.max_time = std::stod(mt);
  // Operator console (issue 9): a live flight is paced for its watcher unless --pace says otherwise.
  const std::optional<uint16_t> live = take_live_port(args, 8765);
  const std::string pace = take_option(args, "--pace");
  opts.pace = !pace.empty() ? std::stod(pace) : live ? 1.0 : 0.0;
  if (opts.pace < 0) throw std::invalid_argument("--pace must be >= 0 (0 = as fast as possible), got '" + pace + "'");
  if (args.size() != 1)
    throw std::invalid_argument("usage: kestrel run CONFIG [--seed N] [--out DIR] [--realtime] [--live [PORT]] [--pace X]");

  PluginRegistry reg;
  PipelineConfig cfg;
  try {
    cfg = load_pipeline(args[0], reg);
  } catch (const ConfigErrors& e) {
    for (const auto& i : e.issues) std::cerr << i.format() << "\n";
    std::cerr << "kestrel run: " << e.issues.size() << " config error(s); nothing flew\n";
    return 2;
  }
  RunResult r;
  try {
    RunTelemetry telemetry(cfg, opts, live);  // the MCAP log is complete when this goes out of scope
    r = run_pipeline(cfg, reg, opts);
  } catch (const BringUpError& e) {
    std::cerr << "kestrel run: bring-up failed, nothing flew: " << e.what() << "\n";
    return 3;
  }
  print_summary_table(r.summary, std::cout);
  if (!opts.out_dir.empty()) {
    std::cout << "  recording and summary.json in " << opts.out_dir << "\n" << std::flush;
    if (report && make_report(opts.out_dir) != 0) std::cerr << "kestrel run: warning: the report could not be made\n";
  }
  if (r.summary.contains("stopped_by_signal")) return kExitStopped;  // landed as a signal asked: not a failure
  return r.success ? 0 : 1;
}

}  // namespace kestrel::cli
