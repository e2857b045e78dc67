// PLY meshes: the data after the header (mesh_ply_header.cpp), read by one
// walk over the elements for all three encodings; only where a value comes
// from differs (AsciiValues, BinaryValues). Vertices keep their order, faces
// their winding; a polygon becomes a fan of triangles (0 1 2, 0 2 3, ...).
#include <cmath>
#include <cstring>
#include <limits>

#include "mesh_ply.hpp"
#include "mesh_text.hpp"

namespace kestrel::sim::mesh {
namespace {

// Which entry is being read, for messages.
struct Place {
  const PlyElement* element = nullptr;
  uint64_t entry = 0;
  std::string text() const {
    return element ? "'" + element->name + "' entry " + std::to_string(entry) : std::string("the data");
  }
};

// ASCII: a value is a word; an integer type's value must be an integer in
// its range, so that a count or an index is never a truncated 2.7 or a
// wrapped 300 for a uchar.
class AsciiValues {
 public:
  AsciiValues(const MeshFile& f, const PlyHeader& h)
      : f_(f), words_(f.bytes.substr(h.data_at), h.data_line) {}

  void at(const PlyElement& e, uint64_t i) { place_ = {&e, i}; }

  [[noreturn]] void fail(const std::string& what) const { fail_at(f_, words_.line(), place_.text() + ": " + what); }

  double real(PlyType t) {
    if (ply_integral(t)) return double(integer(t));
    const std::string_view w = word();
    const std::optional<double> v = parse_real(w);
    if (!v) fail("expected a number, found " + quoted(w));
    return *v;
  }

  int64_t integer(PlyType t) {
    const std::string_view w = word();
    const std::optional<int64_t> v = parse_integer(w);
    if (!v || *v < min_of(t) || *v > max_of(t)) fail("expected an integer " + range_of(t) + ", found " + quoted(w));
    return *v;
  }

  void skip(const PlyProperty& p) {
    if (!p.list) {
      real(p.type);
      return;
    }
    const int64_t n = integer(p.count_type);
    if (n < 0) fail("a list of length " + std::to_string(n));
    for (int64_t k = 0; k < n; ++k) real(p.type);  // each is a word of the file: bounded by its size
  }

  void finish() {
    const std::string_view w = words_.next();
    if (!w.empty()) fail_at(f_, words_.line(), "data after the last entry: " + quoted(w));
  }

 private:
  std::string_view word() {
    const std::string_view w = words_.next();
    if (w.empty()) fail("the file ends before this entry's values");
    return w;
  }
  static int64_t min_of(PlyType t) {
    switch (t) {
      case PlyType::Int8: return -128;
      case PlyType::Int16: return -32768;
      case PlyType::Int32: return std::numeric_limits<int32_t>::min();
      default: return 0;
    }
  }
  static int64_t max_of(PlyType t) {
    switch (t) {
      case PlyType::Int8: return 127;
      case PlyType::UInt8: return 255;
      case PlyType::Int16: return 32767;
      case PlyType::UInt16: return 65535;
      case PlyType::Int32: return std::numeric_limits<int32_t>::max();
      default: return std::numeric_limits<uint32_t>::max();
    }
  }
  static std::string range_of(PlyType t) {
    return "of " + std::to_string(min_of(t)) + ".." + std::to_string(max_of(t));
  }

  const MeshFile& f_;
  Words words_;
  Place place_;
};

// Binary: values of their types' sizes, in the file's byte order.
class BinaryValues {
 public:
  BinaryValues(const MeshFile& f, const PlyHeader& h)
      : f_(f), at_(h.data_at), big_endian_(h.encoding == PlyEncoding::BigEndian) {}

  void at(const PlyElement& e, uint64_t i) { place_ = {&e, i}; }

  [[noreturn]] void fail(const std::string& what) const {
    mesh::fail(f_, place_.text() + " (byte " + std::to_string(at_) + "): " + what);
  }

  double real(PlyType t) {
    if (t == PlyType::Float32) {
      const auto bits = uint32_t(raw(4));
      float v;
      std::memcpy(&v, &bits, 4);
      return v;
    }
    if (t == PlyType::Float64) {
      const uint64_t bits = raw(8);
      double v;
      std::memcpy(&v, &bits, 8);
      return v;
    }
    return double(integer(t));
  }

