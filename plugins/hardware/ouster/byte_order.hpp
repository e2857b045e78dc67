#pragma once
// Ouster packets are little-endian 32-bit words: fields are read byte by
// byte so that the decoder does not depend on the host's byte order or on
// the alignment of the buffer.
#include <cstdint>

namespace kestrel::ouster {

inline uint16_t le16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
inline uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
inline uint64_t le64(const uint8_t* p) { return uint64_t(le32(p)) | (uint64_t(le32(p + 4)) << 32); }

}  // namespace kestrel::ouster
