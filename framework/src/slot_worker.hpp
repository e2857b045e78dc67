#pragma once
// A slot's own thread. The flight loop hands a plugin's calls (odometry's
// IMU samples and sweeps, mapping's inserts) to it and goes on simulating;
// it waits for a result only when the result is due. The calls run one at a
// time, in the order they were made, so the plugin sees exactly the sequence
// it would see on the loop's thread: with fixed latencies a flight stays
// bit-exact, and it uses the second core (issue 8: ≥5× real time on 2 cores).
// On the vehicle (`--realtime`) the same threads keep odometry and mapping
// off the control path.
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <string>
#include <thread>

namespace kestrel {

class SlotWorker {
 public:
  /// `threaded == false`: every call runs at once on the caller's thread
  /// (for a plugin that reads the simulator's ground truth, which is only
  /// consistent on the loop's thread).
  /// `nice` > 0 yields the CPU to the loop and the other workers: for a slot
  /// whose result is due long after its call (mapping, planning), so that on
  /// two cores it does not slow the odometry the controller waits for.
  explicit SlotWorker(bool threaded, int nice = 0);
  ~SlotWorker();  ///< finishes the queued calls, then joins
  SlotWorker(const SlotWorker&) = delete;
  SlotWorker& operator=(const SlotWorker&) = delete;

  /// Queues `f`, to run as if at simulated time `t`: a plugin that reads the
  /// clock there gets `t`, not the loop's time, which has moved on. The
  /// future rethrows whatever `f` threw.
  std::future<void> post(double t, std::function<void()> f);
  /// Returns once every queued call has run.
  void drain();
  bool threaded() const { return thread_.joinable(); }

 private:
  struct Call {
    double t;
    std::packaged_task<void()> task;
  };
  void serve();
  std::mutex mu_;
  std::condition_variable wake_, idle_;
  std::deque<Call> queue_;
  bool busy_ = false, stop_ = false;
  std::thread thread_;
};

/// The simulated time the current thread's call was made at, if it runs on
/// a SlotWorker (or the planner's thread); the executive's clock returns it.
const double* pinned_clock();
/// Pins (or, with nullptr, unpins) the current thread's clock.
void pin_clock(const double* t);

}  // namespace kestrel