  int64_t integer(PlyType t) {
    const size_t n = ply_bytes(t);
    uint64_t v = raw(n);
    if (ply_signed(t) && (v >> (8 * n - 1)) & 1) v |= ~uint64_t(0) << (8 * n);  // sign-extend
    return int64_t(v);
  }

  void skip(const PlyProperty& p) {
    if (!p.list) {
      advance(ply_bytes(p.type));
      return;
    }
    const int64_t n = integer(p.count_type);
    if (n < 0) fail("a list of length " + std::to_string(n));
    const uint64_t bytes = uint64_t(n) * ply_bytes(p.type);  // n < 2^32, bytes <= 8: no overflow
    advance(bytes);
  }

  void finish() {
    if (at_ != f_.bytes.size())
      mesh::fail(f_, std::to_string(f_.bytes.size() - at_) + " bytes after the last entry (byte " + std::to_string(at_) + ")");
  }

 private:
  void advance(uint64_t n) {
    if (n > f_.bytes.size() - at_) fail("the file ends inside this entry");
    at_ += n;
  }
  uint64_t raw(size_t n) {
    if (n > f_.bytes.size() - at_) fail("the file ends inside this entry");
    uint64_t v = 0;
    for (size_t i = 0; i < n; ++i)
      v |= uint64_t(static_cast<unsigned char>(f_.bytes[at_ + i])) << (8 * (big_endian_ ? n - 1 - i : i));
    at_ += n;
    return v;
  }

  const MeshFile& f_;
  size_t at_;
  bool big_endian_;
  Place place_;
};

template <class Values>
class DataReader {
 public:
  DataReader(const MeshFile& f, const PlyHeader& h) : h_(h), in_(f, h) {
    m_.file = f.path;
    // Both counts were held against the file's size by the header check.
    m_.vertices.reserve(h.elements[h.vertex].count);
    m_.triangles.reserve(h.elements[h.face].count);
  }

  MeshSpec read() {
    for (size_t e = 0; e < h_.elements.size(); ++e) {
      const PlyElement& el = h_.elements[e];
      // Entries of no properties take no bytes: nothing to walk, whatever their count.
      if (el.properties.empty()) continue;
      for (uint64_t i = 0; i < el.count; ++i) {
        in_.at(el, i);
        if (e == h_.vertex) vertex(el);
        else if (e == h_.face) face(el);
        else
          for (const PlyProperty& p : el.properties) in_.skip(p);
      }
    }
    in_.finish();
    return std::move(m_);
  }

 private:
  void vertex(const PlyElement& el) {
    Vec3 v;
    for (size_t p = 0; p < el.properties.size(); ++p) {
      const size_t k = p == h_.axis[0] ? 0 : p == h_.axis[1] ? 1 : p == h_.axis[2] ? 2 : kNone;
      if (k == kNone) in_.skip(el.properties[p]);
      else v[Eigen::Index(k)] = in_.real(el.properties[p].type);
    }
    if (!v.allFinite()) in_.fail("a vertex that is not finite");
    m_.vertices.push_back(v);
  }

  void face(const PlyElement& el) {
    for (size_t p = 0; p < el.properties.size(); ++p) {
      const PlyProperty& prop = el.properties[p];
      if (p != h_.face_list) {
        in_.skip(prop);
        continue;
      }
      const int64_t n = in_.integer(prop.count_type);
      if (n < 3) in_.fail("a face of " + std::to_string(n) + " vertices (3 or more)");
      // A fan from the first corner, streamed: no polygon is held in memory.
      const int first = index(prop.type);
      int previous = index(prop.type);
      for (int64_t k = 2; k < n; ++k) {
        const int next = index(prop.type);
        m_.triangles.emplace_back(first, previous, next);
        previous = next;
      }
    }
  }

  int index(PlyType t) {
    const int64_t v = in_.integer(t);
    const uint64_t vertices = h_.elements[h_.vertex].count;
    if (v < 0 || uint64_t(v) >= vertices)
      in_.fail("a face names vertex " + std::to_string(v) + " of " + std::to_string(vertices));
    return int(v);
  }

  const PlyHeader& h_;
  Values in_;
  MeshSpec m_;
};

}  // namespace

MeshSpec read_ply(const MeshFile& f) {
  const PlyHeader h = read_ply_header(f);
  if (h.encoding == PlyEncoding::Ascii) return DataReader<AsciiValues>(f, h).read();
  return DataReader<BinaryValues>(f, h).read();
}

}  // namespace kestrel::sim::mesh
