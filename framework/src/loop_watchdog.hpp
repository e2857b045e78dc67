#pragma once
// The flight loop's watchdog (issue 24): a thread outside the loop that sees
// it stop stepping (a slot call that hangs, a deadlock) and calls back once.
// Every failsafe of the supervisor runs on the loop's thread and hangs with
// it, so the callback hands the vehicle to the hardware's own failsafe
// directly. The loop beats before each of its calls, naming it, so the
// message says where it hung.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace kestrel {

class LoopWatchdog {
 public:
  /// where: the call the loop was in (a string literal); stalled_s: wall time since its last beat.
  using OnStall = std::function<void(const char* where, double stalled_s)>;
  /// timeout_s <= 0: no thread, beat() does nothing.
  LoopWatchdog(double timeout_s, OnStall on_stall);
  ~LoopWatchdog();
  LoopWatchdog(const LoopWatchdog&) = delete;
  LoopWatchdog& operator=(const LoopWatchdog&) = delete;

  /// From the loop's thread: alive, and about to call `where` (a string literal, or "loop").
  void beat(const char* where) {
    where_.store(where, std::memory_order_relaxed);
    last_.store(now_ns(), std::memory_order_release);
  }
  /// True once the callback has run (it runs at most once).
  bool tripped() const { return tripped_.load(std::memory_order_acquire); }

 private:
  static int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  void watch();

  const double timeout_s_;
  OnStall on_stall_;
  std::atomic<int64_t> last_;
  std::atomic<const char*> where_{"loop"};
  std::atomic<bool> tripped_{false};
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace kestrel
