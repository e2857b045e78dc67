#pragma once
// One record of the flight recording as plain data: numbers and texts laid
// out once per channel. The control loop queues these (recorder.hpp) and the
// recorder's thread makes the JSON line, so that a control step neither builds
// JSON nor (once the queue has grown to its working size) allocates for a
// record (issue 25).
#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace kestrel {

/// A field is `count` numbers (an array when > 1), or one text.
struct RecordField {
  enum Kind : uint8_t { Real, Integer, Bool, Text };
  const char* name;
  uint8_t count = 1;
  Kind kind = Real;
};

/// The fields of one channel, in order. A layout lives as long as the
/// recorder that writes it (a static).
struct RecordLayout {
  const char* channel;
  std::vector<RecordField> fields;
  /// Measured compute times go to timing.jsonl, apart from flight.jsonl
  /// (the recorder's write_timing()).
  bool timing = false;
  /// How many numbers a record of this layout holds.
  size_t numbers() const;
  /// How many texts.
  size_t texts() const;
};
constexpr size_t kMaxRecordNumbers = 24;
constexpr size_t kMaxRecordTexts = 4;

/// A record's texts, copied in. Up to kInline bytes in all are kept in place
/// (a mode's name, a mission phase, most log lines); longer ones spill to the
/// heap, which only a long log message does.
class RecordTexts {
 public:
  static constexpr size_t kInline = 160;
  void assign(std::initializer_list<std::string_view> texts);
  size_t size() const { return count_; }
  std::string_view operator[](size_t i) const;

 private:
  std::array<char, kInline> inline_{};
  std::string spill_;
  std::array<uint32_t, kMaxRecordTexts + 1> offsets_{};
  uint8_t count_ = 0;
};

/// The record's line, `{"t":..,"ch":..,fields}` and a newline, with the keys
/// in the same order as a Json object's; NaN and infinities are null.
std::string record_line(const RecordLayout& layout, double t, const double* numbers, const RecordTexts& texts);

}  // namespace kestrel
