// Malformed mesh files: each is an std::invalid_argument naming the file,
// the line for the text formats, and what is wrong; nothing is allocated by
// a count the file cannot hold.
#include <gtest/gtest.h>

#include "mesh_files.hpp"

using namespace kestrel;
using namespace kestrel::sim;
using namespace kestrel::sim::test;

namespace {

const std::string kTriangleHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

std::string ply_error(const std::string& bytes) { return mesh_error("bad.ply", bytes); }

}  // namespace

TEST(MeshErrors, AHeaderClaimingABillionVerticesIsRefusedBeforeAllocating) {
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n";
  const size_t header = ply.size();
  ply += std::string(1024 - header, '\0');
  EXPECT_EQ(ply_error(ply), "<file>: line 3: the header declares 1000000000 'vertex' entries of at least 12 bytes, "
                            "but only " + std::to_string(1024 - header) + " bytes follow it");
  // 10^18 would be beyond what reserve() can even ask for (std::length_error, not this message).
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 1000000000000000000\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n"),
            "<file>: line 3: the header declares 1000000000000000000 'vertex' entries of at least 3 values (a byte "
            "each), but only 6 bytes follow it");
  // An element of no interest is held against the size too.
  EXPECT_EQ(ply_error("ply\nformat binary_big_endian 1.0\nelement junk 4000000000\nproperty double a\n"
                      "end_header\n"),
            "<file>: line 3: the header declares 4000000000 'junk' entries of at least 8 bytes, but only 0 bytes "
            "follow it");
}

TEST(MeshErrors, PlyHeaderProblemsNameTheirLine) {
  EXPECT_EQ(ply_error("plx\n"), "<file>: line 1: not a PLY file (its first line is not 'ply')");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 3\n"), "<file>: the PLY header has no 'end_header' line");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nend_header 7\n"), "<file>: line 3: 'end_header' with more on its line");
  EXPECT_EQ(ply_error("ply\nformat ascii 2.0\n"),
            "<file>: line 2: expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex -3\n"),
            "<file>: line 3: expected 'element <name> <count>' with a count of 0 or more");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty real x\n"),
            "<file>: line 4: unknown property type 'real'");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement face 3\nproperty list float int vertex_indices\n"),
            "<file>: line 4: a list's count type must be an integer type, not 'float'");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n3 0 0 0\n"),
            "<file>: line 7: the face's 'vertex_indices' must be a list of integers");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float z\nend_header\n0 0\n"),
            "<file>: line 3: the 'vertex' element has no 'y' property");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                      "end_header\n0 0 0\n"),
            "<file>: the PLY header has no 'face' element (a point cloud, not a mesh)");
}

TEST(MeshErrors, PlyAsciiDataProblemsNameTheirLine) {
  const std::string v = "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_EQ(ply_error(kTriangleHead + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"),
            "<file>: line 11: 'vertex' entry 1: expected a number, found 'zero'");
  EXPECT_EQ(ply_error(kTriangleHead + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"),
            "<file>: line 11: 'vertex' entry 1: a vertex that is not finite");
  EXPECT_EQ(ply_error(kTriangleHead + v + "300 0 1 2\n"),
            "<file>: line 13: 'face' entry 0: expected an integer of 0..255, found '300'");
  EXPECT_EQ(ply_error(kTriangleHead + v + "3 0 1 2.5\n"),
            "<file>: line 13: 'face' entry 0: expected an integer of -2147483648..2147483647, found '2.5'");
  EXPECT_EQ(ply_error(kTriangleHead + v + "2 0 1\n"), "<file>: line 13: 'face' entry 0: a face of 2 vertices (3 or more)");
  EXPECT_EQ(ply_error(kTriangleHead + v + "3 0 1 -1\n"), "<file>: line 13: 'face' entry 0: a face names vertex -1 of 3");
  EXPECT_EQ(ply_error(kTriangleHead + v + "3 0 1 2\n7\n"), "<file>: line 14: data after the last entry: '7'");
}

