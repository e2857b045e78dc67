#include "kestrel/imu_drift.hpp"

#include <cmath>

namespace kestrel {

void ImuDrift::reset() {
  span_windows_.clear();
  complete_ = false;
  discrepancy_ = margin_ = span_ = 0.0;
  error_.setZero();
}

void ImuDrift::add(double start, double end, const Eigen::Vector2d& raw, const ImuBiasFilter::Regressor& H,
                   bool airborne, const ImuBiasFilter& biases) {
  if (windows_ <= 0) return;
  const bool chains = !span_windows_.empty() && start - span_windows_.back().end <= kChainGap &&
                      start >= span_windows_.back().end - kChainGap;
  if (!airborne || !chains) reset();
  if (!airborne || !raw.allFinite() || !H.allFinite()) return;
  span_windows_.push_back({start, end, raw, H, biases});
  while (static_cast<int>(span_windows_.size()) > windows_) span_windows_.pop_front();
  complete_ = static_cast<int>(span_windows_.size()) == windows_;
  if (!complete_) {
    discrepancy_ = margin_ = 0.0;
    error_.setZero();
    return;
  }
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  ImuBiasFilter::Regressor H_sum = ImuBiasFilter::Regressor::Zero();
  for (const Window& w : span_windows_) {
    sum += w.raw;
    H_sum += w.H;
  }
  const ImuBiasFilter& before = span_windows_.front().biases;
  error_ = sum - before.predict(H_sum);
  discrepancy_ = error_.norm();
  margin_ = 2.0 * before.predict_sigma(H_sum);
  span_ = span_windows_.back().end - span_windows_.front().start;
}

}  // namespace kestrel
