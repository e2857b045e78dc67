#pragma once
// Kestrel's own mesh readers (internal to libkestrel_sim): one a format,
// each taking the whole file's bytes, called by load_mesh (mesh_io.cpp).
// They replace VTK's readers, which crashed on malformed input six fuzzing
// rounds in a row (docs/fuzzing.md). Each refuses a malformed file with
// std::invalid_argument "mesh file '<path>': [line N: ]<what is wrong>",
// the type load_mesh's callers catch, and holds every count a file declares
// against its size before allocating by it.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "kestrel/sim/world_spec.hpp"

namespace kestrel::sim::mesh {

/// A mesh file: its path, for messages, and all its bytes.
struct MeshFile {
  std::string path;
  std::string_view bytes;
};

[[noreturn]] inline void fail(const MeshFile& f, const std::string& what) {
  throw std::invalid_argument("mesh file '" + f.path + "': " + what);
}

/// For the text formats: the line (from 1) where the problem is.
[[noreturn]] inline void fail_at(const MeshFile& f, size_t line, const std::string& what) {
  fail(f, "line " + std::to_string(line) + ": " + what);
}

/// Triangles index vertices with int (Eigen::Vector3i): a file with more
/// vertices than that is refused rather than wrapped.
constexpr size_t kMaxVertices = 2147483647;

/// PLY: ascii, binary_little_endian, binary_big_endian (mesh_ply.cpp).
MeshSpec read_ply(const MeshFile& f);
/// Wavefront OBJ: v and f lines (mesh_obj.cpp).
MeshSpec read_obj(const MeshFile& f);
/// STL, ASCII or binary (mesh_stl.cpp).
MeshSpec read_stl(const MeshFile& f);

}  // namespace kestrel::sim::mesh
