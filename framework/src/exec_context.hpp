#pragma once
// The Context each plugin gets from the executive.
#include <atomic>
#include <cmath>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>

#include "kestrel/context.hpp"
#include "flight_records.hpp"
#include "kestrel/recorder.hpp"
#include "slot_worker.hpp"

namespace kestrel {

class ExecContext final : public Context {
 public:
  ExecContext(std::string who, const std::function<double()>& clock, uint64_t seed, bool simulated,
              std::string config_dir, std::string world, Recorder* rec)
      : who_(std::move(who)), clock_(clock), seed_(seed), simulated_(simulated), dir_(std::move(config_dir)),
        world_(std::move(world)), rec_(rec) {}

  double now() const override { return clock_(); }
  void log(LogLevel level, const std::string& msg) override {
    const double t = now();
    if (pinned_clock()) {
      // A call on a slot's worker (or the planner's thread): its lines are
      // written when the loop takes the call's result, so where they fall in
      // the recording does not depend on how the threads ran.
      std::lock_guard<std::mutex> lock(deferred_mu_);
      deferred_.push_back({t, level, msg});
      return;
    }
    emit(t, level, msg);
  }
  /// Writes the deferred lines of calls made at or before `upto`, in call order.
  void flush_deferred_logs(double upto = INFINITY) {
    std::deque<Deferred> due;
    {
      std::lock_guard<std::mutex> lock(deferred_mu_);
      while (!deferred_.empty() && deferred_.front().t <= upto + 1e-9) {
        due.push_back(std::move(deferred_.front()));
        deferred_.pop_front();
      }
    }
    for (const Deferred& d : due) emit(d.t, d.level, d.msg);
  }
  uint64_t seed() const override { return seed_; }
  bool simulated() const override { return simulated_; }
  const GroundTruthSource* ground_truth() const override {
    truth_read_.store(true);
    return truth_;
  }
  /// The plugin asked for the simulator's ground truth: its calls stay on the
  /// loop's thread, where the truth is consistent.
  bool reads_ground_truth() const { return truth_read_.load(); }
  std::string resolve_path(const std::string& p) const override {
    const std::filesystem::path fp(p);
    return fp.is_absolute() ? p : (std::filesystem::path(dir_) / fp).lexically_normal().string();
  }
  std::string world_file() const override { return world_; }
  Iso3 lidar_extrinsic() const override { return extrinsic_; }

  void set_ground_truth(const GroundTruthSource* t) { truth_ = t; }
  void set_simulated(bool s) { simulated_ = s; }
  void set_extrinsic(const Iso3& T) { extrinsic_ = T; }

 private:
  struct Deferred {
    double t;
    LogLevel level;
    std::string msg;
  };
  void emit(double t, LogLevel level, const std::string& msg) {
    // The terminal gets a plugin's repeated message at most every kQuiet
    // seconds (a 10 Hz warning would drown the progress line); the recorder gets all.
    constexpr double kQuiet = 5.0;
    const std::string key = msg.substr(0, 24);
    bool print = false;
    {
      // The loop flushes deferred lines while a plugin's own thread may log.
      std::lock_guard<std::mutex> lock(print_mu_);
      auto it = last_print_.find(key);
      print = it == last_print_.end() || t - it->second >= kQuiet;
      if (print) last_print_[key] = t;
      if (level >= LogLevel::Info && print)
        std::cerr << "[" << to_string(level) << "] " << who_ << ": " << msg << "\n";
    }
    if (level >= LogLevel::Warn) record_log(rec_, t, to_string(level), who_, msg);
  }

  std::string who_;
  std::function<double()> clock_;
  uint64_t seed_;
  bool simulated_;
  std::string dir_, world_;
  Recorder* rec_;
  const GroundTruthSource* truth_ = nullptr;
  mutable std::atomic<bool> truth_read_{false};
  std::mutex print_mu_;
  std::map<std::string, double> last_print_;
  std::mutex deferred_mu_;
  std::deque<Deferred> deferred_;
  Iso3 extrinsic_ = Iso3::Identity();
};

}  // namespace kestrel
