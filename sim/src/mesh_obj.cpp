// Wavefront OBJ meshes: "v x y z [w]" vertices and "f" faces whose corners
// are "i", "i/t", "i//n" or "i/t/n", numbered from 1, or from the end of the
// vertices read so far when negative (-1 the last). A face of more corners
// becomes a fan of triangles (1 2 3, 1 3 4, ...). Every other line
// (texture coordinates, normals, groups, materials, lines, points) is
// ignored, as is everything from a '#'.
#include <cmath>

#include "mesh_read.hpp"
#include "mesh_text.hpp"

namespace kestrel::sim::mesh {
namespace {

class ObjReader {
 public:
  explicit ObjReader(const MeshFile& f) : f_(f), words_(f.bytes, 1, '#') { m_.file = f.path; }

  MeshSpec read() {
    for (std::string_view key = words_.next(); !key.empty(); key = words_.next()) {
      if (key == "v") vertex();
      else if (key == "f") face();
      else words_.skip_line();
    }
    // A face may name a vertex that a later line gives (the format does not
    // forbid it), so a number beyond the vertices is known bad only now.
    if (highest_ >= int64_t(m_.vertices.size()))
      fail_at(f_, highest_line_, "a face names vertex " + std::to_string(highest_ + 1) + " of " +
                                     std::to_string(m_.vertices.size()));
    return std::move(m_);
  }

 private:
  [[noreturn]] void bad(const std::string& what) const { fail_at(f_, words_.line(), what); }

  void vertex() {
    if (m_.vertices.size() == kMaxVertices) bad("more vertices than a mesh can index");
    Vec3 v;
    for (Eigen::Index k = 0; k < 3; ++k) {
      const std::string_view w = words_.next_on_line();
      if (w.empty()) bad("a vertex needs x, y and z");
      const std::optional<double> x = parse_real(w);
      if (!x) bad("a vertex coordinate must be a number, not " + quoted(w));
      v[k] = *x;
    }
    if (!v.allFinite()) bad("a vertex that is not finite");
    // w, or the colour r g b that some writers append: numbers, unused.
    int extra = 0;
    for (std::string_view w = words_.next_on_line(); !w.empty(); w = words_.next_on_line())
      if (++extra > 4 || !parse_real(w)) bad("a vertex line has " + quoted(w) + " after x y z (at most w, or r g b [a])");
    m_.vertices.push_back(v);
  }

  void face() {
    int corners = 0, first = 0, previous = 0;
    for (std::string_view w = words_.next_on_line(); !w.empty(); w = words_.next_on_line()) {
      const int v = corner(w);
      if (corners == 0) first = v;
      else if (corners >= 2) m_.triangles.emplace_back(first, previous, v);
      previous = v;
      ++corners;
    }
    if (corners < 3) bad("a face of " + std::to_string(corners) + " vertices (3 or more)");
  }

  // "i", "i/t", "i//n", "i/t/n": the vertex index, 0-based. t and n must be
  // integers where given but are not used.
  int corner(std::string_view w) {
    const size_t slash = w.find('/');
    const std::string_view index = w.substr(0, slash);
    if (slash != std::string_view::npos) {
      const std::string_view rest = w.substr(slash + 1);
      const size_t second = rest.find('/');
      const std::string_view t = rest.substr(0, second), n = second == std::string_view::npos ? "" : rest.substr(second + 1);
      const bool ok = (t.empty() || parse_integer(t)) &&
                      (second == std::string_view::npos || (!n.empty() && parse_integer(n)));
      if (!ok || (t.empty() && second == std::string_view::npos))
        bad("a face corner must be i, i/t, i//n or i/t/n, not " + quoted(w));
    }
    const std::optional<int64_t> i = parse_integer(index);
    if (!i || *i == 0) bad("a face corner's vertex must be a number other than 0, not " + quoted(w));
    const auto have = int64_t(m_.vertices.size());
    if (*i < 0) {
      if (*i < -have) bad("a face names vertex " + std::to_string(*i) + " with " + std::to_string(have) + " before it");
      return int(have + *i);
    }
    if (*i > int64_t(kMaxVertices)) bad("a face names vertex " + std::to_string(*i) + ", more than a mesh can index");
    if (*i - 1 > highest_) {
      highest_ = *i - 1;
      highest_line_ = words_.line();
    }
    return int(*i - 1);
  }

  const MeshFile& f_;
  Words words_;
  MeshSpec m_;
  int64_t highest_ = -1;  ///< the highest 0-based vertex a face names
  size_t highest_line_ = 0;
};

}  // namespace

MeshSpec read_obj(const MeshFile& f) { return ObjReader(f).read(); }

}  // namespace kestrel::sim::mesh
