#pragma once
// A PLY file's header as mesh_ply_header.cpp reads it and mesh_ply.cpp reads
// the data by (internal to libkestrel_sim). From the PLY format's
// description: a header of text lines "ply", "format <encoding> 1.0",
// "element <name> <count>" each followed by its "property <type> <name>" or
// "property list <count type> <item type> <name>" lines, "comment" and
// "obj_info" lines anywhere, and "end_header"; then the elements' entries
// in the header's order, each entry its properties in order.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh_read.hpp"

namespace kestrel::sim::mesh {

enum class PlyType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
/// Bytes of one value in a binary file.
size_t ply_bytes(PlyType t);
bool ply_integral(PlyType t);
bool ply_signed(PlyType t);

enum class PlyEncoding { Ascii, LittleEndian, BigEndian };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  ///< a scalar's type, a list's item type
  bool list = false;
  PlyType count_type = PlyType::UInt8;  ///< a list's length type (an integer type)
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  size_t line = 0;  ///< of its "element" line, for messages
};

constexpr size_t kNone = size_t(-1);

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::vector<PlyElement> elements;
  size_t data_at = 0;    ///< byte offset of the first entry
  size_t data_line = 0;  ///< its line, for ASCII messages
  // What a mesh is made of: which element and properties.
  size_t vertex = kNone;                          ///< index of the "vertex" element
  size_t axis[3] = {kNone, kNone, kNone};         ///< its x, y, z properties
  size_t face = kNone;                            ///< index of the "face" element
  size_t face_list = kNone;                       ///< its vertex_indices (or vertex_index) list
};

/// Reads and checks the header: its grammar, a vertex element with scalar
/// x, y and z, a face element with an integer vertex list, and that the
/// declared entries can fit in the bytes after it (at least one byte a
/// value), so that nothing is allocated by a count the file cannot hold.
PlyHeader read_ply_header(const MeshFile& f);

}  // namespace kestrel::sim::mesh
