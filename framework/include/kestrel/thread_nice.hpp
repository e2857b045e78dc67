#pragma once
// Thread priorities off the control path. Linux's nice value is per thread:
// the executive's background threads (mapping and planning workers, the
// recorders' writers) raise their own so that on two cores the loop and the
// odometry the controller waits for get the CPU first.

namespace kestrel {

/// Raises the calling thread's nice value by `increment` over the process's
/// own (a campaign may run the flight niced), at most to 19. Needs no
/// privilege; if it fails the thread simply competes on equal terms.
void nice_this_thread(int increment);

}  // namespace kestrel
