// PCD scans, read by Kestrel itself after the PCD file format of PCL's
// documentation (version 0.7): a text header of one key a line (VERSION,
// FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA), then
// the points as `DATA` says:
//   ascii              one point a line, its values separated by blanks;
//   binary             the records one after another (array of structures);
//   binary_compressed  two uint32, the compressed and the unpacked size, then
//                      LZF data that unpacks to the fields one after another,
//                      each for every point (structure of arrays).
// PCL's reader is not used: it is not instrumented under the fuzzer, and
// heap corruption was once seen behind it (docs/fuzzing.md). The data must
// hold what the header declares (ASCII exactly that; binary data may be
// followed by padding, as PCL writes it); every rejection names the file
// and the header line, data line or byte.
#include <algorithm>
#include <charconv>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "kestrel/declared_size.hpp"
#include "lzf.hpp"
#include "point_records.hpp"
#include "scan_file.hpp"

namespace kestrel::scanio {

namespace {

using Count = unsigned __int128;  // products of 64-bit counts and sizes cannot overflow it

struct Line {
  int number = 0;
  std::vector<std::string_view> tokens;
};

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> t;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) t.push_back(line.substr(start, i - start));
  }
  return t;
}

// Reads `text` line by line from `at`, counting lines from `number`.
struct LineReader {
  std::string_view text;
  size_t at = 0;
  int number = 0;
  bool next(std::string_view* line) {
    if (at >= text.size()) return false;
    const size_t end = text.find('\n', at);
    const size_t stop = end == std::string_view::npos ? text.size() : end;
    *line = text.substr(at, stop - at);
    at = end == std::string_view::npos ? text.size() : end + 1;
    ++number;
    return true;
  }
};

struct Header {
  // Each key's line, by key; number 0 where the key is absent.
  Line version, fields, size, type, count, width, height, viewpoint, points, data;
  size_t data_at = 0;  ///< byte offset of the data
  int data_line = 0;   ///< the DATA line's number
};

class Reader {
 public:
  Reader(std::string path, std::string bytes) : path_(std::move(path)), bytes_(std::move(bytes)) {}

  PointRecords read() {
    const Header h = header();
    PointRecords r = layout(h);
    const std::string_view kind = h.data.tokens[1];
    if (kind == "ascii") ascii(h, &r);
    else if (kind == "binary") binary(h, &r);
    else if (kind == "binary_compressed") compressed(h, &r);
    else fail(h.data, "DATA is '" + std::string(kind) + "' (ascii, binary or binary_compressed)");
    return r;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("scan file '" + path_ + "': " + what);
  }
  [[noreturn]] void fail(const Line& l, const std::string& what) const {
    fail("header line " + std::to_string(l.number) + ": " + what);
  }

  Header header() const {
    Header h;
    LineReader in{bytes_};
    std::string_view text;
    while (in.next(&text)) {
      Line l{in.number, split(text)};
      if (l.tokens.empty() || l.tokens[0][0] == '#') continue;
      const std::string_view key = l.tokens[0];
      Line* slot = key == "VERSION"                      ? &h.version
                   : key == "FIELDS" || key == "COLUMNS" ? &h.fields
                   : key == "SIZE"                       ? &h.size
                   : key == "TYPE"                       ? &h.type
                   : key == "COUNT"                      ? &h.count
                   : key == "WIDTH"                      ? &h.width
                   : key == "HEIGHT"                     ? &h.height
                   : key == "VIEWPOINT"                  ? &h.viewpoint
                   : key == "POINTS"                     ? &h.points
                   : key == "DATA"                       ? &h.data
                                                         : nullptr;
      if (!slot) fail(l, "unknown key '" + std::string(key) + "'");
      if (slot->number != 0)
        fail(l, "a second " + std::string(key) + " line (the first is line " + std::to_string(slot->number) + ")");
      if (l.tokens.size() < 2) fail(l, std::string(key) + " without a value");
      *slot = std::move(l);
      if (slot == &h.data) {
        h.data_at = in.at;
        h.data_line = in.number;
        return h;
      }
    }
    fail("header has no 'DATA' line");
  }

