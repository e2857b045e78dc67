#pragma once
// Thread priorities off the control path. Linux's nice value is per thread:
// the executive's background threads (mapping and planning workers, the
// recorders' writers) raise their own so that on two cores the loop and the
// odometry the controller waits for get the CPU first.
//
// Under --realtime the control loop runs SCHED_FIFO, and a thread inherits
// its creator's policy: a planner started from the loop would run FIFO too
// and could starve it. Every background thread leaves the real-time class
// when it starts (nice_this_thread does it first); only the loop and its
// watchdog (one priority above, so that it runs while the loop spins) are
// real-time. Threads carry names (`kestrel-loop`, `kestrel-watch`, `kestrel-plan`, ...) so
// that /proc, top -H and the tests can tell them apart.

namespace kestrel {

/// Raises the calling thread's nice value by `increment` over the process's
/// own (a campaign may run the flight niced), at most to 19. Needs no
/// privilege; if it fails the thread simply competes on equal terms.
void nice_this_thread(int increment);

/// Back to SCHED_OTHER if the calling thread inherited SCHED_FIFO or SCHED_RR.
void leave_realtime_this_thread();

/// Names the calling thread: at most 15 characters (a longer name is refused and the thread keeps its creator's).
void name_this_thread(const char* name);

}  // namespace kestrel
