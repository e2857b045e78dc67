// A ScanFeed as a scan sequence (see export_feed.hpp).
#include "export_feed.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "imu_file.hpp"

namespace kestrel::cli {

int export_feed(ScanFeed& feed, const std::string& out, scanio::ScanFormat format, double start, double duration) {
  std::fprintf(stderr, "kestrel export-sequence: %s\n", feed.describe().c_str());
  scanio::SequenceMeta meta = feed.meta();
  meta.bin_layout = scanio::BinLayout::Xyzit;  // .bin keeps per-point times as a 5th float
  std::optional<scanio::SequenceWriter> writer;
  std::vector<ImuSample> kept, imu;  // kept: the samples over the exported sweeps
  Scan scan;
  double t0 = NAN, t_first = NAN, t_last = NAN;
  while (feed.next(&scan, &imu)) {
    if (std::isnan(t0)) t0 = scan.stamp;
    if (scan.end_time() > t0 + start + duration) break;  // time order: so are all after it
    if (scan.stamp < t0 + start) continue;
    if (!writer) {
      writer.emplace(out, format, meta);
      t_first = scan.stamp;
    }
    for (const ImuSample& s : imu)
      if (s.t >= t_first) kept.push_back(s);
    writer->write(scan, feed.file_name());
    t_last = scan.end_time();
    if (writer->written() % 100 == 0) std::fprintf(stderr, "\r  %zu scans exported", writer->written());
  }
  if (!writer) throw std::runtime_error("no sweep of " + feed.describe() + " is in the chosen time range");
  writer->finish();
  if (feed.imu_count() > 0) scanio::write_imu_file(out + "/imu.txt", kept);
  std::printf("exported %zu sweeps (%.2f s from t = %.3f s) as .%s to %s", writer->written(), t_last - t_first,
              t_first, scanio::to_string(format), out.c_str());
  if (feed.imu_count() > 0) std::printf(", %zu IMU samples to %s/imu.txt", kept.size(), out.c_str());
  std::printf("\n");
  return 0;
}

}  // namespace kestrel::cli
