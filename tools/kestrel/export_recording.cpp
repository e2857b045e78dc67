#include "export_recording.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include "imu_file.hpp"

namespace kestrel::cli {

int export_recording(const RecordingInput& input, const std::string& out, scanio::ScanFormat format, double start,
                     double duration) {
  const std::unique_ptr<ScanFeed> feed = open_recording_feed(input);
  std::optional<scanio::SequenceWriter> writer;
  std::vector<ImuSample> imu_out, imu;
  Scan scan;
  double t0 = NAN, t_last = NAN;
  while (feed->next(&scan, &imu)) {
    if (std::isnan(t0)) t0 = scan.stamp;
    const double from = t0 + start, to = t0 + start + duration;
    for (const ImuSample& s : imu)
      if (s.t >= from && s.t <= to) imu_out.push_back(s);
    if (scan.stamp < from || scan.end_time() > to) continue;
    if (!writer) writer.emplace(out, format, feed->meta());
    writer->write(scan);
    t_last = scan.end_time();
  }
  if (!writer) throw std::runtime_error(feed->describe() + " has no sweep in the chosen time range");
  writer->finish();
  if (!input.imu_topic.empty()) scanio::write_imu_file(out + "/imu.txt", imu_out);
  std::printf("exported %zu sweeps (%.1f s from stamp %.3f s) as .%s to %s", writer->written(), t_last - t0 - start,
              t0 + start, scanio::to_string(format), out.c_str());
  if (!input.imu_topic.empty()) std::printf(", %zu IMU samples to %s/imu.txt", imu_out.size(), out.c_str());
  std::printf("\n");
  return 0;
}

}  // namespace kestrel::cli