TEST(MeshErrors, PlyBinaryDataProblemsNameTheEntryAndByte) {
  std::string head = kTriangleHead;
  head.replace(head.find("ascii"), 5, "binary_little_endian");
  const std::string vertices(36, '\0');
  EXPECT_EQ(ply_error(head + vertices + std::string("\x03\0\0\0\0\1\0\0", 8)),
            "<file>: 'face' entry 0 (byte " + std::to_string(head.size() + 41) + "): the file ends inside this entry");
  EXPECT_EQ(ply_error(head + std::string(4, '\0') + std::string("\0\0\xc0\x7f", 4) + std::string(28, '\0') +
                      std::string("\x03\0\0\0\0\1\0\0\0\2\0\0\0", 13)),
            "<file>: 'vertex' entry 0 (byte " + std::to_string(head.size() + 12) + "): a vertex that is not finite");
  EXPECT_EQ(ply_error(head + vertices + std::string("\x03\0\0\0\0\1\0\0\0\2\0\0\0\n", 14)),
            "<file>: 1 bytes after the last entry (byte " + std::to_string(head.size() + 49) + ")");
  // A negative list length in a list that is skipped.
  std::string skipped = "ply\nformat binary_big_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 0\nproperty list uchar int vertex_indices\nelement junk 1\n"
                        "property list char int stuff\nend_header\n";
  EXPECT_EQ(ply_error(skipped + "\xff"), "<file>: 'junk' entry 0 (byte " + std::to_string(skipped.size() + 1) +
                                             "): a list of length -1");
}

TEST(MeshErrors, ObjProblemsNameTheirLine) {
  auto obj_error = [](const std::string& text) { return mesh_error("bad.obj", text); };
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_EQ(obj_error(v + "f 1 2\n"), "<file>: line 4: a face of 2 vertices (3 or more)");
  EXPECT_EQ(obj_error("v 0 0\n"), "<file>: line 1: a vertex needs x, y and z");
  EXPECT_EQ(obj_error("v 0 0 x\n"), "<file>: line 1: a vertex coordinate must be a number, not 'x'");
  EXPECT_EQ(obj_error("v 0 0 inf\n"), "<file>: line 1: a vertex that is not finite");
  EXPECT_EQ(obj_error("v 0 0 0 1 2 3 4 5\n"),
            "<file>: line 1: a vertex line has '5' after x y z (at most w, or r g b [a])");
  EXPECT_EQ(obj_error(v + "f 0 1 2\n"), "<file>: line 4: a face corner's vertex must be a number other than 0, not '0'");
  EXPECT_EQ(obj_error(v + "f 1/x 2 3\n"), "<file>: line 4: a face corner must be i, i/t, i//n or i/t/n, not '1/x'");
  EXPECT_EQ(obj_error(v + "f 1/ 2 3\n"), "<file>: line 4: a face corner must be i, i/t, i//n or i/t/n, not '1/'");
  EXPECT_EQ(obj_error(v + "f 1/1/1/1 2 3\n"),
            "<file>: line 4: a face corner must be i, i/t, i//n or i/t/n, not '1/1/1/1'");
  EXPECT_EQ(obj_error(v + "f -1 -2 -4\n"), "<file>: line 4: a face names vertex -4 with 3 before it");
  // The lowest int64 has no negation (undefined behaviour if it were taken).
  EXPECT_EQ(obj_error(v + "f -9223372036854775808 1 2\n"),
            "<file>: line 4: a face names vertex -9223372036854775808 with 3 before it");
  EXPECT_EQ(obj_error(v + "f -9223372036854775809 1 2\n"),
            "<file>: line 4: a face corner's vertex must be a number other than 0, not '-9223372036854775809'");
  EXPECT_EQ(obj_error(v + "f 1 2 3\n\nf 1 2 4\nv 1 1 1\nf 1 2 9\n"), "<file>: line 8: a face names vertex 9 of 4");
  EXPECT_EQ(obj_error("# nothing\nvt 0 0\n"), "<file>: holds no triangles");
}

TEST(MeshErrors, StlProblemsNameTheirLineOrSize) {
  auto stl_error = [](const std::string& bytes) { return mesh_error("bad.stl", bytes); };
  EXPECT_EQ(stl_error("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendfacet\n"),
            "<file>: line 7: expected 'endloop', found 'endfacet'");
  EXPECT_EQ(stl_error("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 nan\n"),
            "<file>: line 6: a vertex that is not finite");
  EXPECT_EQ(stl_error("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"),
            "<file>: line 4: expected 'vertex', found the end of the file");
  EXPECT_EQ(stl_error("solid s\nendsolid s\nfacet\n"),
            "<file>: line 3: expected 'solid' or the end of the file after 'endsolid', found 'facet'");
  EXPECT_EQ(stl_error("solid s\nendsolid s\n"), "<file>: holds no triangles");
  EXPECT_EQ(stl_error(std::string(60, 'b')), "<file>: a binary STL of 60 bytes has no triangle count (84 bytes of header)");
  std::string binary = stl_binary_of(TestMesh::tent());
  EXPECT_EQ(stl_error(binary + "x"), "<file>: binary STL declares 6 triangles (384 bytes), but the file has 385");
  binary.replace(84 + 50 + 12 + 4, 4, std::string("\0\0\x80\x7f", 4));  // +inf in the second triangle
  EXPECT_EQ(stl_error(binary), "<file>: binary STL triangle 1 has a corner that is not finite");
}
