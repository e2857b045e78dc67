#pragma once
// The executive: builds the pipeline from a validated config, runs it on the
// simulated clock (bit-for-bit deterministic for a seed) or on the wall clock
// (--realtime), flies the mission under the safety supervisor, records
// everything, and writes summary.json.
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "kestrel/config.hpp"
#include "kestrel/context.hpp"
#include "kestrel/flight_observer.hpp"
#include "kestrel/loader.hpp"

namespace kestrel {

/// Bring-up failed (a plugin could not be built, configured or activated):
/// nothing flew. The message names the slot, the plugin and the reason.
struct BringUpError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::optional<uint64_t> seed;  ///< overrides the config's seed
  std::string out_dir;           ///< "" = no recording, no summary.json
  bool realtime = false;         ///< wall-clock scheduling (deployment)
  bool progress = true;          ///< live progress line on stderr
  double max_time = -1;          ///< overrides mission.max_time if > 0
  // Operator console (issue 9): observers see the flight, the operator's
  // commands reach the mission. Neither changes a flight without commands.
  std::vector<FlightObserver*> observers;  ///< not owned; called on the loop's thread
  OperatorCommands* commands = nullptr;    ///< not owned; polled each mission step
  double pace = 0;  ///< simulated clock only: > 0 paces the loop to `pace` x wall time (0 = as fast as it goes)
};

struct RunResult {
  bool success = false;
  std::string failure;  ///< why not, if not
  Json summary;         ///< what summary.json holds
};

/// Whether results are due after their measured compute time (on the
/// vehicle always: `--realtime`, or `timing.charge: measured`), not after the
/// slot's fixed latency.
bool charged_measured(const PipelineConfig& cfg, const RunOptions& opts);
/// The nice increment of the threads off the control path (mapping and
/// planning workers, the recorders' writers): 19 on the fixed-charge
/// simulated clock, where the loop waits for every result when it is due and
/// their share changes the wall time only; 5 where compute is measured, since
/// there they must keep up on their own.
int background_nice(const PipelineConfig& cfg, const RunOptions& opts);

/// Runs one flight. Throws BringUpError before anything flies; after that,
/// faults are handled by the supervisor and reported in the result.
RunResult run_pipeline(const PipelineConfig& cfg, const PluginRegistry& registry, const RunOptions& opts);

/// The end-of-run table for the terminal.
void print_summary_table(const Json& summary, std::ostream& os);

}  // namespace kestrel
