// What a PCD or PLY scan's header declares, held against the file's size
// before PCL reads it. PCL sizes its buffers from the header alone: a PCD
// header claiming 10^9 points is a 12 GB allocation inside PCL's
// readHeader() already, a PLY "element vertex 1000000000" the same in
// loadPLYFile(). A header whose entries cannot fit in the bytes after it is
// refused here, with the numbers. (Meshes no longer come here: the
// simulator reads them itself, sim/src/mesh_*.cpp.)
#include "kestrel/declared_size.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace kestrel {
namespace {

using Count = unsigned __int128;  // products of 64-bit counts and sizes cannot overflow it
constexpr uint64_t kNegative = UINT64_MAX;  // "-5" as PCL's unsigned stream reads see it: huge

// Beyond this a "header" is no header (PCL would read the whole file as one).
constexpr size_t kMaxHeaderBytes = 1 << 20;
// The most LZF (binary_compressed PCD) can expand: a 3-byte back reference
// stands for at most 264 bytes.
constexpr uint64_t kMaxLzfRatio = 88;

// Messages read "<kind> '<path>': ...", the kind as the caller's own say it.
struct File {
  std::string kind, path;
};
[[noreturn]] void refuse(const File& f, const std::string& what) {
  throw std::runtime_error(f.kind + " '" + f.path + "': " + what);
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> t;
  for (std::string s; in >> s;) t.push_back(s);
  return t;
}

// A count as PCL's stream extraction reads it: leading digits; a minus sign
// wraps to a huge unsigned value. Nothing readable: nullopt (PCL refuses it).
std::optional<uint64_t> count_of(const std::string& s) {
  size_t i = s[0] == '+' || s[0] == '-' ? 1 : 0;
  if (i >= s.size() || !std::isdigit(static_cast<unsigned char>(s[i]))) return std::nullopt;
  if (s[0] == '-') return kNegative;
  uint64_t v = 0;
  for (; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); ++i) {
    if (v > (UINT64_MAX - 9) / 10) return kNegative;  // beyond 64 bits: as huge as a negative one
    v = v * 10 + static_cast<uint64_t>(s[i] - '0');
  }
  return v;
}

std::string text(Count v) {
  std::string s;
  do {
    s.insert(s.begin(), char('0' + int(v % 10)));
    v /= 10;
  } while (v > 0);
  return s;
}

struct Header {
  std::vector<std::vector<std::string>> lines;  ///< tokens of each line up to and with the last one
  uint64_t data_at = 0;                         ///< byte offset of the data after it
};

// Lines up to the one whose first token is `last` (the data follows it).
Header read_header(const File& path, std::ifstream& in, const std::string& last, bool prefix_keys) {
  Header h;
  uint64_t at = 0;  // counted, not tellg(): that is -1 once a last line without its newline is read
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    at += line.size() + 1;
    ++number;
    if (at > kMaxHeaderBytes)
      refuse(path, "no '" + last + "' line in the first " + std::to_string(kMaxHeaderBytes) + " bytes (not a header)");
    // A header is text. PCL's PLY parser splits its lines on spaces and
    // asserts (aborts the process) on a keyword wrapped in form feeds that
    // tokens() reads as blanks (found by fuzzing: tests/fuzz/known_crashes).
    for (size_t k = 0; k < line.size(); ++k) {
      const unsigned char c = static_cast<unsigned char>(line[k]);
      const bool ends_crlf = c == '\r' && k + 1 == line.size();
      if ((c < 0x20 && c != '\t' && !ends_crlf) || c == 0x7f) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", c);
        refuse(path, "header line " + std::to_string(number) + " holds the control character " + hex +
                         " (a header is text)");
      }
    }
    std::vector<std::string> t = tokens(line);
    if (t.empty() || (prefix_keys && t[0][0] == '#')) continue;
    if (prefix_keys) {
      // PCL takes a header line by its first letters ("DATA.7" is DATA, "WIDTHS" WIDTH), so do we.
      for (const char* k : {"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"})
        if (t[0].rfind(k, 0) == 0) t[0] = k;
    }
    h.lines.push_back(t);
    if (t[0] == last) {
      h.data_at = at;
      return h;
    }
  }
  refuse(path, "header has no '" + last + "' line");
}

