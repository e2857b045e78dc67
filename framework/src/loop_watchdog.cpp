#include "loop_watchdog.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>

#include "kestrel/thread_nice.hpp"

namespace kestrel {

LoopWatchdog::LoopWatchdog(double timeout_s, OnStall on_stall, bool scale_with_steps)
    : timeout_s_(timeout_s), scale_with_steps_(scale_with_steps), on_stall_(std::move(on_stall)), last_(now_ns()) {
  if (timeout_s_ > 0)
    thread_ = std::thread([this] {
      name_this_thread("kestrel-watch");
      // Created by a real-time loop it is real-time too: one priority above,
      // so that a loop spinning at SCHED_FIFO cannot keep it from running.
      int policy = SCHED_OTHER;
      sched_param sp{};
      if (pthread_getschedparam(pthread_self(), &policy, &sp) == 0 && policy == SCHED_FIFO) {
        sp.sched_priority = std::min(sp.sched_priority + 1, sched_get_priority_max(SCHED_FIFO));
        (void)pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
      }
      watch();
    });
}

LoopWatchdog::~LoopWatchdog() {
  {
    std::lock_guard<std::mutex> l(m_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void LoopWatchdog::step_ended(int64_t now) {
  if (last_step_ns_ > 0) {
    recent_[static_cast<size_t>(next_)] = double(now - last_step_ns_) * 1e-9;
    next_ = (next_ + 1) % kRecentSteps;
    // A max over 256 doubles per step: tens of ns, beside a step of milliseconds.
    slowest_recent_s_.store(*std::max_element(recent_.begin(), recent_.end()), std::memory_order_relaxed);
  }
  last_step_ns_ = now;
}

void LoopWatchdog::watch() {
  // Looks ten times per timeout (at most every 50 ms): a stall is seen within 10 % of it.
  const auto period = std::chrono::duration<double>(std::min(0.05, timeout_s_ / 10));
  std::unique_lock<std::mutex> l(m_);
  while (!stop_) {
    cv_.wait_for(l, period, [this] { return stop_; });
    if (stop_ || tripped_.load()) continue;
    const double stalled = double(now_ns() - last_.load(std::memory_order_acquire)) * 1e-9;
    if (stalled < allowed_s()) continue;
    tripped_.store(true, std::memory_order_release);
    l.unlock();  // the callback may take its time (a link to an autopilot); stop() must not wait on the lock meanwhile
    on_stall_(where_.load(std::memory_order_relaxed), stalled);
    l.lock();
  }
}

}  // namespace kestrel
