#pragma once
// Mesh files written byte by byte for the reader tests (test_mesh_*.cpp):
// each format and encoding from a small mesh, so a test can read one back
// and compare, or break one and look at the message.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "kestrel/sim/world_io.hpp"

namespace kestrel::sim::test {

/// Writes bytes to a file of this name in the temp folder; returns its path.
/// The process id is in the name: ctest -j runs each test in its own process,
/// and two of them writing and removing one file fail each other.
inline std::string mesh_file(const std::string& name, const std::string& bytes) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("kestrel_mesh_" + std::to_string(::getpid()) + "_" + name)).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path;
}

/// load_mesh's message for a file of these bytes, "" if it loads. A message
/// names the file: that part is replaced by "<file>" for comparison.
inline std::string mesh_error(const std::string& name, const std::string& bytes) {
  const std::string path = mesh_file(name, bytes);
  try {
    load_mesh(path);
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    const std::string named = "mesh file '" + path + "': ";
    if (what.rfind(named, 0) == 0) what = "<file>: " + what.substr(named.size());
    std::filesystem::remove(path);
    return what;
  }
  std::filesystem::remove(path);
  return "";
}

/// A tent on a square: 5 vertices, the square one quad, 4 triangles up to
/// the apex. Coordinates are exact in float32 and small whole numbers where
/// a test stores them in integer types.
struct TestMesh {
  std::vector<Vec3> vertices;
  std::vector<std::vector<int>> faces;
  static TestMesh tent(bool whole_numbers = false) {
    TestMesh m;
    if (whole_numbers) m.vertices = {{0, 0, 0}, {3, 0, 0}, {3, 2, 0}, {0, 2, 1}, {1, 1, 3}};
    else m.vertices = {{0, 0, 0}, {1.5, 0, 0}, {1.5, 2.25, 0}, {-0.5, 2.25, 0.125}, {0.75, 1, 3}};
    m.faces = {{0, 1, 2, 3}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
    return m;
  }
  /// The triangles a reader makes of the faces: a fan from each first corner.
  std::vector<Eigen::Vector3i> triangles() const {
    std::vector<Eigen::Vector3i> t;
    for (const auto& f : faces)
      for (size_t k = 2; k < f.size(); ++k) t.emplace_back(f[0], f[k - 1], f[k]);
    return t;
  }
};

/// One value of a PLY type, as text or bytes in the given order.
inline void put_ply_value(std::string& out, const std::string& type, double v, const std::string& format) {
  if (format == "ascii") {
    std::ostringstream s;
    s.precision(17);
    s << v << ' ';
    out += s.str();
    return;
  }
  unsigned char b[8];
  size_t n = 0;
  auto store = [&](const auto x) {
    n = sizeof(x);
    std::memcpy(b, &x, n);
  };
  if (type == "char" || type == "int8") store(int8_t(v));
  else if (type == "uchar" || type == "uint8") store(uint8_t(v));
  else if (type == "short" || type == "int16") store(int16_t(v));
  else if (type == "ushort" || type == "uint16") store(uint16_t(v));
  else if (type == "int" || type == "int32") store(int32_t(v));
  else if (type == "uint" || type == "uint32") store(uint32_t(v));
  else if (type == "float" || type == "float32") store(float(v));
  else store(double(v));
  if (format == "binary_big_endian")
    for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), n);
}

