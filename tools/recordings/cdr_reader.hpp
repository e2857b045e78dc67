#pragma once
// Reads a ROS 2 message serialised as CDR (XCDR1, as ROS 2's rmw layers
// write it): a 4-byte encapsulation header (0x00 0x01: little-endian CDR,
// then two option bytes), then the fields in order, each primitive aligned
// to its own size (8-byte ones to 8) counted from the end of the header;
// strings are a uint32 length including the closing NUL, then the bytes;
// sequences a uint32 count, then the elements.
#include <cstdint>
#include <string>

namespace kestrel::recordings {

class CdrReader {
 public:
  /// Checks the encapsulation header. Throws std::invalid_argument for a
  /// message shorter than it or one that is not little-endian plain CDR.
  CdrReader(const uint8_t* data, size_t size);

  uint8_t u8();
  bool boolean() { return u8() != 0; }
  int32_t i32();
  uint32_t u32();
  double f64();
  std::string string();
  /// A sequence<uint8>'s bytes, in place: returns where they start.
  const uint8_t* bytes(uint32_t count);
  /// The uint32 count of a sequence, checked against what is left (each
  /// element at least `min_element_size` bytes).
  uint32_t sequence_length(size_t min_element_size);

  size_t remaining() const { return size_ - pos_; }

 private:
  void align(size_t n);
  const uint8_t* take(size_t n);
  template <class T>
  T primitive();

  const uint8_t* data_;  ///< after the encapsulation header
  size_t size_, pos_ = 0;
};

}  // namespace kestrel::recordings
