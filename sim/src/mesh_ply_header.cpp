// The PLY header: its lines read and checked, and the mesh's elements found.
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "mesh_ply.hpp"
#include "mesh_text.hpp"

namespace kestrel::sim::mesh {
namespace {

// The format's type names, the old ones and the sized aliases.
constexpr std::pair<std::string_view, PlyType> kTypes[] = {
    {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
    {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
    {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
    {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
    {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
    {"float64", PlyType::Float64}};

std::optional<PlyType> type_named(std::string_view name) {
  for (const auto& [n, t] : kTypes)
    if (n == name) return t;
  return std::nullopt;
}

std::vector<std::string_view> words_of(std::string_view line) {
  Words w(line);
  std::vector<std::string_view> out;
  for (std::string_view s = w.next(); !s.empty(); s = w.next()) out.push_back(s);
  return out;
}

class HeaderReader {
 public:
  explicit HeaderReader(const MeshFile& f) : f_(f) {}

  PlyHeader read() {
    bool format = false;
    for (;;) {
      if (at_ >= f_.bytes.size()) fail(f_, "the PLY header has no 'end_header' line");
      const std::vector<std::string_view> w = next_line();
      if (line_ == 1) {
        if (w.size() != 1 || w[0] != "ply") fail_at(f_, 1, "not a PLY file (its first line is not 'ply')");
        continue;
      }
      if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "end_header") {
        if (w.size() != 1) bad("'end_header' with more on its line");
        break;
      }
      if (w[0] == "format") {
        if (format) bad("a second 'format' line");
        read_format(w);
        format = true;
      } else if (w[0] == "element") {
        if (!format) bad("an element before the 'format' line");
        read_element(w);
      } else if (w[0] == "property") {
        read_property(w);
      } else {
        bad("unknown header line " + quoted(w[0]) + " (ply, format, element, property, comment, obj_info, end_header)");
      }
    }
    if (!format) fail_at(f_, line_, "the PLY header has no 'format' line");
    h_.data_at = at_;
    h_.data_line = line_ + 1;
    check_size();
    find_mesh();
    return std::move(h_);
  }

 private:
  [[noreturn]] void bad(const std::string& what) const { fail_at(f_, line_, what); }

  std::vector<std::string_view> next_line() {
    const size_t end = f_.bytes.find('\n', at_);
    const std::string_view text = f_.bytes.substr(at_, end == std::string_view::npos ? end : end - at_);
    at_ = end == std::string_view::npos ? f_.bytes.size() : end + 1;
    ++line_;
    return words_of(text);
  }

  void read_format(const std::vector<std::string_view>& w) {
    const std::optional<double> version = w.size() == 3 ? parse_real(w[2]) : std::nullopt;
    if (!version || *version != 1.0) bad("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
    if (w[1] == "ascii") h_.encoding = PlyEncoding::Ascii;
    else if (w[1] == "binary_little_endian") h_.encoding = PlyEncoding::LittleEndian;
    else if (w[1] == "binary_big_endian") h_.encoding = PlyEncoding::BigEndian;
    else bad("unknown format " + quoted(w[1]) + " (ascii, binary_little_endian or binary_big_endian)");
  }

  void read_element(const std::vector<std::string_view>& w) {
    const std::optional<int64_t> n = w.size() == 3 ? parse_integer(w[2]) : std::nullopt;
    if (!n || *n < 0) bad("expected 'element <name> <count>' with a count of 0 or more");
    h_.elements.push_back({std::string(w[1]), uint64_t(*n), {}, line_});
  }

  void read_property(const std::vector<std::string_view>& w) {
    if (h_.elements.empty()) bad("a property before any element");
    PlyProperty p;
    const bool list = w.size() >= 2 && w[1] == "list";
    if (list ? w.size() != 5 : w.size() != 3)
      bad("expected 'property <type> <name>' or 'property list <count type> <item type> <name>'");
    const std::optional<PlyType> type = type_named(list ? w[3] : w[1]);
    if (!type) bad("unknown property type " + quoted(list ? w[3] : w[1]));
    p.name = std::string(w.back());
    p.type = *type;
    p.list = list;
    if (list) {
      const std::optional<PlyType> count = type_named(w[2]);
      if (!count || !ply_integral(*count)) bad("a list's count type must be an integer type, not " + quoted(w[2]));
      p.count_type = *count;
    }
    h_.elements.back().properties.push_back(std::move(p));
  }

  // The one vertex element with x, y, z and the one face element with its
  // vertex list; anything else is skipped when the data is read.
  void find_mesh() {
    for (size_t e = 0; e < h_.elements.size(); ++e) {
      const PlyElement& el = h_.elements[e];
      if (el.name != "vertex" && el.name != "face") continue;
      size_t& slot = el.name == "vertex" ? h_.vertex : h_.face;
      if (slot != kNone) fail_at(f_, el.line, "a second '" + el.name + "' element");
      slot = e;
      for (size_t p = 0; p < el.properties.size(); ++p) {
        const PlyProperty& prop = el.properties[p];
        if (el.name == "vertex") find_axis(el, p);
        else if ((prop.name == "vertex_indices" || prop.name == "vertex_index") && h_.face_list == kNone) h_.face_list = p;
      }
    }
    if (h_.vertex == kNone) fail(f_, "the PLY header has no 'vertex' element");
    for (int k = 0; k < 3; ++k)
      if (h_.axis[k] == kNone)
        fail_at(f_, h_.elements[h_.vertex].line, std::string("the 'vertex' element has no '") + "xyz"[k] + "' property");
    if (h_.face == kNone) fail(f_, "the PLY header has no 'face' element (a point cloud, not a mesh)");
    const PlyElement& face = h_.elements[h_.face];
    if (h_.face_list == kNone) fail_at(f_, face.line, "the 'face' element has no 'vertex_indices' list");
    const PlyProperty& list = face.properties[h_.face_list];
    if (!list.list || !ply_integral(list.type))
      fail_at(f_, face.line, "the face's '" + list.name + "' must be a list of integers");
    if (h_.elements[h_.vertex].count > kMaxVertices)
      fail_at(f_, h_.elements[h_.vertex].line, "more vertices than a mesh can index (" + std::to_string(kMaxVertices) + ")");
  }

  void find_axis(const PlyElement& el, size_t p) {
    const PlyProperty& prop = el.properties[p];
    for (int k = 0; k < 3; ++k) {
      if (prop.name != std::string(1, "xyz"[k])) continue;
      if (h_.axis[k] != kNone) fail_at(f_, el.line, "the 'vertex' element has two '" + prop.name + "' properties");
      if (prop.list) fail_at(f_, el.line, "the vertex's '" + prop.name + "' is a list, not a number");
      h_.axis[k] = p;
    }
  }

  // An entry takes at least a byte a value in ASCII (a digit; its blank
  // after it is not counted) and its scalars' and list lengths' bytes in
  // binary: what the file cannot hold is refused here, before anything is
  // allocated by the count (10^9 vertices would be 24 GB).
  void check_size() const {
    using Count = unsigned __int128;  // counts up to 2^63 times bytes up to 8 a property: no overflow
    const uint64_t left = f_.bytes.size() - h_.data_at;
    Count need = 0;
    for (const PlyElement& e : h_.elements) {
      uint64_t per_entry = 0;
      for (const PlyProperty& p : e.properties)
        per_entry += h_.encoding == PlyEncoding::Ascii ? 1 : ply_bytes(p.list ? p.count_type : p.type);
      need += Count(e.count) * per_entry;
      if (need > left)
        fail_at(f_, e.line, "the header declares " + std::to_string(e.count) + " '" + e.name + "' entries of at least " +
                                std::to_string(per_entry) + (h_.encoding == PlyEncoding::Ascii ? " values (a byte each)" : " bytes") +
                                ", but only " + std::to_string(left) + " bytes follow it");
    }
  }

  const MeshFile& f_;
  PlyHeader h_;
  size_t at_ = 0;
  size_t line_ = 0;
};

}  // namespace

size_t ply_bytes(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

bool ply_integral(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

bool ply_signed(PlyType t) { return t == PlyType::Int8 || t == PlyType::Int16 || t == PlyType::Int32; }

PlyHeader read_ply_header(const MeshFile& f) { return HeaderReader(f).read(); }

}  // namespace kestrel::sim::mesh
