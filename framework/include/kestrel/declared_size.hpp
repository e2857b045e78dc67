#pragma once
// Refuses a point cloud or mesh file whose header declares more entries than
// the file's bytes can hold, before PCL or VTK (which allocate from the
// header) read it. Each throws std::runtime_error "<kind> '<path>': ..." with
// the declared and the actual size; a file that passes may still be
// malformed in other ways, which the reader reports.
//
// Its own static library (kestrel_declared_size), not part of
// libkestrel_framework: the simulator library links it without the framework.
#include <string>

namespace kestrel {

void check_pcd_size(const std::string& path, const std::string& kind);
/// `line_per_entry`: an ASCII file's entries must each be one line with all
/// their values, as VTK's reader (which reads past a short line) needs.
void check_ply_size(const std::string& path, const std::string& kind, bool line_per_entry = false);
/// Binary STL only (by VTK's own test of the first 256 bytes); ASCII passes.
void check_stl_size(const std::string& path, const std::string& kind);

/// An OBJ file's faces, lines and points must name vertices it has.
void check_obj_indices(const std::string& path, const std::string& kind);

}  // namespace kestrel
