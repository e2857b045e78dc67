// A ScanSource as a scan sequence (see export_scan_source.hpp).
#include "export_scan_source.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "imu_file.hpp"

namespace kestrel::cli {

int export_scan_source(scanio::ScanSource& source, const std::string& out, scanio::ScanFormat format, double start,
                       double duration) {
  std::fprintf(stderr, "kestrel export-sequence: %s\n", source.describe().c_str());
  scanio::SequenceMeta meta = source.meta();
  meta.bin_layout = scanio::BinLayout::Xyzit;  // .bin keeps per-point times as a 5th float
  scanio::SequenceWriter writer(out, format, meta);
  double t_first = NAN, t_last = NAN;
  for (size_t i = 0; i < source.size(); ++i) {
    const Scan scan = source.read(i);
    if (scan.stamp < start || scan.end_time() > start + duration) continue;
    if (std::isnan(t_first)) t_first = scan.stamp;
    t_last = scan.end_time();
    writer.write(scan, source.output_name(i));
    if (writer.written() % 100 == 0) std::fprintf(stderr, "\r  %zu scans exported", writer.written());
  }
  if (writer.written() == 0) throw std::runtime_error("no sweep of " + source.describe() + " is in the chosen time range");
  writer.finish();
  size_t imu = 0;
  if (!source.imu().empty()) {
    std::vector<ImuSample> kept;
    for (const ImuSample& s : source.imu())
      if (s.t >= t_first && s.t <= t_last) kept.push_back(s);
    scanio::write_imu_file(out + "/imu.txt", kept);
    imu = kept.size();
  }
  std::printf("exported %zu sweeps (%.2f s from t = %.2f s) as .%s to %s", writer.written(), t_last - t_first, t_first,
              scanio::to_string(format), out.c_str());
  if (imu) std::printf(", %zu IMU samples to %s/imu.txt", imu, out.c_str());
  std::printf("\n");
  return 0;
}

}  // namespace kestrel::cli
