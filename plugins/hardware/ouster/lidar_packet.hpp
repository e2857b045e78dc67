#pragma once
// Decodes one Ouster lidar UDP packet (FW 2.x / 3.x, the documented
// "Lidar Data Format"):
//
// LEGACY: 16 measurement blocks, no packet header. A block is a 16-byte
//   header (timestamp ns u64, measurement id u16, frame id u16, encoder
//   count u32), then one 12-byte channel block per beam (range u32 of which
//   the low 20 bits are mm, reflectivity u16, signal u16, near-IR u16,
//   unused u16), then a status word u32: 0xFFFFFFFF valid, 0 not.
// RNG19_RFL8_SIG16_NIR16: a 32-byte packet header (packet type u16 = 1,
//   frame id u16, init id u24, serial number u40, then countdowns and
//   states), columns_per_packet columns of a 12-byte column header
//   (timestamp ns u64, measurement id u16, status u16 with bit 0 = valid)
//   and 12-byte channel blocks (range u32 of which the low 19 bits are mm,
//   reflectivity u8, reserved u8, signal u16, near-IR u16, reserved u16),
//   and a 32-byte packet footer.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "sensor_info.hpp"

namespace kestrel::ouster {

/// A packet that does not fit the metadata's layout (its size, its type).
struct PacketError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ChannelData {
  uint32_t range_mm = 0;  ///< 0: no return
  uint16_t reflectivity = 0;
  uint16_t signal = 0;
  uint16_t near_ir = 0;
};

struct ColumnData {
  uint64_t timestamp_ns = 0;  ///< the sensor's clock (timestamp_mode)
  uint16_t measurement_id = 0;
  uint16_t frame_id = 0;
  uint32_t encoder_count = 0;  ///< LEGACY only (deprecated by Ouster)
  bool valid = false;
};

/// The non-legacy profiles' packet header.
struct PacketHeader {
  uint16_t packet_type = 0;  ///< 0x1: lidar
  uint16_t frame_id = 0;
  uint32_t init_id = 0;      ///< 24 bits: changes when the sensor re-initialises
  uint64_t serial_no = 0;    ///< 40 bits
  uint8_t thermal_shutdown_countdown = 0;  ///< s
  uint8_t shot_limiting_countdown = 0;     ///< s
  uint8_t thermal_shutdown = 0;  ///< 4-bit state, 0 = normal
  uint8_t shot_limiting = 0;     ///< 4-bit state, 0 = normal
};

struct LidarPacket {
  PacketHeader header;               ///< zero for LEGACY, which has none
  std::vector<ColumnData> columns;   ///< columns_per_packet
  std::vector<ChannelData> channels; ///< column c, beam b at c * pixels_per_column + b
  const ChannelData& channel(size_t column, size_t beam, size_t beams) const { return channels[column * beams + beam]; }
};

/// Size in bytes of one lidar packet of this sensor.
size_t lidar_packet_size(const SensorInfo& s);

/// Decodes `size` bytes. Throws PacketError if they do not make a packet of
/// the sensor's profile and channel count.
void decode_lidar_packet(const uint8_t* data, size_t size, const SensorInfo& s, LidarPacket* out);

}  // namespace kestrel::ouster
