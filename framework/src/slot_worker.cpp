#include "slot_worker.hpp"

#include "kestrel/thread_nice.hpp"

namespace kestrel {
namespace {
thread_local const double* tl_pinned = nullptr;
}

const double* pinned_clock() { return tl_pinned; }
void pin_clock(const double* t) { tl_pinned = t; }

SlotWorker::SlotWorker(bool threaded, int nice) {
  if (!threaded) return;
  thread_ = std::thread([this, nice] {
    leave_realtime_this_thread();
    name_this_thread("kestrel-worker");
    if (nice != 0) nice_this_thread(nice);
    serve();
  });
}

SlotWorker::~SlotWorker() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

std::future<void> SlotWorker::post(double t, std::function<void()> f) {
  std::packaged_task<void()> task(std::move(f));
  std::future<void> done = task.get_future();
  if (!thread_.joinable()) {
    const double* outer = pinned_clock();
    pin_clock(&t);
    task();
    pin_clock(outer);
    return done;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.push_back({t, std::move(task)});
  }
  wake_.notify_one();
  return done;
}

void SlotWorker::drain() {
  if (!thread_.joinable()) return;
  std::unique_lock<std::mutex> lock(mu_);
  idle_.wait(lock, [this] { return queue_.empty() && !busy_; });
}

void SlotWorker::serve() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, and nothing left to run
    Call c = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    pin_clock(&c.t);
    c.task();  // a throw is stored in the call's future
    pin_clock(nullptr);
    lock.lock();
    busy_ = false;
    if (queue_.empty()) idle_.notify_all();
  }
}

}  // namespace kestrel
