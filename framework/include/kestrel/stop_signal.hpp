#pragma once
// SIGINT and SIGTERM (issue 24): a stop request in the air means land, flush
// and exit, never die at once. The handlers only record the signal; the
// flight loop reads it at its next mission step, has the supervisor land,
// and the run ends as any landed flight does: summary.json, the recording
// and the MCAP log complete. A stop on the ground ends the flight at once.
// `kestrel run` then exits with status 4 (kExitStopped): stopped as asked.
//
// A second signal (an impatient Ctrl-C) changes nothing: the landing goes
// on, and the loop logs that it was ignored. Cutting the motors in the air is
// never the safe answer, and a vehicle whose executive is killed (SIGKILL)
// still has its autopilot's own offboard-loss failsafe.
namespace kestrel {

/// Installs the handlers (idempotent). The executive calls it for every run.
void install_stop_handlers();
/// 0, or the first stop signal received since the last reset.
int pending_stop_signal();
/// How many stop signals arrived since the last reset (the first included).
int stop_signal_count();
/// `kestrel run`'s exit status for a flight a signal stopped.
inline constexpr int kExitStopped = 4;
/// Forgets a received signal (tests, and runs after one).
void reset_stop_signal();

}  // namespace kestrel
