#pragma once
// Late inputs for a recursive filter: every accepted input is kept for a
// while together with the filter state after it. An input older than the
// newest is inserted at its own time stamp, the state before it restored,
// and every later input re-applied, so the result equals applying all inputs
// in time order. The LiDAR odometry arrives a processing time late while the
// IMU keeps coming; this is how both estimation plugins take it.
//
// Filter: the whole filter state (copyable). Input: one measurement.
// The apply function is `void(const Input&, double t, Filter&)`.
#include <algorithm>
#include <cstddef>
#include <deque>
#include <iterator>
#include <limits>
#include <utility>

namespace kestrel::estimation {

template <class Filter, class Input>
class ReplayHistory {
 public:
  struct Entry {
    double t = 0.0;
    Input input;
    Filter after;  ///< the filter once this entry is applied
  };

  explicit ReplayHistory(Filter initial = {}) : base_(std::move(initial)) {}

  /// Inserts `input` stamped t and re-applies it and everything after it.
  /// Returns how many later inputs were re-applied (0 for an on-time input).
  template <class Apply>
  size_t insert(double t, Input input, Apply&& apply) {
    const auto it = std::upper_bound(history_.begin(), history_.end(), t,
                                     [](double s, const Entry& e) { return s < e.t; });
    const size_t k = static_cast<size_t>(it - history_.begin());
    const size_t later = history_.size() - k;
    history_.insert(it, Entry{t, std::move(input), Filter{}});
    newest_t_ = std::max(newest_t_, history_.back().t);
    Filter f = k == 0 ? base_ : history_[k - 1].after;
    for (size_t i = k; i < history_.size(); ++i) {
      apply(history_[i].input, history_[i].t, f);
      history_[i].after = f;
    }
    return later;
  }

  /// Drops the entries older than `cutoff`, folding them into the base state.
  /// `on_final` sees each dropped entry: its `after` will not change again.
  template <class OnFinal>
  void prune(double cutoff, OnFinal&& on_final) {
    while (!history_.empty() && history_.front().t < cutoff) {
      on_final(history_.front());
      base_ = std::move(history_.front().after);
      history_.pop_front();
    }
  }

  /// The filter after the newest input at or before t (the base state if none is).
  const Filter& at_or_before(double t) const {
    const auto it = std::upper_bound(history_.begin(), history_.end(), t,
                                     [](double s, const Entry& e) { return s < e.t; });
    return it == history_.begin() ? base_ : std::prev(it)->after;
  }
  const Filter& newest() const { return history_.empty() ? base_ : history_.back().after; }
  double newest_t() const { return newest_t_; }
  const std::deque<Entry>& entries() const { return history_; }

 private:
  std::deque<Entry> history_;  // sorted by t
  Filter base_;                // the filter before history_.front()
  double newest_t_ = -std::numeric_limits<double>::infinity();
};

}  // namespace kestrel::estimation
