#pragma once
// An Ouster pcap capture as the offline commands' ScanSource: its sweeps
// (assembled as the `ouster` hardware plugin assembles them, on the same
// clock: the capture's first packet is t = 0) and its IMU samples.
#include <memory>
#include <string>

#include "scan_source.hpp"

namespace kestrel::cli {

/// Reads the whole capture once to count its sweeps, gather its IMU and
/// find any error before the first scan is used; throws std::runtime_error
/// naming the file (and the record) otherwise. Without libpcap at build
/// time it throws saying so.
std::unique_ptr<scanio::ScanSource> open_pcap_scan_source(const std::string& pcap, const std::string& metadata);

}  // namespace kestrel::cli
