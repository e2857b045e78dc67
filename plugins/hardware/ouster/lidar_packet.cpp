// Lidar packet decoding; layout in lidar_packet.hpp.
#include "lidar_packet.hpp"

#include <string>

#include "byte_order.hpp"

namespace kestrel::ouster {

namespace {
constexpr size_t kLegacyBlockHeader = 16, kLegacyBlockStatus = 4;
constexpr size_t kPacketHeader = 32, kPacketFooter = 32, kColumnHeader = 12;
constexpr size_t kChannelBlock = 12;
constexpr uint32_t kLegacyRangeMask = 0x000FFFFF;  // 20 bits
constexpr uint32_t kRng19RangeMask = 0x0007FFFF;   // 19 bits
constexpr size_t kLegacyColumnsPerPacket = 16;

size_t column_size(const SensorInfo& s) {
  const size_t ch = kChannelBlock * size_t(s.pixels_per_column);
  return s.profile == Profile::Legacy ? kLegacyBlockHeader + ch + kLegacyBlockStatus : kColumnHeader + ch;
}
size_t columns_per_packet(const SensorInfo& s) {
  return s.profile == Profile::Legacy ? kLegacyColumnsPerPacket : size_t(s.columns_per_packet);
}

void decode_legacy(const uint8_t* data, const SensorInfo& s, LidarPacket* out) {
  const size_t beams = size_t(s.pixels_per_column), step = column_size(s);
  for (size_t c = 0; c < out->columns.size(); ++c) {
    const uint8_t* col = data + c * step;
    ColumnData& cd = out->columns[c];
    cd.timestamp_ns = le64(col);
    cd.measurement_id = le16(col + 8);
    cd.frame_id = le16(col + 10);
    cd.encoder_count = le32(col + 12);
    cd.valid = le32(col + kLegacyBlockHeader + kChannelBlock * beams) == 0xFFFFFFFFu;
    for (size_t b = 0; b < beams; ++b) {
      const uint8_t* px = col + kLegacyBlockHeader + b * kChannelBlock;
      ChannelData& ch = out->channels[c * beams + b];
      ch.range_mm = le32(px) & kLegacyRangeMask;
      ch.reflectivity = le16(px + 4);
      ch.signal = le16(px + 6);
      ch.near_ir = le16(px + 8);
    }
  }
}

void decode_rng19(const uint8_t* data, const SensorInfo& s, LidarPacket* out) {
  PacketHeader& h = out->header;
  h.packet_type = le16(data);
  h.frame_id = le16(data + 2);
  h.init_id = le32(data + 4) & 0x00FFFFFFu;
  h.serial_no = le64(data + 7) & 0x000000FFFFFFFFFFull;
  h.thermal_shutdown_countdown = data[16];
  h.shot_limiting_countdown = data[17];
  h.thermal_shutdown = data[18] & 0x0F;
  h.shot_limiting = data[19] & 0x0F;
  if (h.packet_type != 0x1)
    throw PacketError("packet type " + std::to_string(h.packet_type) + " is not a lidar packet's (1)");
  const size_t beams = size_t(s.pixels_per_column), step = column_size(s);
  for (size_t c = 0; c < out->columns.size(); ++c) {
    const uint8_t* col = data + kPacketHeader + c * step;
    ColumnData& cd = out->columns[c];
    cd.timestamp_ns = le64(col);
    cd.measurement_id = le16(col + 8);
    cd.valid = (le16(col + 10) & 0x1) != 0;
    cd.frame_id = h.frame_id;  // one frame id per packet in this profile
    cd.encoder_count = 0;
    for (size_t b = 0; b < beams; ++b) {
      const uint8_t* px = col + kColumnHeader + b * kChannelBlock;
      ChannelData& ch = out->channels[c * beams + b];
      ch.range_mm = le32(px) & kRng19RangeMask;
      ch.reflectivity = px[4];
      ch.signal = le16(px + 6);
      ch.near_ir = le16(px + 8);
    }
  }
}
}  // namespace

size_t lidar_packet_size(const SensorInfo& s) {
  const size_t body = columns_per_packet(s) * column_size(s);
  return s.profile == Profile::Legacy ? body : kPacketHeader + body + kPacketFooter;
}

void decode_lidar_packet(const uint8_t* data, size_t size, const SensorInfo& s, LidarPacket* out) {
  const size_t expected = lidar_packet_size(s);
  if (size != expected)
    throw PacketError("lidar packet of " + std::to_string(size) + " bytes where the metadata's " +
                      to_string(s.profile) + " profile with " + std::to_string(s.pixels_per_column) +
                      " channels makes " + std::to_string(expected) +
                      " (is the metadata that of the sensor that sent it?)");
  out->header = PacketHeader();
  out->columns.resize(columns_per_packet(s));
  out->channels.resize(out->columns.size() * size_t(s.pixels_per_column));
  if (s.profile == Profile::Legacy)
    decode_legacy(data, s, out);
  else
    decode_rng19(data, s, out);
  for (const ColumnData& c : out->columns)
    if (c.measurement_id >= s.columns_per_frame)
      throw PacketError("measurement id " + std::to_string(c.measurement_id) + " is beyond columns_per_frame " +
                        std::to_string(s.columns_per_frame) + " (lidar_mode of the metadata)");
}

}  // namespace kestrel::ouster
