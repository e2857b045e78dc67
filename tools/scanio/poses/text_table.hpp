#pragma once
// The shape every pose and times file shares: whitespace-separated numbers,
// one record per line, blank lines and '#' comments skipped.
#include <functional>
#include <string>
#include <vector>

namespace kestrel::odom {

/// One data line: its numbers and where it is ("<kind> '<path>' line N: ").
struct TableRow {
  std::vector<double> values;
  std::string where;
};

/// Calls `row` for every data line of `path` (described as `kind`, e.g. "TUM
/// file") holding exactly `columns` finite numbers (`layout` names them in the
/// message otherwise). Throws std::invalid_argument naming file and line.
void read_table(const std::string& path, const std::string& kind, size_t columns, const std::string& layout,
                const std::function<void(const TableRow&)>& row);

/// The numbers of one line of text, separated by spaces, tabs or commas.
/// Throws std::invalid_argument "<where>'<word>' is not a finite number".
std::vector<double> parse_numbers(const std::string& text, const std::string& where);

/// The number of values on the first data line (0 for a file without one).
/// Throws std::invalid_argument if the file cannot be opened.
size_t first_row_columns(const std::string& path, const std::string& kind, int* lineno);

}  // namespace kestrel::odom
