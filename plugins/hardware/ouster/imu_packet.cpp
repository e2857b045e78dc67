// IMU packet decoding; layout in imu_packet.hpp.
#include "imu_packet.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "byte_order.hpp"

namespace kestrel::ouster {

namespace {
constexpr double kStandardGravity = 9.80665;  // m/s^2 per g

double le_float(const uint8_t* p) {
  const uint32_t bits = le32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}
}  // namespace

ImuPacket decode_imu_packet(const uint8_t* data, size_t size) {
  if (size != kImuPacketSize)
    throw PacketError("IMU packet of " + std::to_string(size) + " bytes where Ouster's are " +
                      std::to_string(kImuPacketSize));
  ImuPacket p;
  p.sys_ns = le64(data);
  p.accel_ns = le64(data + 8);
  p.gyro_ns = le64(data + 16);
  for (int k = 0; k < 3; ++k) {
    p.accel_g[k] = le_float(data + 24 + 4 * k);
    p.gyro_dps[k] = le_float(data + 36 + 4 * k);
  }
  if (!p.accel_g.allFinite() || !p.gyro_dps.allFinite()) throw PacketError("IMU packet holds a non-finite reading");
  return p;
}

ImuSample to_imu_sample(const ImuPacket& p, double t, const Mat3& R_base_imu) {
  ImuSample s;
  s.t = t;
  s.specific_force = R_base_imu * (p.accel_g * kStandardGravity);
  s.angular_velocity = R_base_imu * (p.gyro_dps * (M_PI / 180.0));
  s.has_orientation = false;
  return s;
}

}  // namespace kestrel::ouster
