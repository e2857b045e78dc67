#pragma once
// SIGINT and SIGTERM (issue 24): a stop request in the air means land, flush
// and exit, never die at once. The handlers only record the signal; the
// flight loop reads it at its next mission step, has the supervisor land,
// and the run ends as any landed flight does: summary.json, the recording
// and the MCAP log complete. Further signals while it lands are ignored
// (SIGKILL still kills). A stop on the ground ends the flight at once.
namespace kestrel {

/// Installs the handlers (idempotent). The executive calls it for every run.
void install_stop_handlers();
/// 0, or the first stop signal received since the last reset.
int pending_stop_signal();
/// Forgets a received signal (tests, and runs after one).
void reset_stop_signal();

}  // namespace kestrel
