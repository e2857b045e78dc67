// The offline commands' input options (see scan_source_options.hpp).
#include "scan_source_options.hpp"

#include <stdexcept>

#include "pcap_scan_source.hpp"

namespace kestrel::cli {

ScanSourceOptions take_scan_source_options(Args& args) {
  ScanSourceOptions o;
  o.scans = take_option(args, "--scans");
  o.pcap = take_option(args, "--pcap");
  o.metadata = take_option(args, "--metadata");
  return o;
}

std::unique_ptr<scanio::ScanSource> open_scan_source(const ScanSourceOptions& o, std::optional<double> period) {
  if (!o.scans.empty() && !o.pcap.empty())
    throw std::invalid_argument("give the scans either as --scans DIR or as --pcap FILE, not both");
  if (!o.metadata.empty() && o.pcap.empty()) throw std::invalid_argument("--metadata goes with --pcap");
  if (!o.pcap.empty()) {
    if (o.metadata.empty())
      throw std::invalid_argument("--pcap needs the sensor's metadata JSON: --metadata FILE");
    if (period)
      throw std::invalid_argument("--period is for scan folders: a capture's sweep period is its lidar_mode's");
    return open_pcap_scan_source(o.pcap, o.metadata);
  }
  return std::make_unique<scanio::FolderScanSource>(o.scans, period);
}

}  // namespace kestrel::cli
