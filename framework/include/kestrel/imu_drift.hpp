#pragma once
// The IMU-response check's second statistic: a slow slip (imu_response.hpp).
//
// An estimate that lags the vehicle by a few tenths of a m/s^2 stays under
// the short window's limit: in the tunnel a LiDAR odometry slid 0.3 m/s^2
// behind for 8 s, 0.57 m/s per 2 s window against a 1 m/s limit, and the
// vehicle flew 20 m on before the command check saw it. Summed over
// consecutive windows the slip grows with the span (2.4 m/s over 8 s),
// while what the biases leave is a random error per window.
//
// Two things would hide it, and are taken out:
// - the bias filter learns the slip's windows if they pass its gate (a
//   constant lag looks like an accelerometer bias at a constant heading).
//   Each window here is judged by the biases as they were when the span's
//   first window came in, so what the span taught the filter is not used to
//   excuse the span;
// - those older biases' uncertainty acts on every window of the span alike,
//   so the margin is 2 sigma of their share in the summed integral, not a
//   sum of independent ones.
// The windows must follow each other without a gap and all be in the air:
// a gap (an unusable estimate, an IMU dropout, the ground) starts a new span.
#include <deque>

#include "kestrel/imu_bias_filter.hpp"
#include "kestrel/types.hpp"

namespace kestrel {

class ImuDrift {
 public:
  /// windows: how many consecutive response windows make a span (0 disables).
  explicit ImuDrift(int windows) : windows_(windows) {}

  /// A response window [start, end] that did not overlap the last one: its
  /// raw integral (IMU minus estimate, m/s), regressor and whether it was in
  /// the air, with the bias filter as it was before it was learnt from.
  void add(double start, double end, const Eigen::Vector2d& raw, const ImuBiasFilter::Regressor& H, bool airborne,
           const ImuBiasFilter& biases);
  void reset();

  /// Whether the last add() completed a span: the figures below mean something.
  bool complete() const { return complete_; }
  /// |sum of the span's windows less the first window's biases' share|, m/s.
  double discrepancy() const { return discrepancy_; }
  /// 2 sigma of those biases' share in the sum, m/s.
  double margin() const { return margin_; }
  /// How much faster the vehicle moves than estimated (map x, y), gained over the span.
  const Eigen::Vector2d& velocity_error() const { return error_; }
  /// s, first window's start to last window's end, of the last complete span.
  double span() const { return span_; }
  int windows() const { return windows_; }

 private:
  struct Window {
    double start, end;
    Eigen::Vector2d raw;
    ImuBiasFilter::Regressor H;
    ImuBiasFilter biases;  ///< before this window was learnt
  };
  /// s between one window's end and the next's start that still chains them
  /// (a control step or two; a gap longer than the IMU's kMaxGap breaks it).
  static constexpr double kChainGap = 0.1;
  int windows_;
  std::deque<Window> span_windows_;
  bool complete_ = false;
  double discrepancy_ = 0.0, margin_ = 0.0, span_ = 0.0;
  Eigen::Vector2d error_ = Eigen::Vector2d::Zero();
};

}  // namespace kestrel
