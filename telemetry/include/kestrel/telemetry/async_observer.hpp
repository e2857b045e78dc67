#pragma once
// Moves an observer off the flight loop's thread: each call is queued and
// replayed, in order, on a worker thread. With a capacity, a worker that falls
// behind loses the oldest droppable calls (sweeps, states...) instead of
// slowing the flight; the start and end of a flight are never dropped.
// An inner observer that throws (the MCAP log on a full disk) is stopped,
// with one warning: the flight and its other recordings go on.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "kestrel/flight_observer.hpp"

namespace kestrel::telemetry {

class AsyncObserver : public FlightObserver {
 public:
  /// capacity 0: unbounded (nothing is lost; for the MCAP log). `nice`: the
  /// worker's nice increment (kestrel::background_nice for a log that only
  /// needs to keep up on average; on_end waits for the rest).
  AsyncObserver(FlightObserver& inner, size_t capacity, int nice = 0);
  ~AsyncObserver() override;  ///< replays what is queued, then stops the worker
  AsyncObserver(const AsyncObserver&) = delete;
  AsyncObserver& operator=(const AsyncObserver&) = delete;

  void on_start(const FlightInfo& info) override;
  void on_scan(double t, const ScanPtr& scan) override;
  void on_map(double t, const ObstacleMapPtr& map) override;
  void on_plan(double t, const std::vector<Vec3>& path) override;
  void on_state(double t, const VehicleState& state) override;
  void on_waypoint(double t, const Waypoint& wp, const std::string& phase, const std::string& mode) override;
  void on_event(double t, LogLevel level, const std::string& source, const std::string& msg) override;
  void on_end(double t) override;  ///< blocks until the queue is replayed (see FlightObserver::on_end)

  /// Blocks until everything queued so far has been replayed.
  void drain();
  size_t dropped() const;
  /// What the inner observer threw, if it did (it is then called no more).
  std::string error() const;

 private:
  struct Call {
    bool droppable;
    std::function<void()> run;
  };
  void push(bool droppable, std::function<void()> f);
  void work();

  FlightObserver& inner_;
  size_t capacity_;
  mutable std::mutex mu_;
  std::condition_variable cv_, idle_;
  std::deque<Call> q_;
  bool stop_ = false, busy_ = false;
  int draining_ = 0;  ///< drain() calls waiting: held-back calls are due
  static constexpr size_t kBatch = 256;
  static constexpr std::chrono::milliseconds kPeriod{50};
  size_t dropped_ = 0;
  bool failed_ = false;  ///< the inner observer threw: it is called no more
  std::string error_;    ///< what it threw
  std::thread worker_;
};

}  // namespace kestrel::telemetry