/// A PLY file of the mesh in `format`, x y z of `coordinate` type, with
/// properties and an element around them that a reader must skip: scalars
/// and lists before, between and after the ones it reads.
inline std::string ply_of(const TestMesh& m, const std::string& format, const std::string& coordinate = "float") {
  std::string out = "ply\nformat " + format + " 1.0\ncomment written by mesh_files.hpp\nobj_info a tent\n";
  out += "element vertex " + std::to_string(m.vertices.size()) + "\n";
  out += "property uchar red\nproperty " + coordinate + " x\nproperty list uint8 int16 tags\nproperty " + coordinate +
         " y\nproperty double confidence\nproperty " + coordinate + " z\nproperty int8 flag\n";
  out += "element edge 1\nproperty list ushort uint vertex1\nproperty short crease\n";
  out += "element face " + std::to_string(m.faces.size()) + "\n";
  out += "property uint16 material\nproperty list uint8 int32 vertex_indices\nproperty list int int texcoord\n";
  out += "end_header\n";
  const bool ascii = format == "ascii";
  for (const Vec3& v : m.vertices) {
    put_ply_value(out, "uchar", 200, format);
    put_ply_value(out, coordinate, v.x(), format);
    put_ply_value(out, "uint8", 2, format);
    put_ply_value(out, "int16", -7, format);
    put_ply_value(out, "int16", 300, format);
    put_ply_value(out, coordinate, v.y(), format);
    put_ply_value(out, "double", 0.25, format);
    put_ply_value(out, coordinate, v.z(), format);
    put_ply_value(out, "int8", -1, format);
    if (ascii) out += "\n";
  }
  put_ply_value(out, "ushort", 2, format);
  put_ply_value(out, "uint", 0, format);
  put_ply_value(out, "uint", 4, format);
  put_ply_value(out, "short", -3, format);
  if (ascii) out += "\n";
  for (const auto& f : m.faces) {
    put_ply_value(out, "uint16", 9, format);
    put_ply_value(out, "uint8", double(f.size()), format);
    for (int i : f) put_ply_value(out, "int32", i, format);
    put_ply_value(out, "int", 1, format);
    put_ply_value(out, "int", 5, format);
    if (ascii) out += "\n";
  }
  return out;
}

/// An OBJ file of the mesh, its faces' corners in every form the format
/// has (i, i/t, i//n, i/t/n, negative), with lines a reader ignores.
inline std::string obj_of(const TestMesh& m) {
  std::ostringstream s;
  s.precision(17);
  s << "# a tent\nmtllib tent.mtl\no tent\n";
  for (const Vec3& v : m.vertices) s << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << " 1.0\n";
  s << "vt 0 0\nvt 1 0\nvn 0 0 1\ng sides\nusemtl canvas\ns off\n";
  const int n = int(m.vertices.size());
  for (size_t k = 0; k < m.faces.size(); ++k) {
    s << "f";
    for (int i : m.faces[k]) {
      switch (k % 5) {
        case 0: s << ' ' << i + 1; break;
        case 1: s << ' ' << i + 1 << "/1"; break;
        case 2: s << ' ' << i + 1 << "//1"; break;
        case 3: s << ' ' << i + 1 << "/2/1"; break;
        default: s << ' ' << i - n; break;  // -1 is the last vertex
      }
    }
    s << (k == 1 ? "  # with a comment\n" : "\n");
  }
  s << "l 1 2\n";
  return s.str();
}

/// Triangles as their corners, for formats that do not keep vertex numbers (STL).
inline std::vector<std::array<Vec3, 3>> corners_of(const std::vector<Vec3>& v, const std::vector<Eigen::Vector3i>& t) {
  std::vector<std::array<Vec3, 3>> c;
  for (const auto& tri : t) c.push_back({v[size_t(tri[0])], v[size_t(tri[1])], v[size_t(tri[2])]});
  return c;
}

inline std::string stl_ascii_of(const TestMesh& m) {
  std::ostringstream s;
  s.precision(17);
  s << "solid tent\n";
  for (const auto& c : corners_of(m.vertices, m.triangles())) {
    s << "  facet normal 0 0 1\n    outer loop\n";
    for (const Vec3& v : c) s << "      vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid tent\n";
  return s.str();
}

/// Binary STL; `header` is padded to 80 bytes (a header starting "solid" is
/// what some writers produce).
inline std::string stl_binary_of(const TestMesh& m, const std::string& header = "binary tent") {
  std::string out = header;
  out.resize(80, ' ');
  const auto triangles = corners_of(m.vertices, m.triangles());
  put_ply_value(out, "uint", double(triangles.size()), "binary_little_endian");
  for (const auto& c : triangles) {
    for (double n : {0.0, 0.0, 1.0}) put_ply_value(out, "float", n, "binary_little_endian");
    for (const Vec3& v : c)
      for (int k = 0; k < 3; ++k) put_ply_value(out, "float", v[k], "binary_little_endian");
    put_ply_value(out, "ushort", 0, "binary_little_endian");
  }
  return out;
}

}  // namespace kestrel::sim::test
