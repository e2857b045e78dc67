#pragma once
// What `kestrel odometry` and `kestrel map` share while they work through a
// scan sequence: the progress line on stderr and the per-scan time figures.
#include <cstddef>
#include <vector>

namespace kestrel::cli {

/// The q-quantile (0..1) of `v` by rank (q = 0.5: median, 1: maximum); 0 if empty.
double percentile(std::vector<double> v, double q);

/// CPU time of this process, ms.
double cpu_ms();

/// A live "scan i/N" line on a terminal. Off a terminal it prints one line
/// per 10 % if `log_lines`, else nothing (a log file does not want \r lines).
class Progress {
 public:
  /// `total` 0: not known (a recording's scans): the line counts without a bar.
  Progress(size_t total, bool quiet, bool log_lines = true);
  /// Scan `done` of the total took `ms`; `median_ms` so far.
  void update(size_t done, double ms, double median_ms);

 private:
  size_t total_;
  bool quiet_, tty_, log_lines_;
  int last_decile_ = -1;
};

}  // namespace kestrel::cli
