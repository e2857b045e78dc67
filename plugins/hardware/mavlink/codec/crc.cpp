#include "crc.hpp"

#include <string>

namespace kestrel::mavlink {

uint16_t crc_accumulate(const uint8_t* data, size_t n, uint16_t crc) {
  for (size_t i = 0; i < n; ++i) crc = crc_accumulate(data[i], crc);
  return crc;
}

uint8_t crc_extra(std::string_view message_name, const std::vector<FieldDef>& wire_order) {
  uint16_t crc = crc_accumulate(std::string(message_name) + " ", kCrcInit);
  for (const FieldDef& f : wire_order) {
    if (f.extension) continue;  // added later without breaking old peers: not part of the layout's identity
    // HEARTBEAT's mavlink_version is typed "uint8_t_mavlink_version" in the XML: a uint8_t on the wire.
    std::string type = f.type;
    if (type.rfind("uint8_t_", 0) == 0) type = "uint8_t";
    crc = crc_accumulate(type + " ", crc);
    crc = crc_accumulate(std::string(f.name) + " ", crc);
    if (f.array > 0) crc = crc_accumulate(f.array, crc);
  }
  return static_cast<uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

}  // namespace kestrel::mavlink
