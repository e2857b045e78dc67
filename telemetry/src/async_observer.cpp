#include "kestrel/telemetry/async_observer.hpp"

#include <algorithm>
#include <exception>
#include <iostream>

#include "kestrel/thread_nice.hpp"

namespace kestrel::telemetry {

AsyncObserver::AsyncObserver(FlightObserver& inner, size_t capacity, int nice)
    : inner_(inner), capacity_(capacity), worker_([this, nice] {
        leave_realtime_this_thread();
        name_this_thread("kestrel-live");
        if (nice != 0) nice_this_thread(nice);
        work();
      }) {}

AsyncObserver::~AsyncObserver() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void AsyncObserver::push(bool droppable, std::function<void()> f) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (failed_) return;  // the inner observer is stopped: nothing to queue for it
    if (capacity_ > 0 && q_.size() >= capacity_) {
      auto it = std::find_if(q_.begin(), q_.end(), [](const Call& c) { return c.droppable; });
      if (it != q_.end()) {
        q_.erase(it);
        ++dropped_;
      }
    }
    q_.push_back({droppable, std::move(f)});
    // An unbounded log only has to keep up on average: its worker takes
    // what piled up every kPeriod, or once kBatch calls are queued, instead
    // of a wake-up (a context switch on each core) per call, hundreds a
    // second. A live viewer's worker is woken at once.
    if (capacity_ == 0 && q_.size() < kBatch) return;
  }
  cv_.notify_one();
}

void AsyncObserver::work() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait_for(lock, kPeriod, [&] {
      return stop_ || (!q_.empty() && (capacity_ > 0 || q_.size() >= kBatch || draining_ > 0));
    });
    if (q_.empty()) {
      if (stop_) return;
      continue;
    }
    while (!q_.empty()) {  // all that is queued, then sleep again
      Call c = std::move(q_.front());
      q_.pop_front();
      busy_ = true;
      const bool failed = failed_;
      lock.unlock();
      bool threw = false;
      std::string what;
      if (!failed) {
        // A throw here would end the process (std::terminate) and every
        // recording with it: the log that failed stops, nothing else.
        try {
          c.run();
        } catch (const std::exception& e) {
          threw = true;
          what = e.what();
        } catch (...) {
          threw = true;
          what = "unknown exception";
        }
      }
      lock.lock();
      if (threw && !failed_) {
        failed_ = true;
        error_ = what;
        std::cerr << "kestrel: warning: " << what << "; this log stops here, the flight and its other recordings go on\n";
      }
      busy_ = false;
    }
    idle_.notify_all();
  }
}

void AsyncObserver::drain() {
  std::unique_lock<std::mutex> lock(mu_);
  ++draining_;
  cv_.notify_one();  // the calls held back for a batch are due now
  idle_.wait(lock, [&] { return q_.empty() && !busy_; });
  --draining_;
}

std::string AsyncObserver::error() const {
  std::lock_guard<std::mutex> lock(mu_);
  return error_;
}

size_t AsyncObserver::dropped() const {
  std::lock_guard<std::mutex> lock(mu_);
  return dropped_;
}

void AsyncObserver::on_start(const FlightInfo& info) {
  push(false, [this, info] { inner_.on_start(info); });
}
void AsyncObserver::on_scan(double t, const ScanPtr& scan) {
  push(true, [this, t, scan] { inner_.on_scan(t, scan); });
}
void AsyncObserver::on_map(double t, const ObstacleMapPtr& map) {
  push(true, [this, t, map] { inner_.on_map(t, map); });
}
void AsyncObserver::on_plan(double t, const std::vector<Vec3>& path) {
  push(false, [this, t, path] { inner_.on_plan(t, path); });  // the last plan must reach the viewer
}
void AsyncObserver::on_state(double t, const VehicleState& state) {
  push(true, [this, t, state] { inner_.on_state(t, state); });
}
void AsyncObserver::on_waypoint(double t, const Waypoint& wp, const std::string& phase, const std::string& mode) {
  push(true, [this, t, wp, phase, mode] { inner_.on_waypoint(t, wp, phase, mode); });
}
void AsyncObserver::on_event(double t, LogLevel level, const std::string& source, const std::string& msg) {
  push(false, [this, t, level, source, msg] { inner_.on_event(t, level, source, msg); });
}
void AsyncObserver::on_end(double t) {
  push(false, [this, t] { inner_.on_end(t); });
  // Queued sweeps and maps may belong to plugins (their deleters, their
  // vtables): they must be gone before the executive unloads the plugins.
  drain();
}

}  // namespace kestrel::telemetry
