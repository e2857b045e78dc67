// A scan folder as a ScanSource (see scan_source.hpp).
#include "scan_source.hpp"

#include <filesystem>

namespace kestrel::scanio {

std::string FolderScanSource::output_name(size_t i) const {
  return std::filesystem::path(seq_.path(i)).filename().string();
}

std::string FolderScanSource::describe() const {
  return std::to_string(seq_.size()) + " ." + to_string(seq_.format()) + " scans in " + seq_.dir();
}

}  // namespace kestrel::scanio