  // A count in decimal digits, below 2^32 as PCL's header fields are.
  uint64_t count_of(const Line& l, std::string_view token, const std::string& what) const {
    uint64_t v = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || end != token.data() + token.size() || v > UINT32_MAX)
      fail(l, what + " '" + std::string(token) + "' is not a count (0 to " + std::to_string(UINT32_MAX) + ")");
    return v;
  }

  // One value per field on `l`, or a missing line: that many `fallback`.
  std::vector<std::string_view> per_field(const Line& l, const char* key, size_t fields, const char* fallback) const {
    if (l.number == 0) {
      if (!fallback) fail(std::string("header has no ") + key + " line");
      return std::vector<std::string_view>(fields, fallback);
    }
    if (l.tokens.size() - 1 != fields)
      fail(l, key + std::string(" has ") + std::to_string(l.tokens.size() - 1) + " values for " +
                  std::to_string(fields) + " FIELDS");
    return std::vector<std::string_view>(l.tokens.begin() + 1, l.tokens.end());
  }

  PointRecords layout(const Header& h) const {
    if (h.fields.number == 0) fail("header has no FIELDS line");
    const size_t nf = h.fields.tokens.size() - 1;
    const std::vector<std::string_view> sizes = per_field(h.size, "SIZE", nf, nullptr);
    const std::vector<std::string_view> types = per_field(h.type, "TYPE", nf, nullptr);
    const std::vector<std::string_view> counts = per_field(h.count, "COUNT", nf, "1");
    PointRecords r;
    Count step = 0;
    for (size_t i = 0; i < nf; ++i) {
      RecordField f;
      f.name = std::string(h.fields.tokens[i + 1]);
      const std::string_view s = sizes[i], t = types[i];
      f.size = s == "1" ? 1 : s == "2" ? 2 : s == "4" ? 4 : s == "8" ? 8 : 0;
      if (f.size == 0) fail(h.size, "field '" + f.name + "' has SIZE " + std::string(s) + " (1, 2, 4 or 8)");
      f.kind = t == "I" ? ScalarKind::Int : t == "U" ? ScalarKind::Uint : ScalarKind::Float;
      if (!(t == "I" || t == "U" || (t == "F" && (f.size == 4 || f.size == 8))))
        fail(h.type, "field '" + f.name + "' has TYPE " + std::string(t) + " of SIZE " + std::string(s) +
                         " (I or U of 1, 2, 4, 8 bytes, F of 4 or 8)");
      f.count = count_of(h.count, counts[i], "field '" + f.name + "': COUNT");
      if (f.count == 0) fail(h.count, "field '" + f.name + "' has COUNT 0");
      f.offset = static_cast<uint64_t>(step);
      step += Count(f.size) * f.count;
      r.fields.push_back(std::move(f));
    }
    // Below 2^32 fields of 2^32 values of 8 bytes: 64 bits hold it.
    r.point_step = static_cast<uint64_t>(step);
    // WIDTH x HEIGHT (an organised cloud's rows) and POINTS must agree; old
    // files may have only one of them.
    const uint64_t height = h.height.number ? count_of(h.height, h.height.tokens[1], "HEIGHT") : 1;
    if (h.width.number) {
      const uint64_t width = count_of(h.width, h.width.tokens[1], "WIDTH");
      r.points = width * height;
      if (h.points.number && count_of(h.points, h.points.tokens[1], "POINTS") != r.points)
        fail(h.points, "POINTS " + std::string(h.points.tokens[1]) + " but WIDTH x HEIGHT is " +
                           std::to_string(width) + " x " + std::to_string(height) + " = " + std::to_string(r.points));
    } else if (h.points.number) {
      r.points = count_of(h.points, h.points.tokens[1], "POINTS");
    } else {
      fail("header has neither WIDTH nor POINTS");
    }
    if (r.points == 0) fail("no points");
    return r;
  }

  size_t left(const Header& h) const { return bytes_.size() - h.data_at; }
  std::string at_byte(size_t b) const { return "byte " + std::to_string(b); }

  // The bytes `records` need, which the file must hold before they are allocated.
  void allocate(PointRecords* r, const Header& h, Count at_least) const {
    if (at_least > left(h))
      fail("the header declares " + std::to_string(r->points) + " points of " + std::to_string(r->point_step) +
           " bytes, at least " + std::to_string(static_cast<uint64_t>(std::min<Count>(at_least, UINT64_MAX))) +
           " bytes of " + std::string(h.data.tokens[1]) + " data, but only " + std::to_string(left(h)) +
           " bytes follow it at " + at_byte(h.data_at) + " (truncated point data)");
    r->data.assign(static_cast<size_t>(Count(r->points) * r->point_step), 0);
  }

  // Bytes after the data are allowed: PCL's own writer pads its binary
  // files with zeros (to a multiple of the page size, as it maps them).
  void binary(const Header& h, PointRecords* r) const {
    allocate(r, h, Count(r->points) * r->point_step);
    std::memcpy(r->data.data(), bytes_.data() + h.data_at, r->data.size());
  }

  void compressed(const Header& h, PointRecords* r) const {
    uint32_t sizes[2];  // compressed, unpacked
    if (left(h) < sizeof sizes) fail("binary_compressed data at " + at_byte(h.data_at) + " lacks its two sizes");
    std::memcpy(sizes, bytes_.data() + h.data_at, sizeof sizes);
    const size_t packed_at = h.data_at + sizeof sizes, packed = sizes[0];
    const Count need = Count(r->points) * r->point_step;
    if (sizes[1] != need)
      fail("binary_compressed data at " + at_byte(h.data_at) + " unpacks to " + std::to_string(sizes[1]) +
           " bytes, but the header's " + std::to_string(r->points) + " points of " + std::to_string(r->point_step) +
           " bytes take " + std::to_string(static_cast<uint64_t>(std::min<Count>(need, UINT64_MAX))));
    if (packed > left(h) - sizeof sizes)
      fail("binary_compressed data at " + at_byte(h.data_at) + " declares " + std::to_string(packed) +
           " compressed bytes, but only " + std::to_string(left(h) - sizeof sizes) + " follow its sizes");
    if (sizes[1] > Count(packed) * kMaxLzfRatio)
      fail("binary_compressed data at " + at_byte(h.data_at) + " cannot unpack " + std::to_string(packed) +
           " bytes to " + std::to_string(sizes[1]));
    std::vector<uint8_t> soa(sizes[1]);
    const std::string err =
        lzf_decompress(reinterpret_cast<const uint8_t*>(bytes_.data()) + packed_at, packed, soa.data(), soa.size());
    if (!err.empty()) fail("corrupt LZF data (binary_compressed, from " + at_byte(packed_at) + "): " + err);
    r->data.resize(soa.size());
    // Field by field, each for every point: its block starts at points x its offset.
    for (const RecordField& f : r->fields) {
      const size_t bytes = f.size * f.count;
      const uint8_t* from = soa.data() + r->points * f.offset;
      for (size_t i = 0; i < r->points; ++i) std::memcpy(r->data.data() + i * r->point_step + f.offset, from + i * bytes, bytes);
    }
  }

  template <class T>
  bool parse_as(std::string_view t, uint8_t* to) const {
    if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);  // from_chars reads no plus sign
    T v{};
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size()) return false;
    std::memcpy(to, &v, sizeof v);
    return true;
  }

  bool parse(std::string_view t, const RecordField& f, uint8_t* to) const {
    switch (f.kind) {
      case ScalarKind::Float: return f.size == 4 ? parse_as<float>(t, to) : parse_as<double>(t, to);
      case ScalarKind::Int:
        switch (f.size) {
          case 1: return parse_as<int8_t>(t, to);
          case 2: return parse_as<int16_t>(t, to);
          case 4: return parse_as<int32_t>(t, to);
          default: return parse_as<int64_t>(t, to);
        }
      case ScalarKind::Uint: break;
    }
    switch (f.size) {
      case 1: return parse_as<uint8_t>(t, to);
      case 2: return parse_as<uint16_t>(t, to);
      case 4: return parse_as<uint32_t>(t, to);
      default: return parse_as<uint64_t>(t, to);
    }
  }

  void ascii(const Header& h, PointRecords* r) const {
    Count values = 0;
    for (const RecordField& f : r->fields) values += f.count;
    allocate(r, h, Count(r->points) * values);  // each value takes a character at least
    LineReader in{bytes_, h.data_at, h.data_line};
    std::string_view text;
    uint64_t point = 0;
    auto at_line = [&] { return "line " + std::to_string(in.number) + ": "; };
    while (in.next(&text)) {
      const std::vector<std::string_view> t = split(text);
      if (t.empty()) continue;
      if (point == r->points)
        fail(at_line() + "more points than the " + std::to_string(r->points) + " the header declares");
      if (t.size() != values)
        fail(at_line() + std::to_string(t.size()) + " values, but a point of the header's FIELDS has " +
             std::to_string(static_cast<uint64_t>(values)));
      uint8_t* record = r->data.data() + point * r->point_step;
      size_t k = 0;
      for (const RecordField& f : r->fields)
        for (uint64_t c = 0; c < f.count; ++c, ++k)
          if (!parse(t[k], f, record + f.offset + c * f.size))
            fail(at_line() + "value " + std::to_string(k + 1) + " '" + std::string(t[k]) + "' of field '" + f.name +
                 "' is not " + (f.kind == ScalarKind::Float ? "a number" : "an integer") + " of its " +
                 std::to_string(f.size) + "-byte " +
                 (f.kind == ScalarKind::Float ? "float" : f.kind == ScalarKind::Int ? "signed" : "unsigned") + " type");
      ++point;
    }
    if (point < r->points)
      fail("truncated point data: " + std::to_string(point) + " of the header's " + std::to_string(r->points) +
           " points (ascii data to line " + std::to_string(in.number) + ")");
  }

  std::string path_, bytes_;
};

}  // namespace

CloudFile read_pcd_cloud(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("scan file '" + path + "' cannot be opened");
  // The header's claims against the file's size first, with their numbers
  // (kestrel/declared_size.hpp); the reader below bounds what it allocates itself too.
  check_pcd_size(path, "scan file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  std::string bytes(size > 0 ? static_cast<size_t>(size) : 0, '\0');
  if (size < 0 || !in.read(bytes.data(), size)) throw std::runtime_error("scan file '" + path + "': read error");
  return to_cloud_file(Reader(path, std::move(bytes)).read(), path);
}

}  // namespace kestrel::scanio
