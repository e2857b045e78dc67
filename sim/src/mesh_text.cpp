// Word splitting and number parsing for the text mesh formats. Numbers go
// through std::from_chars: locale-independent (strtod would read "1,5" in a
// German locale) and without the NUL-terminated strings that VTK's reader
// tripped over.
#include "mesh_text.hpp"

#include <charconv>

namespace kestrel::sim::mesh {
namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// from_chars takes no '+'; a single leading one is allowed, as strtod does.
std::string_view without_plus(std::string_view w) {
  return w.size() > 1 && w[0] == '+' && w[1] != '-' && w[1] != '+' ? w.substr(1) : w;
}

}  // namespace

std::string_view Words::word() {
  const size_t start = at_;
  while (at_ < text_.size() && !blank(text_[at_]) && text_[at_] != '\n') ++at_;
  return text_.substr(start, at_ - start);
}

void Words::pass_comment() {
  while (at_ < text_.size() && text_[at_] != '\n') ++at_;
}

std::string_view Words::next() {
  const size_t last_word_line = line_;
  for (;;) {
    while (at_ < text_.size() && (blank(text_[at_]) || text_[at_] == '\n')) {
      if (text_[at_] == '\n') ++line_;
      ++at_;
    }
    // At the end, line() stays that of the last word: the file's last line,
    // not the empty one after its final line end.
    if (at_ >= text_.size()) {
      line_ = last_word_line;
      return {};
    }
    if (comment_ == 0 || text_[at_] != comment_) return word();
    pass_comment();
  }
}

std::string_view Words::next_on_line() {
  while (at_ < text_.size() && blank(text_[at_])) ++at_;
  if (comment_ != 0 && at_ < text_.size() && text_[at_] == comment_) pass_comment();
  if (at_ >= text_.size() || text_[at_] == '\n') return {};
  return word();
}

void Words::skip_line() {
  while (at_ < text_.size() && text_[at_] != '\n') ++at_;
  if (at_ < text_.size()) {
    ++at_;
    ++line_;
  }
}

std::optional<double> parse_real(std::string_view word) {
  word = without_plus(word);
  double v = 0;
  const auto r = std::from_chars(word.data(), word.data() + word.size(), v, std::chars_format::general);
  if (word.empty() || r.ec != std::errc() || r.ptr != word.data() + word.size()) return std::nullopt;
  return v;
}

std::optional<int64_t> parse_integer(std::string_view word) {
  word = without_plus(word);
  int64_t v = 0;
  const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
  if (word.empty() || r.ec != std::errc() || r.ptr != word.data() + word.size()) return std::nullopt;
  return v;
}

std::string quoted(std::string_view word) {
  std::string q = "'";
  for (size_t i = 0; i < word.size() && i < 32; ++i) {
    const auto c = static_cast<unsigned char>(word[i]);
    q += c >= 32 && c < 127 ? char(c) : '?';
  }
  if (word.size() > 32) q += "...";
  return q + "'";
}

}  // namespace kestrel::sim::mesh
