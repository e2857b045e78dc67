// KITTI-style .bin scans (tools/scanio/scans/bin_format.cpp), in both
// layouts: 4 float32 a point, and 5 with the time.
#include "scan_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kestrel::fuzz::read_scan_file("scan.bin", data, size, kestrel::scanio::BinLayout::Xyzi);
  kestrel::fuzz::read_scan_file("scan.bin", data, size, kestrel::scanio::BinLayout::Xyzit);
  return 0;
}
