#include "cdr_reader.hpp"

#include <cstring>
#include <stdexcept>

namespace kestrel::recordings {

CdrReader::CdrReader(const uint8_t* data, size_t size) {
  if (size < 4) throw std::invalid_argument("CDR message of " + std::to_string(size) + " bytes has no encapsulation header");
  // Representation identifiers (DDS-XTypes 7.6.3.1.2): 0x0000 CDR_BE, 0x0001 CDR_LE.
  if (data[0] != 0x00 || data[1] != 0x01)
    throw std::invalid_argument("CDR encapsulation " + std::to_string(data[0]) + "," + std::to_string(data[1]) +
                                " is not little-endian plain CDR (0,1)");
  data_ = data + 4;
  size_ = size - 4;
}

void CdrReader::align(size_t n) {
  const size_t pad = (n - pos_ % n) % n;
  take(pad);
}

const uint8_t* CdrReader::take(size_t n) {
  if (n > size_ - pos_)
    throw std::invalid_argument("CDR message ends at byte " + std::to_string(size_ + 4) + " inside a field at byte " +
                                std::to_string(pos_ + 4));
  const uint8_t* p = data_ + pos_;
  pos_ += n;
  return p;
}

template <class T>
T CdrReader::primitive() {
  align(sizeof(T));
  T v;
  std::memcpy(&v, take(sizeof(T)), sizeof(T));  // little-endian host, as every target Kestrel builds for
  return v;
}

uint8_t CdrReader::u8() { return *take(1); }
int32_t CdrReader::i32() { return primitive<int32_t>(); }
uint32_t CdrReader::u32() { return primitive<uint32_t>(); }
double CdrReader::f64() { return primitive<double>(); }

std::string CdrReader::string() {
  const uint32_t n = u32();
  if (n == 0) return "";  // some writers send an empty string as length 0
  const uint8_t* p = take(n);
  return std::string(reinterpret_cast<const char*>(p), n - 1);
}

const uint8_t* CdrReader::bytes(uint32_t count) { return take(count); }

uint32_t CdrReader::sequence_length(size_t min_element_size) {
  const uint32_t n = u32();
  if (min_element_size > 0 && static_cast<uint64_t>(n) * min_element_size > remaining())
    throw std::invalid_argument("CDR sequence of " + std::to_string(n) + " elements is longer than the " +
                                std::to_string(remaining()) + " bytes left");
  return n;
}

}  // namespace kestrel::recordings
