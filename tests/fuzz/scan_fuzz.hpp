#pragma once
// The scan file targets (pcd, ply, kitti_bin): one input is one file of the
// format, read as `kestrel odometry` reads a sequence's files. The reader
// documents std::runtime_error naming the file for every rejection.
#include "fuzz_input.hpp"
#include "scan_file.hpp"

namespace kestrel::fuzz {

inline void read_scan_file(const std::string& name, const uint8_t* data, size_t size,
                           scanio::BinLayout layout = scanio::BinLayout::Xyzi) {
  const std::string path = write_scratch(name, std::string_view(reinterpret_cast<const char*>(data), size));
  scanio::ReadOptions opt;
  opt.bin_layout = layout;
  try {
    scanio::read_scan(path, opt);
  } catch (const std::runtime_error& e) {
    require_clear(e, path);
  }
}

}  // namespace kestrel::fuzz
