// Built instead of pcl_formats.cpp when PCL's io module is missing: .bin
// and .pcd scans still read, PLY and writing PCD or PLY say why they do not.
#include <stdexcept>

#include "scan_file.hpp"

namespace kestrel::scanio {

CloudFile read_ply_cloud(const std::string& path) {
  throw std::runtime_error("scan file '" + path +
                           "': ply needs PCL's io module, which this build of Kestrel lacks; use .pcd or .bin");
}

void write_pcl_cloud(const std::string& path, const Scan&, ScanFormat format) {
  throw std::runtime_error("cannot write '" + path + "': " + to_string(format) +
                           " needs PCL's io module, which this build of Kestrel lacks; use .bin");
}

void write_pcl_points(const std::string& path, const std::vector<Vec3f>&, ScanFormat format) {
  throw std::runtime_error("cannot write '" + path + "': " + to_string(format) +
                           " needs PCL's io module, which this build of Kestrel lacks");
}

}  // namespace kestrel::scanio
