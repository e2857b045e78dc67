#include "text_table.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace kestrel::odom {

namespace {
std::ifstream open(const std::string& path, const std::string& kind) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(kind + " '" + path + "' cannot be opened");
  return in;
}

bool is_data(const std::string& line) {
  const size_t first = line.find_first_not_of(" \t\r");
  return first != std::string::npos && line[first] != '#';
}
}  // namespace

void read_table(const std::string& path, const std::string& kind, size_t columns, const std::string& layout,
                const std::function<void(const TableRow&)>& row) {
  std::ifstream in = open(path, kind);
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    if (!is_data(line)) continue;
    TableRow r;
    r.where = kind + " '" + path + "' line " + std::to_string(lineno) + ": ";
    std::istringstream is(line);
    r.values.resize(columns);
    for (double& x : r.values) is >> x;
    std::string extra;
    if (is.fail()) throw std::invalid_argument(r.where + "expected " + layout);
    if (is >> extra) throw std::invalid_argument(r.where + "more than " + std::to_string(columns) + " values");
    for (double x : r.values)
      if (!std::isfinite(x)) throw std::invalid_argument(r.where + "non-finite value");
    row(r);
  }
}

std::vector<double> parse_numbers(const std::string& text, const std::string& where) {
  std::string line = text;
  for (char& c : line)
    if (c == ',' || c == '\t' || c == '\r') c = ' ';
  std::istringstream is(line);
  std::vector<double> v;
  for (std::string w; is >> w;) {
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(w, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != w.size() || !std::isfinite(x)) throw std::invalid_argument(where + "'" + w + "' is not a finite number");
    v.push_back(x);
  }
  return v;
}

size_t first_row_columns(const std::string& path, const std::string& kind, int* lineno) {
  std::ifstream in = open(path, kind);
  std::string line;
  for (*lineno = 1; std::getline(in, line); ++*lineno) {
    if (!is_data(line)) continue;
    std::istringstream is(line);
    size_t n = 0;
    for (std::string tok; is >> tok;) ++n;
    return n;
  }
  return 0;
}

}  // namespace kestrel::odom