void check_pcd(const File& path, std::ifstream& in, uint64_t file_bytes) {
  const Header h = read_header(path, in, "DATA", true);
  std::map<std::string, std::vector<std::string>> key;
  for (const auto& t : h.lines) key[t[0]] = std::vector<std::string>(t.begin() + 1, t.end());
  const std::vector<std::string>& fields = key.count("FIELDS") ? key["FIELDS"] : key["COLUMNS"];
  const std::vector<std::string>& sizes = key["SIZE"];
  const std::vector<std::string>& counts = key["COUNT"];
  if (fields.empty()) refuse(path, "PCD header has no FIELDS");
  if (sizes.size() != fields.size())
    refuse(path, "PCD header has " + std::to_string(sizes.size()) + " SIZE values for " +
                     std::to_string(fields.size()) + " FIELDS");
  if (!counts.empty() && counts.size() != fields.size())
    refuse(path, "PCD header has " + std::to_string(counts.size()) + " COUNT values for " +
                     std::to_string(fields.size()) + " FIELDS");
  // PCL reads the data by a field's TYPE and crashes on one it does not know
  // (found by fuzzing: TYPE G).
  const std::vector<std::string>& types = key["TYPE"];
  if (types.size() != fields.size())
    refuse(path, "PCD header has " + std::to_string(types.size()) + " TYPE values for " + std::to_string(fields.size()) +
                     " FIELDS");
  Count point_bytes = 0, values = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    const std::optional<uint64_t> size = count_of(sizes[i]);
    if (!size || (*size != 1 && *size != 2 && *size != 4 && *size != 8))
      refuse(path, "PCD field '" + fields[i] + "' has SIZE " + sizes[i] + " (1, 2, 4 or 8)");
    if (!(types[i] == "I" || types[i] == "U" || (types[i] == "F" && (*size == 4 || *size == 8))))
      refuse(path, "PCD field '" + fields[i] + "' has TYPE " + types[i] + " of SIZE " + sizes[i] +
                       " (I or U of 1, 2, 4, 8 bytes, F of 4 or 8)");
    const std::optional<uint64_t> count = counts.empty() ? 1 : count_of(counts[i]);
    if (!count || *count == kNegative) refuse(path, "PCD field '" + fields[i] + "' has COUNT " + counts[i]);
    point_bytes += Count(*size) * *count;
    values += *count;
  }
  auto number = [&](const char* k, uint64_t def) {
    if (!key.count(k) || key[k].empty()) return def;
    const std::optional<uint64_t> v = count_of(key[k][0]);
    if (!v) refuse(path, std::string("PCD header's ") + k + " '" + key[k][0] + "' is not a number");
    return *v;
  };
  const uint64_t width = number("WIDTH", 0), height = number("HEIGHT", 1), declared = number("POINTS", 0);
  // The larger of the two claims: PCL allocates by one and checks the other.
  const Count points = std::max(Count(width) * height, Count(declared));
  const uint64_t left = file_bytes - std::min(file_bytes, h.data_at);
  const std::string data = key["DATA"].empty() ? "" : key["DATA"][0];
  const std::string claim = "PCD header declares " + text(points) + " points";
  if (data == "ascii") {
    // Each value is at least one character.
    if (points * values > left)
      refuse(path, claim + " of " + text(values) + " values, but only " + std::to_string(left) + " bytes follow it");
  } else if (data == "binary") {
    if (points * point_bytes > left)
      refuse(path, claim + " of " + text(point_bytes) + " bytes (" + text(points * point_bytes) +
                       " bytes), but only " + std::to_string(left) + " bytes follow it");
  } else if (data == "binary_compressed") {
    uint32_t sizes_of_data[2] = {0, 0};  // compressed, uncompressed
    in.clear();
    in.seekg(static_cast<std::streamoff>(h.data_at));
    if (left < 8 || !in.read(reinterpret_cast<char*>(sizes_of_data), 8))
      refuse(path, "binary_compressed PCD data is missing its sizes");
    if (sizes_of_data[0] > left - 8)
      refuse(path, "binary_compressed PCD data claims " + std::to_string(sizes_of_data[0]) +
                       " compressed bytes, but only " + std::to_string(left - 8) + " follow");
    if (Count(sizes_of_data[1]) != points * point_bytes)
      refuse(path, claim + " of " + text(point_bytes) + " bytes, but its compressed data unpacks to " +
                       std::to_string(sizes_of_data[1]) + " bytes");
    if (Count(sizes_of_data[1]) > Count(sizes_of_data[0]) * kMaxLzfRatio)
      refuse(path, "binary_compressed PCD data cannot unpack " + std::to_string(sizes_of_data[0]) + " bytes to " +
                       std::to_string(sizes_of_data[1]));
  } else {
    // PCL allocates from the header before it looks at DATA (found by fuzzing:
    // 'DATA bin]ry' with a COUNT of 10^18 took 2 GB), so an unknown one is refused here.
    refuse(path, "PCD header's DATA is '" + data + "' (ascii, binary or binary_compressed)");
  }
}

