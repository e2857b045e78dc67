// The documented packet layouts, written field by field (see packet_writer.hpp).
#include "packet_writer.hpp"

#include <cstring>

namespace kestrel::ouster::testing {

namespace {
struct Bytes {
  std::vector<uint8_t> b;
  void u8(uint8_t v) { b.push_back(v); }
  void u16(uint16_t v) {
    u8(uint8_t(v));
    u8(uint8_t(v >> 8));
  }
  void u32(uint32_t v) {
    u16(uint16_t(v));
    u16(uint16_t(v >> 16));
  }
  void u64(uint64_t v) {
    u32(uint32_t(v));
    u32(uint32_t(v >> 32));
  }
  void f32(float f) {
    uint32_t v;
    std::memcpy(&v, &f, 4);
    u32(v);
  }
  void zeros(size_t n) { b.insert(b.end(), n, 0); }
};

uint16_t at(const std::vector<uint16_t>& v, size_t i) { return i < v.size() ? v[i] : 0; }
}  // namespace

std::vector<uint8_t> lidar_packet(WireProfile profile, int beams, const std::vector<WireColumn>& columns,
                                  const WireHeader& h) {
  Bytes o;
  if (profile == WireProfile::Legacy) {
    for (const WireColumn& c : columns) {
      // Measurement block header: 4 words.
      o.u64(c.timestamp_ns);
      o.u16(c.measurement_id);
      o.u16(c.frame_id);
      o.u32(c.encoder_count);
      for (size_t i = 0; i < size_t(beams); ++i) {  // channel data blocks: 3 words each
        o.u32(c.valid ? c.range_mm.at(i) : 0);
        o.u16(at(c.reflectivity, i));
        o.u16(at(c.signal, i));
        o.u16(at(c.near_ir, i));
        o.u16(0);
      }
      o.u32(c.valid ? 0xFFFFFFFFu : 0u);  // measurement block status
    }
    return o.b;
  }
  // Packet header: 8 words.
  o.u16(h.packet_type);
  o.u16(columns.empty() ? 0 : columns.front().frame_id);
  o.u8(uint8_t(h.init_id));
  o.u8(uint8_t(h.init_id >> 8));
  o.u8(uint8_t(h.init_id >> 16));
  for (int k = 0; k < 5; ++k) o.u8(uint8_t(h.serial_no >> (8 * k)));
  o.zeros(4);
  o.u8(h.thermal_countdown);
  o.u8(h.shot_countdown);
  o.u8(h.thermal_state);
  o.u8(h.shot_state);
  o.zeros(12);
  for (const WireColumn& c : columns) {
    // Column header: 3 words.
    o.u64(c.timestamp_ns);
    o.u16(c.measurement_id);
    o.u16(c.valid ? 0x0001 : 0x0000);
    for (size_t i = 0; i < size_t(beams); ++i) {
      o.u32(c.range_mm.at(i));
      o.u8(uint8_t(at(c.reflectivity, i)));
      o.u8(0);
      o.u16(at(c.signal, i));
      o.u16(at(c.near_ir, i));
      o.u16(0);
    }
  }
  o.zeros(32);  // packet footer
  return o.b;
}

std::vector<uint8_t> imu_packet(const WireImu& imu) {
  Bytes o;
  o.u64(imu.sys_ns);
  o.u64(imu.accel_ns);
  o.u64(imu.gyro_ns);
  for (float a : imu.accel_g) o.f32(a);
  for (float g : imu.gyro_dps) o.f32(g);
  return o.b;
}

}  // namespace kestrel::ouster::testing
