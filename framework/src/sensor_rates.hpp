#pragma once
// rates.scan and rates.imu (issue 24): the config says at what rate the
// hardware's LiDAR and IMU deliver, and the watchdogs' timeouts and a
// reader's expectations rest on it. This measures the rate actually
// delivered, from the sensors' own stamps, and says once if it is off.
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

namespace kestrel {

class SensorRateCheck {
 public:
  SensorRateCheck(std::string key, double configured) : key_(std::move(key)), configured_(configured) {}

  /// A sample stamped t (sensor time). Returns the warning, once, when 3 s of
  /// samples put the rate more than 10 % off the configured one.
  std::optional<std::string> sample(double t) {
    if (!std::isfinite(t)) return std::nullopt;
    if (n_++ == 0) first_ = t;
    last_ = t;
    if (warned_ || last_ - first_ < kSettle || std::abs(measured() / configured_ - 1.0) <= kTolerance) return std::nullopt;
    warned_ = true;
    std::ostringstream os;
    os.precision(3);
    os << "rates." << key_ << " is " << configured_ << " Hz but the hardware delivers " << measured()
       << " Hz: fix the config (the watchdogs and the report assume it)";
    return os.str();
  }
  /// Hz over the samples so far (0 before two).
  double measured() const { return n_ > 1 && last_ > first_ ? double(n_ - 1) / (last_ - first_) : 0.0; }
  double configured() const { return configured_; }

 private:
  static constexpr double kSettle = 3.0;     // s of samples before judging
  static constexpr double kTolerance = 0.1;  // lost sweeps and jitter stay well within
  std::string key_;
  double configured_;
  long n_ = 0;
  double first_ = 0, last_ = 0;
  bool warned_ = false;
};

}  // namespace kestrel