// Bytes of a PLY scalar type; 0 for an unknown one (PCL refuses it).
uint64_t ply_type_bytes(const std::string& t) {
  static const std::map<std::string, uint64_t> bytes = {
      {"char", 1},    {"uchar", 1},  {"int8", 1},    {"uint8", 1},   {"short", 2},   {"ushort", 2},
      {"int16", 2},   {"uint16", 2}, {"int", 4},     {"uint", 4},    {"int32", 4},   {"uint32", 4},
      {"float", 4},   {"float32", 4}, {"double", 8}, {"float64", 8}};
  auto it = bytes.find(t);
  return it == bytes.end() ? 0 : it->second;
}

void check_ply(const File& path, std::ifstream& in, uint64_t file_bytes) {
  const Header h = read_header(path, in, "end_header", false);
  bool binary = false;
  struct Element {
    std::string name;
    uint64_t count = 0;
    Count min_bytes = 0, values = 0;  ///< per entry: at least these bytes (binary), these values (ascii)
  };
  std::vector<Element> elements;
  // The header's grammar is checked too. It was added for VTK's PLY reader
  // (a null dereference on a line it did not know, found by fuzzing
  // meshes); PCL's parser has been fuzzed only behind it, so it stays.
  bool format = false;
  for (size_t i = 0; i < h.lines.size(); ++i) {
    const std::vector<std::string>& t = h.lines[i];
    const std::string line = "PLY header line '" + t[0] + (t.size() > 1 ? " " + t[1] : "") + "'";
    if (i == 0) {
      if (t[0] != "ply" || t.size() != 1) refuse(path, "not a PLY file (no 'ply' first line)");
    } else if (t[0] == "format") {
      if (format || t.size() != 3 || (t[1] != "ascii" && t[1] != "binary_little_endian" && t[1] != "binary_big_endian"))
        refuse(path, line + ": expected one 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      format = true;
      binary = t[1] != "ascii";
    } else if (t[0] == "element") {
      const std::optional<uint64_t> n = t.size() == 3 ? count_of(t[2]) : std::nullopt;
      if (!n) refuse(path, line + ": expected 'element <name> <count>'");
      elements.push_back({t[1], *n, 0, 0});
    } else if (t[0] == "property") {
      const bool list = t.size() == 5 && t[1] == "list";
      const bool typed = list ? ply_type_bytes(t[2]) > 0 && ply_type_bytes(t[3]) > 0 : t.size() == 3 && ply_type_bytes(t[1]) > 0;
      if (elements.empty() || !typed)
        refuse(path, line + ": expected 'property <type> <name>' or 'property list <type> <type> <name>' after an element");
      // A list costs at least its length's bytes (an empty list).
      elements.back().min_bytes += ply_type_bytes(list ? t[2] : t[1]);
      elements.back().values += 1;
    } else if (t[0] != "comment" && t[0] != "obj_info" && t[0] != "end_header") {
      refuse(path, line + ": unknown keyword");
    }
  }
  if (!format) refuse(path, "PLY header has no 'format' line");
  const uint64_t left = file_bytes - std::min(file_bytes, h.data_at);
  Count need = 0;
  for (const Element& e : elements) {
    // An entry takes at least a byte, even one without properties (or the
    // parser loops over a count nothing bounds).
    const Count per_entry = std::max<Count>(1, binary ? e.min_bytes : e.values);
    need += Count(e.count) * per_entry;
    if (need > left)
      refuse(path, "PLY header declares " + (e.count == kNegative ? std::string("a negative number of") : text(e.count)) +
                       " '" + e.name + "' entries of at least " + text(per_entry) + (binary ? " bytes" : " values") +
                       ", but only " + std::to_string(left) + " bytes follow it");
  }
}

std::ifstream open(const File& f, uint64_t* bytes) {
  std::ifstream in(f.path, std::ios::binary);
  std::error_code ec;
  *bytes = std::filesystem::file_size(f.path, ec);
  if (!in || ec) refuse(f, "cannot be opened");
  return in;
}

}  // namespace

void check_pcd_size(const std::string& path, const std::string& kind) {
  const File f{kind, path};
  uint64_t bytes = 0;
  std::ifstream in = open(f, &bytes);
  check_pcd(f, in, bytes);
}

void check_ply_size(const std::string& path, const std::string& kind) {
  const File f{kind, path};
  uint64_t bytes = 0;
  std::ifstream in = open(f, &bytes);
  check_ply(f, in, bytes);
}

}  // namespace kestrel
