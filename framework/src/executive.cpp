#include <atomic>
#include "kestrel/executive.hpp"

#include "kestrel/recording_meta.hpp"
#include "kestrel/stop_signal.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "flight_loop.hpp"
#include "pipeline.hpp"
#include "slot_worker.hpp"

namespace kestrel {

namespace {
// Mapping's and planning's results are due 0.1 s and 1 s after their calls,
// odometry's in 0.05 s, and the controller waits for it: on two cores the
// odometry worker and the loop get the CPU first. On the simulated clock the
// loop waits for every result when it is due, so a background slot's share
// changes the wall time only, never the flight: there it gets the CPU only
// when the loop and the odometry leave it (nice 19; the loop then waits for it
// less often than it would wait for odometry slowed by it: indoor_gate 5.5x
// real time against 5.1x at nice 5, A/B in one sitting). On the wall clock the
// map must keep up on its own, so it only yields (nice 5); so it does where
// results are charged their measured compute time. The recorders' writers
// take the same nice (run_pipeline below, run_telemetry.cpp).
constexpr int kBackgroundNiceSimulated = 19;
constexpr int kBackgroundNiceRealtime = 5;
}  // namespace

bool charged_measured(const PipelineConfig& cfg, const RunOptions& opts) {
  return cfg.timing.get_string("charge") == "measured" || opts.realtime;
}
// A measured compute time must not include waiting behind the loop: those
// runs keep the milder nice.
int background_nice(const PipelineConfig& cfg, const RunOptions& opts) {
  return charged_measured(cfg, opts) ? kBackgroundNiceRealtime : kBackgroundNiceSimulated;
}

RunResult run_pipeline(const PipelineConfig& cfg, const PluginRegistry& registry, const RunOptions& opts) {
  install_stop_handlers();  // SIGINT / SIGTERM land the vehicle (stop_signal.hpp)
  const uint64_t seed = opts.seed ? *opts.seed : cfg.seed;
  std::unique_ptr<Recorder> rec;
  if (!opts.out_dir.empty() && cfg.recorder.get_bool("enabled"))
    rec = std::make_unique<Recorder>(opts.out_dir, cfg.recorder.get_double("flush_period"),
                                     static_cast<int>(cfg.recorder.get_int("scan_decimation")),
                                     background_nice(cfg, opts));
  // The one clock every module reads: simulated seconds, advanced by the loop
  // (a call running on a slot's worker thread reads the time it was made at).
  // Atomic: plugins' own threads read it while the loop writes it.
  auto clock_value = std::make_shared<std::atomic<double>>(0.0);
  std::function<double()> clock = [clock_value] {
    const double* pinned = pinned_clock();
    return pinned ? *pinned : clock_value->load(std::memory_order_relaxed);
  };

  // A config's own plugin_paths are searched first (as when it was validated).
  std::unique_ptr<PluginRegistry> own;
  if (!cfg.plugin_paths.empty()) own = std::make_unique<PluginRegistry>(cfg.plugin_paths);
  Pipeline pipeline = build_pipeline(cfg, own ? *own : registry, clock, seed, rec.get());
  if (rec) {
    Json pl = Json::object();
    for (const auto& slot : slot_names()) pl[slot] = cfg.slots.at(slot).plugin;
    const Pose x = Pose::from_iso(pipeline.hardware->lidar_extrinsic());
    const Pose s0 = pipeline.hardware->initial_pose();
    rec->write("meta", 0.0, {{"config", cfg.file}, {"seed", seed}, {"pipeline", pl}, {"world", cfg.world},
                             {"format", "kestrel-flight-recording/1"}, {"lidar_extrinsic", recorded_pose(x)},
                             {"initial_pose", recorded_pose(s0)}, {"scan_decimation", cfg.recorder.get_int("scan_decimation")}});
    rec->flush();
  }
  RunResult result;
  {
    FlightLoop loop(cfg, opts, pipeline, rec.get(), clock_value.get());
    result = loop.run();
  }
  pipeline.deactivate_all();
  if (rec) rec->flush();
  if (!opts.out_dir.empty()) {
    std::filesystem::create_directories(opts.out_dir);
    std::ofstream out(opts.out_dir + "/summary.json");
    out << result.summary.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
  }
  return result;
}

void print_summary_table(const Json& s, std::ostream& os) {
  auto num = [&](const char* k, const char* unit, int prec = 2) {
    os << "  " << std::left << std::setw(26) << k << std::right;
    if (!s.contains(k) || s[k].is_null()) os << "n/a\n";
    else if (s[k].is_number()) os << std::fixed << std::setprecision(prec) << s[k].get<double>() << " " << unit << "\n";
    else os << s[k].dump() << "\n";
  };
  os << "\n=== Kestrel flight summary: " << s.value("mission", std::string()) << " ===\n";
  os << "  " << std::left << std::setw(26) << "success" << (s.value("success", false) ? "yes" : "NO") << "\n";
  if (!s.value("failure", std::string()).empty()) os << "  " << std::setw(26) << "failure" << s["failure"].get<std::string>() << "\n";
  num("mission_time_s", "s", 1);
  num("collisions", "", 0);
  num("min_clearance_m", "m");
  num("goal_error_m", "m");
  num("max_tracking_error_m", "m");
  num("odometry_ate_rmse_m", "m", 3);
  num("velocity_rmse_mps", "m/s", 3);
  num("estimate_position_rmse_m", "m", 3);
  num("replans", "", 0);
  auto dist = [&](const char* k, const char* unit, const char* tail) {
    if (!s.contains(k)) return;
    const Json& p = s[k];
    os << "  " << std::left << std::setw(26) << k << std::right << std::fixed << std::setprecision(1) << "median "
       << p.value("median", 0.0) << ", " << tail << " " << p.value(tail, 0.0) << ", max " << p.value("max", 0.0)
       << " " << unit << "\n";
  };
  dist("plan_time_ms", "ms", "p95");
  // The deployment executive's figures (--realtime).
  dist("control_jitter_us", "us", "p99");
  dist("scan_to_command_ms", "ms", "p99");
  num("real_time_factor", "x", 1);
  if (s.contains("failsafes"))
    for (const auto& e : s["failsafes"])
      os << "  failsafe t=" << std::fixed << std::setprecision(2) << e.value("t", 0.0) << " " << e.value("from", "") << " -> "
         << e.value("to", "") << ": " << e.value("cause", "") << "\n";
  if (s.contains("pipeline")) {
    os << "  pipeline:";
    for (auto it = s["pipeline"].begin(); it != s["pipeline"].end(); ++it) os << " " << it.key() << "=" << it.value().get<std::string>();
    os << "\n";
  }
}

}  // namespace kestrel
