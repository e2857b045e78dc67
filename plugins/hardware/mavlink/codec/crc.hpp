#pragma once
// MAVLink's checksum: CRC-16/MCRF4XX (the "X.25" CRC of the MAVLink
// documentation: reflected polynomial 0x8408, initial 0xFFFF, no final XOR),
// and CRC_EXTRA, the byte each message's definition adds to its frames'
// checksum so that two ends that disagree on a message's layout refuse each
// other's frames instead of misreading them.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace kestrel::mavlink {

constexpr uint16_t kCrcInit = 0xFFFF;

/// Folds one byte into the running checksum.
constexpr uint16_t crc_accumulate(uint8_t byte, uint16_t crc) {
  uint8_t t = static_cast<uint8_t>(byte ^ static_cast<uint8_t>(crc & 0xFF));
  t = static_cast<uint8_t>(t ^ static_cast<uint8_t>(t << 4));
  return static_cast<uint16_t>((crc >> 8) ^ (uint16_t(t) << 8) ^ (uint16_t(t) << 3) ^ (t >> 4));
}

uint16_t crc_accumulate(const uint8_t* data, size_t n, uint16_t crc);
inline uint16_t crc_accumulate(std::string_view s, uint16_t crc) {
  return crc_accumulate(reinterpret_cast<const uint8_t*>(s.data()), s.size(), crc);
}

/// One field of a message definition, as common.xml gives it.
struct FieldDef {
  const char* type;     ///< "uint32_t", "float", ... (the XML's type, without an array suffix)
  const char* name;     ///< the XML's field name
  uint8_t array = 0;    ///< array length, 0 for a scalar
  bool extension = false;
};

/// CRC_EXTRA of a message: the checksum of its name and of its base
/// (non-extension) fields in wire order, each "type name " followed by the
/// array length byte for arrays, folded to one byte.
uint8_t crc_extra(std::string_view message_name, const std::vector<FieldDef>& wire_order);

}  // namespace kestrel::mavlink
