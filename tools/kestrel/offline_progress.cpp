#include "offline_progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>

namespace kestrel::cli {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

Progress::Progress(size_t total, bool quiet, bool log_lines)
    : total_(total), quiet_(quiet), tty_(isatty(2) != 0), log_lines_(log_lines) {}

void Progress::update(size_t done, double ms, double median_ms) {
  if (quiet_) return;
  if (total_ == 0) {  // a recording: the count is known at its end
    if (tty_) std::fprintf(stderr, "\r  scan %zu  %6.1f ms  median %6.1f ms ", done, ms, median_ms);
    else if (log_lines_ && done % 100 == 0) std::fprintf(stderr, "  scan %zu  median %.1f ms per scan\n", done, median_ms);
    return;
  }
  const int pct = static_cast<int>(100 * done / total_);
  if (tty_) {
    char bar[21];
    const size_t filled = std::min<size_t>(20, 20 * done / total_);
    for (size_t i = 0; i < 20; ++i) bar[i] = i < filled ? '#' : '.';
    bar[20] = '\0';
    std::fprintf(stderr, "\r  [%s] scan %zu/%zu (%3d %%)  %6.1f ms  median %6.1f ms ", bar, done, total_, pct, ms,
                 median_ms);
    if (done == total_) std::fprintf(stderr, "\n");
  } else if (log_lines_ && pct / 10 != last_decile_) {
    last_decile_ = pct / 10;
    std::fprintf(stderr, "  scan %zu/%zu (%3d %%)  median %.1f ms per scan\n", done, total_, pct, median_ms);
  }
}

}  // namespace kestrel::cli
