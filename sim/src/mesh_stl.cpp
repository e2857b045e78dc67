// STL meshes, ASCII and binary. Binary: an 80-byte header, a little-endian
// uint32 triangle count, then 50 bytes a triangle (normal, three corners as
// float32 x y z, a uint16 attribute). ASCII: "solid [name]", then per
// triangle "facet normal nx ny nz / outer loop / vertex x y z (three times) /
// endloop / endfacet", and "endsolid [name]"; keywords in any case.
//
// Some binary writers start their header with "solid" too, so the word alone
// does not tell: a file that starts with it is binary only if its size is
// exactly what its triangle count says.
//
// STL has no shared vertices: each triangle gives its corners. Equal
// corners become one vertex, and a triangle left with two equal corners
// is dropped (it has no area), as VTK's reader did before these readers.
#include <cctype>
#include <cstring>
#include <unordered_map>

#include "mesh_read.hpp"
#include "mesh_text.hpp"

namespace kestrel::sim::mesh {
namespace {

constexpr size_t kHeaderBytes = 84, kTriangleBytes = 50;

// Corners to vertices, equal coordinates to one vertex.
class Welder {
 public:
  Welder(const MeshFile& f, MeshSpec& m) : f_(f), m_(m) {}

  void add(const Vec3 (&corner)[3]) {
    const Eigen::Vector3i t(id(corner[0]), id(corner[1]), id(corner[2]));
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) m_.triangles.push_back(t);
  }

 private:
  struct Key {
    uint64_t bits[3];
    bool operator==(const Key& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
  };
  struct Hash {
    size_t operator()(const Key& k) const {
      uint64_t h = 1469598103934665603ull;
      for (uint64_t b : k.bits) h = (h ^ b) * 1099511628211ull;
      return size_t(h ^ (h >> 29));
    }
  };

  int id(const Vec3& v) {
    Key k;
    for (int i = 0; i < 3; ++i) {
      const double c = v[i] == 0.0 ? 0.0 : v[i];  // -0 and 0 are one coordinate
      std::memcpy(&k.bits[i], &c, 8);
    }
    if (m_.vertices.size() == kMaxVertices) fail(f_, "more vertices than a mesh can index");
    const auto [it, added] = ids_.try_emplace(k, int(m_.vertices.size()));
    if (added) m_.vertices.push_back(v);
    return it->second;
  }

  const MeshFile& f_;
  MeshSpec& m_;
  std::unordered_map<Key, int, Hash> ids_;
};

uint32_t le32(const char* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

float le_float(const char* p) {
  const uint32_t bits = le32(p);
  float v;
  std::memcpy(&v, &bits, 4);
  return v;
}

bool keyword_is(std::string_view w, std::string_view keyword) {
  if (w.size() != keyword.size()) return false;
  for (size_t i = 0; i < w.size(); ++i)
    if (char(std::tolower(static_cast<unsigned char>(w[i]))) != keyword[i]) return false;
  return true;
}

MeshSpec read_binary(const MeshFile& f) {
  const size_t size = f.bytes.size();
  if (size < kHeaderBytes)
    fail(f, "a binary STL of " + std::to_string(size) + " bytes has no triangle count (84 bytes of header)");
  const uint32_t count = le32(f.bytes.data() + 80);
  const uint64_t need = kHeaderBytes + kTriangleBytes * uint64_t(count);
  // Checked before anything is allocated by the count (6.5 GB for 0x81818181).
  if (need != size)
    fail(f, "binary STL declares " + std::to_string(count) + " triangles (" + std::to_string(need) +
                " bytes), but the file has " + std::to_string(size));
  MeshSpec m;
  m.file = f.path;
  m.triangles.reserve(count);
  Welder weld(f, m);
  for (uint32_t t = 0; t < count; ++t) {
    const char* r = f.bytes.data() + kHeaderBytes + kTriangleBytes * size_t(t) + 12;  // past the normal
    Vec3 corner[3];
    for (int c = 0; c < 3; ++c)
      corner[c] = Vec3(le_float(r + 12 * c), le_float(r + 12 * c + 4), le_float(r + 12 * c + 8));
    for (const Vec3& c : corner)
      if (!c.allFinite()) fail(f, "binary STL triangle " + std::to_string(t) + " has a corner that is not finite");
    weld.add(corner);
  }
  return m;
}

class AsciiReader {
 public:
  explicit AsciiReader(const MeshFile& f) : f_(f), words_(f.bytes) { m_.file = f.path; }

  MeshSpec read() {
    Welder weld(f_, m_);
    expect("solid");
    words_.skip_line();  // the solid's name
    for (;;) {
      const std::string_view w = words_.next();
      if (keyword_is(w, "endsolid")) {
        words_.skip_line();
        const std::string_view after = words_.next();
        if (after.empty()) return std::move(m_);
        // Some files hold several solids one after another.
        if (!keyword_is(after, "solid")) bad("expected 'solid' or the end of the file after 'endsolid', found " + quoted(after));
        words_.skip_line();
        continue;
      }
      if (!keyword_is(w, "facet")) bad("expected 'facet' or 'endsolid', found " + found(w));
      expect("normal");
      for (int k = 0; k < 3; ++k) number();  // the normal: not used, the winding says it
      expect("outer");
      expect("loop");
      Vec3 corner[3];
      for (Vec3& c : corner) {
        expect("vertex");
        for (Eigen::Index k = 0; k < 3; ++k) c[k] = number();
        if (!c.allFinite()) bad("a vertex that is not finite");
      }
      expect("endloop");
      expect("endfacet");
      weld.add(corner);
    }
  }

 private:
  [[noreturn]] void bad(const std::string& what) const { fail_at(f_, words_.line(), what); }

  static std::string found(std::string_view w) { return w.empty() ? "the end of the file" : quoted(w); }

  void expect(std::string_view keyword) {
    const std::string_view w = words_.next();
    if (!keyword_is(w, keyword)) bad("expected '" + std::string(keyword) + "', found " + found(w));
  }

  double number() {
    const std::string_view w = words_.next();
    const std::optional<double> v = parse_real(w);
    if (!v) bad("expected a number, found " + found(w));
    return *v;
  }

  const MeshFile& f_;
  Words words_;
  MeshSpec m_;
};

}  // namespace

MeshSpec read_stl(const MeshFile& f) {
  const bool says_solid = f.bytes.size() >= 5 && keyword_is(f.bytes.substr(0, 5), "solid");
  const bool binary_size =
      f.bytes.size() >= kHeaderBytes &&
      f.bytes.size() == kHeaderBytes + kTriangleBytes * uint64_t(le32(f.bytes.data() + 80));
  if (says_solid && !binary_size) return AsciiReader(f).read();
  return read_binary(f);
}

}  // namespace kestrel::sim::mesh
