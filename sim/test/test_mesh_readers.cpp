// Kestrel's mesh readers (sim/src/mesh_*.cpp), format by format: a mesh
// written in each format and encoding reads back as exactly its vertices
// and triangles.
#include <gtest/gtest.h>

#include "mesh_files.hpp"

using namespace kestrel;
using namespace kestrel::sim;
using namespace kestrel::sim::test;

namespace {

void expect_same_mesh(const TestMesh& m, const MeshSpec& read, const std::string& what) {
  ASSERT_EQ(read.vertices.size(), m.vertices.size()) << what;
  for (size_t i = 0; i < m.vertices.size(); ++i) EXPECT_EQ(read.vertices[i], m.vertices[i]) << what << " vertex " << i;
  EXPECT_EQ(read.triangles, m.triangles()) << what;
}

MeshSpec load(const std::string& name, const std::string& bytes) {
  const std::string path = mesh_file(name, bytes);
  MeshSpec m = load_mesh(path);
  std::filesystem::remove(path);
  return m;
}

}  // namespace

TEST(MeshPly, EachEncodingReadsBackExactly) {
  const TestMesh m = TestMesh::tent();
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"})
    expect_same_mesh(m, load("tent.ply", ply_of(m, format)), format);
}

TEST(MeshPly, CoordinatesOfEveryScalarTypeAndAlias) {
  const TestMesh m = TestMesh::tent(true);
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"})
    for (const char* type : {"char", "uchar", "short", "ushort", "int", "uint", "float", "double", "int8", "uint8",
                             "int16", "uint16", "int32", "uint32", "float32", "float64"})
      expect_same_mesh(m, load("tent.ply", ply_of(m, format, type)), std::string(format) + " " + type);
}

// Big-endian bytes spelt out, not written by the helper that reads them
// back elsewhere: a triangle of double coordinates and ushort indices.
TEST(MeshPly, BigEndianBinaryByHand) {
  std::string ply = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                    "property double z\nelement face 1\nproperty list uchar ushort vertex_indices\nend_header\n";
  const std::string zero(8, '\0'), one("\x3f\xf0\0\0\0\0\0\0", 8), two("\x40\0\0\0\0\0\0\0", 8);
  ply += zero + zero + zero;
  ply += one + zero + zero;
  ply += zero + two + one;
  ply += std::string("\x03\0\0\0\x02\0\x01", 7);  // 3 corners: 0, 2, 1
  const MeshSpec read = load("be.ply", ply);
  ASSERT_EQ(read.vertices.size(), 3u);
  EXPECT_EQ(read.vertices[1], Vec3(1, 0, 0));
  EXPECT_EQ(read.vertices[2], Vec3(0, 2, 1));
  ASSERT_EQ(read.triangles.size(), 1u);
  EXPECT_EQ(read.triangles[0], Eigen::Vector3i(0, 2, 1));
}

TEST(MeshPly, CRLFLinesAndVertexIndexSpelling) {
  const std::string ply = "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
                          "property float z\r\nelement face 1\r\nproperty list uchar uint vertex_index\r\nend_header\r\n"
                          "0 0 0\r\n1 0 0\r\n0 1 0\r\n3 2 1 0\r\n";
  const MeshSpec read = load("crlf.ply", ply);
  ASSERT_EQ(read.triangles.size(), 1u);
  EXPECT_EQ(read.triangles[0], Eigen::Vector3i(2, 1, 0));
}

TEST(MeshObj, EveryCornerFormReadsBackExactly) {
  const TestMesh m = TestMesh::tent();
  expect_same_mesh(m, load("tent.obj", obj_of(m)), "obj");
}

TEST(MeshObj, FacesMayNameVerticesGivenLater) {
  const MeshSpec read = load("later.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  ASSERT_EQ(read.triangles.size(), 1u);
  EXPECT_EQ(read.triangles[0], Eigen::Vector3i(0, 1, 2));
}

TEST(MeshStl, AsciiAndBinaryReadBackExactly) {
  const TestMesh m = TestMesh::tent();
  const auto expected = corners_of(m.vertices, m.triangles());
  for (const auto& [name, bytes] : {std::pair<std::string, std::string>{"ascii", stl_ascii_of(m)},
                                    {"binary", stl_binary_of(m)},
                                    {"binary whose header says solid", stl_binary_of(m, "solid tent, binary")}}) {
    const MeshSpec read = load("tent.stl", bytes);
    EXPECT_EQ(corners_of(read.vertices, read.triangles), expected) << name;
    // Shared corners are one vertex again, as the PLY and OBJ files have them.
    EXPECT_EQ(read.vertices.size(), m.vertices.size()) << name;
  }
}

TEST(MeshStl, UppercaseKeywordsAndSeveralSolids) {
  const std::string stl = "SOLID a\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 0\n"
                          "ENDLOOP\nENDFACET\nENDSOLID a\nsolid b\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1\n"
                          "vertex 1 0 1\nvertex 0 1 1\nendloop\nendfacet\nendsolid b\n";
  EXPECT_EQ(load("two.stl", stl).triangles.size(), 2u);
}

// VTK's reader merged equal corners and dropped what that left without
// area; the triangles a ray can hit are the same.
TEST(MeshStl, ATriangleWithTwoEqualCornersIsDropped) {
  const std::string stl = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                          "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex -0 0 0\n"
                          "endloop\nendfacet\nendsolid s\n";
  EXPECT_EQ(load("flat.stl", stl).triangles.size(), 1u);
}
