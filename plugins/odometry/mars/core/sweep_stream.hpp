#pragma once
// Surfels of a sweep built while the head still fires it. The flight loop
// offers the sweep under way (Odometry::on_scan_progress) while the odometry
// registers the previous one; a background thread checks the points that
// have come and builds every segment that can no longer grow. When the sweep
// is complete, process() takes what is done and builds only the rest (the
// last segment or two). A segment's surfels depend on its own points only,
// so the estimate is the same bit for bit as building all of it at once.
//
// Why: on two cores the loop casts the next sweep on one while the
// odometry registers on the other, but the registration's serial part (the
// Ceres solve) and the loop's second half-sweep leave a core idle; the
// surfels of the next sweep fill it instead of waiting in its critical path.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "kestrel/types.hpp"
#include "scan_checks.hpp"
#include "surfel_map.hpp"

namespace kestrel::mars {

class SweepStream {
 public:
  /// `builder` builds the segments (with the stream's own scratch);
  /// `nice_increment`: the thread's nice over the process's (it should fill
  /// idle time, not take it from the registration or the flight loop).
  SweepStream(const ScanSurfelBuilder& builder, int segments, int min_points, int nice_increment);
  ~SweepStream();
  SweepStream(const SweepStream&) = delete;
  SweepStream& operator=(const SweepStream&) = delete;

  /// Any thread; returns at once, without waiting for the stream's lock
  /// (the report is dropped if the thread holds it). A sweep's offers carry
  /// growing counts of the same storage and an owner (without one the offer
  /// is ignored); a newer sweep supersedes older ones that were never
  /// taken (at most a few are kept). False: not taken in.
  bool offer(const ScanProgress& progress);

  struct Taken {
    PrebuiltSegments segments;   ///< empty if `scan` was not streamed (or not in order)
    odom::PrecheckedPoints checked;
  };
  /// What was done of `scan` (the streamed sweep of the same seq, stamp,
  /// period and storage), after waiting for the segment being built, if
  /// any (one segment: about 0.1 ms; the caller's core is free for it
  /// meanwhile). Work on it and on every older sweep stops.
  Taken take(const Scan& scan);

  /// Blocks until everything offered so far that can be built is (tests).
  void drain();
  /// Segments take() has handed out so far.
  uint64_t segments_taken() const {
    std::lock_guard<std::mutex> lock(mu_);
    return segments_taken_;
  }

 private:
  struct Sweep {
    ScanProgress latest;                 ///< the first offer; only its count grows (under the lock)
    bool closed = false;                 ///< taken or superseded: no more work
    // Written by the thread alone while it works on the sweep:
    size_t scanned = 0;                  ///< points checked and given a segment
    int last_seg = 0;                    ///< segment of the last scanned point
    bool usable = true;                  ///< false: out of segment order or a bad point: leave it to process()
    std::optional<size_t> first_bad;
    std::vector<size_t> seg_start;       ///< first point of segments [0, last_seg]
    std::vector<std::vector<ScanSurfel>> surfels;  ///< of the segments built, [0, surfels.size())
  };
  static bool has_work(const Sweep& s);
  void serve();
  /// Scans the points offered since the last call and builds one final segment; false if there was nothing to do.
  bool work_on(Sweep* s, size_t count);

  const ScanSurfelBuilder& builder_;
  const int segments_, min_points_, nice_;
  ScanSurfelBuilder::Scratch scratch_;
  mutable std::mutex mu_;
  std::condition_variable wake_, idle_;
  std::deque<std::shared_ptr<Sweep>> sweeps_;  ///< oldest first
  Sweep* working_ = nullptr;                   ///< the sweep the thread is on, outside the lock
  bool stop_ = false;
  uint64_t segments_taken_ = 0;
  std::thread thread_;  ///< started by the first offer
};

}  // namespace kestrel::mars
