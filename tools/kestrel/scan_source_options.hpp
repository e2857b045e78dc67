#pragma once
// The input options the offline commands share: a scan folder (--scans DIR)
// or an Ouster capture (--pcap FILE --metadata FILE). A new kind of input
// adds its options here and a ScanSource (tools/scanio/scans/scan_source.hpp).
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "scan_source.hpp"

namespace kestrel::cli {

constexpr const char* kScanSourceUsage = "(--scans DIR | --pcap FILE --metadata FILE)";

struct ScanSourceOptions {
  std::string scans;     ///< --scans DIR
  std::string pcap;      ///< --pcap FILE
  std::string metadata;  ///< --metadata FILE (the sensor's, with --pcap)
  bool given() const { return !scans.empty() || !pcap.empty(); }
  /// The input as the user named it (a folder or a file).
  const std::string& input() const { return scans.empty() ? pcap : scans; }
};

/// Takes the options out of `args`.
ScanSourceOptions take_scan_source_options(Args& args);
/// Opens the one input the options name; throws std::invalid_argument for a
/// contradictory set (both, --pcap without --metadata, --period with a
/// capture) and std::runtime_error naming an unreadable file.
std::unique_ptr<scanio::ScanSource> open_scan_source(const ScanSourceOptions& o, std::optional<double> period);

}  // namespace kestrel::cli
