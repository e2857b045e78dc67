#pragma once
// Refuses a point cloud file whose header declares more entries than the
// file's bytes can hold, before a reader allocates by it (PCL's PLY reader;
// Kestrel's PCD reader, which bounds its allocations itself too). Each
// throws std::runtime_error "<kind> '<path>': ..." with the declared and the
// actual size; a file that passes may still be malformed in other ways,
// which the reader reports.
//
// Its own static library (kestrel_declared_size), not part of
// libkestrel_framework: scanio links it without the framework.
#include <string>

namespace kestrel {

void check_pcd_size(const std::string& path, const std::string& kind);
void check_ply_size(const std::string& path, const std::string& kind);

}  // namespace kestrel
