#pragma once
// A plugin's own small thread pool, for work that splits into independent
// items (one per time segment, per scan, per block of points).
//
// Results stay bit-exact for any thread count if each item writes only its
// own output and the caller combines the outputs in item order afterwards:
// the pool decides which thread runs an item, never what the item computes.
// That is what keeps a simulated flight reproducible while its odometry uses
// both cores (issue 8: at least 5x real time on 2 cores).
//
// Threads sleep on a condition variable between jobs (no spinning: on two
// cores a spinning helper would take the CPU from the flight loop). They are
// started by the first parallel_for, on the caller's thread, so they inherit
// its scheduling: a slot worker's nice value, not the loop's.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace kestrel {

class WorkerPool {
 public:
  /// `threads`: how many threads run items, the caller included (1: all inline).
  explicit WorkerPool(int threads = 1) : threads_(std::max(1, threads)) {}
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : helpers_) t.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return threads_; }

  /// Calls fn(item, thread) for every item in [0, n), thread in [0, threads())
  /// (for per-thread scratch), and returns when all have run. If items
  /// throw, the first exception is rethrown here after all finished.
  /// One job at a time: a call while another runs (from another thread, or
  /// from inside an item) throws std::logic_error instead of mixing the two.
  void parallel_for(int n, const std::function<void(int item, int thread)>& fn) {
    if (n <= 0) return;
    if (busy_.exchange(true))
      throw std::logic_error("WorkerPool::parallel_for: called while another job runs on the pool (one job at a time)");
    struct Idle {
      std::atomic<bool>& busy;
      ~Idle() { busy.store(false); }
    } idle{busy_};
    if (threads_ == 1 || n == 1) {
      for (int i = 0; i < n; ++i) fn(i, 0);
      return;
    }
    start_helpers();
    {
      std::lock_guard<std::mutex> lock(mu_);
      job_ = &fn;
      items_ = n;
      next_.store(0);
      error_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();
    run_items(fn, 0);
    // Every item is taken now; wait only for helpers still running one. A
    // helper that has not woken yet is not waited for (on a busy machine it
    // may not get a core for a while): it finds the job gone and sleeps on.
    std::unique_lock<std::mutex> lock(mu_);
    done_.wait(lock, [&] { return active_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void start_helpers() {
    if (!helpers_.empty()) return;
    for (int t = 1; t < threads_; ++t) helpers_.emplace_back([this, t] { serve(t); });
  }

  void serve(int thread) {
    unsigned long seen = 0;
    for (;;) {
      const std::function<void(int, int)>* job;
      {
        std::unique_lock<std::mutex> lock(mu_);
        wake_.wait(lock, [&] { return stop_ || (generation_ != seen && job_ != nullptr); });
        if (stop_) return;
        seen = generation_;
        job = job_;
        ++active_;
      }
      run_items(*job, thread);
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (--active_ > 0) continue;
      }
      done_.notify_one();
    }
  }

  void run_items(const std::function<void(int, int)>& fn, int thread) {
    for (int i = next_.fetch_add(1); i < items_; i = next_.fetch_add(1)) {
      try {
        fn(i, thread);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu_);
        if (!error_) error_ = std::current_exception();
      }
    }
  }

  const int threads_;
  std::vector<std::thread> helpers_;
  std::mutex mu_;
  std::condition_variable wake_, done_;
  const std::function<void(int, int)>* job_ = nullptr;
  int items_ = 0;  // written under mu_ before the generation changes
  std::atomic<int> next_{0};
  int active_ = 0;  ///< helpers that joined the current job and may still run an item
  unsigned long generation_ = 0;
  std::exception_ptr error_;
  bool stop_ = false;
  std::atomic<bool> busy_{false};  ///< a job is running (the misuse check)
};

/// pool->parallel_for(n, fn), or every item in order on this thread if there is no pool.
inline void parallel_for(WorkerPool* pool, int n, const std::function<void(int item, int thread)>& fn) {
  if (pool) {
    pool->parallel_for(n, fn);
  } else {
    for (int i = 0; i < n; ++i) fn(i, 0);
  }
}

}  // namespace kestrel
