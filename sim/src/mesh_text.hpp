#pragma once
// Words and numbers of the text mesh formats (ASCII PLY, OBJ, ASCII STL),
// with the line each word is on, for messages.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace kestrel::sim::mesh {

/// Splits text into words at blanks (space, tab, CR, VT, FF) and line ends,
/// counting lines. Any other byte, NUL included, belongs to a word, so that
/// garbage shows up as a word that is not a number.
class Words {
 public:
  /// `comment`: a word starting with it ends its line (OBJ's '#'); 0: none.
  explicit Words(std::string_view text, size_t first_line = 1, char comment = 0)
      : text_(text), line_(first_line), comment_(comment) {}

  /// The next word, across line ends; empty at the end of the text.
  std::string_view next();
  /// The next word on the current line; empty at its end, which it does not pass.
  std::string_view next_on_line();
  /// Passes the rest of the current line and its end.
  void skip_line();
  /// The line of the word last returned.
  size_t line() const { return line_; }

 private:
  std::string_view word();
  void pass_comment();  ///< to the comment's line end, not past it
  std::string_view text_;
  size_t at_ = 0;
  size_t line_;
  char comment_;
};

/// A whole word as a number (strtod's syntax without hex: "1", "-2.5e3",
/// "+4", "nan", "inf"); nullopt if any of it is not.
std::optional<double> parse_real(std::string_view word);
/// A whole word as a decimal integer ("12", "-3", "+4"); nullopt if it is
/// not one or lies outside int64.
std::optional<int64_t> parse_integer(std::string_view word);

/// A word for a message: quoted, at most 32 bytes, bytes that are no
/// printable text as '?' (a file's garbage must not garble the message).
std::string quoted(std::string_view word);

}  // namespace kestrel::sim::mesh
