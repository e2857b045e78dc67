#pragma once
// The flight loop's watchdog (issue 24): a thread outside the loop that sees
// it stop stepping (a slot call that hangs, a deadlock) and calls back once.
// Every failsafe of the supervisor runs on the loop's thread and hangs with
// it, so the callback hands the vehicle to the hardware's own failsafe
// directly. The loop beats before each of its calls, naming it, so the
// message says where it hung.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace kestrel {

class LoopWatchdog {
 public:
  /// where: the call the loop was in (a string literal); stalled_s: wall time since its last beat.
  using OnStall = std::function<void(const char* where, double stalled_s)>;
  /// timeout_s <= 0: no thread, beat() does nothing. scale_with_steps: on
  /// a simulated clock the loop steps as fast as the machine lets it, and a
  /// loaded machine (a campaign beside a build, at a lower priority) makes
  /// its slow steps (a keyframe, a plan awaited) slower still: 4 of 8 tunnel
  /// flights and 3 of 12 in the other disaster worlds were handed to the
  /// flight controller on a 5 s wait that was no hang. A stall is then also
  /// judged against kStallSteps of the slowest of the last kRecentSteps
  /// steps (wall time between "loop" beats), whichever is longer. On the
  /// vehicle's real-time clock the timeout alone holds.
  LoopWatchdog(double timeout_s, OnStall on_stall, bool scale_with_steps = false);
  static constexpr double kStallSteps = 20;
  static constexpr int kRecentSteps = 256;
  ~LoopWatchdog();
  LoopWatchdog(const LoopWatchdog&) = delete;
  LoopWatchdog& operator=(const LoopWatchdog&) = delete;

  /// From the loop's thread: alive, and about to call `where` (a string literal, or "loop").
  void beat(const char* where) {
    const int64_t now = now_ns();
    if (scale_with_steps_ && std::strcmp(where, kLoop) == 0) step_ended(now);
    where_.store(where, std::memory_order_relaxed);
    last_.store(now, std::memory_order_release);
  }
  /// The name the loop beats with once per step.
  static constexpr const char* kLoop = "loop";
  /// Wall time after which the watchdog trips now (s).
  double allowed_s() const {
    return std::max(timeout_s_, kStallSteps * slowest_recent_s_.load(std::memory_order_relaxed));
  }
  /// True once the callback has run (it runs at most once).
  bool tripped() const { return tripped_.load(std::memory_order_acquire); }

 private:
  static int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  void watch();
  void step_ended(int64_t now);  // the loop's thread only

  const double timeout_s_;
  const bool scale_with_steps_;
  OnStall on_stall_;
  // The loop's thread only: the recent steps' wall times, a ring.
  int64_t last_step_ns_ = 0;
  std::array<double, kRecentSteps> recent_{};
  int next_ = 0;
  std::atomic<double> slowest_recent_s_{0};  // s, written by the loop's thread
  std::atomic<int64_t> last_;
  std::atomic<const char*> where_{"loop"};
  std::atomic<bool> tripped_{false};
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace kestrel
