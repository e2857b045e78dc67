// PCD scans (Kestrel's reader, tools/scanio/scans/pcd_format.cpp) and PLY
// scans (through PCL, pcl_formats.cpp): one source, built as pcd_fuzzer and
// ply_fuzzer with the file name it writes (the extension picks the format).
#include <pcl/console/print.h>

#include "scan_fuzz.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // PCL's messages per bad input slow the run down
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kestrel::fuzz::read_scan_file(KESTREL_FUZZ_SCAN_FILE, data, size);
  return 0;
}
