#pragma once
// Decodes the Ouster IMU UDP packet (FW 2.x / 3.x, 48 bytes, port 7503):
//   0  diagnostic system time, ns u64
//   8  accelerometer read time, ns u64
//  16  gyroscope read time, ns u64
//  24  linear acceleration x, y, z: float32, g
//  36  angular velocity x, y, z: float32, deg/s
// in the IMU frame (imu_to_sensor_transform takes it to the sensor frame).
#include <cstddef>
#include <cstdint>

#include "kestrel/types.hpp"
#include "lidar_packet.hpp"

namespace kestrel::ouster {

constexpr size_t kImuPacketSize = 48;

struct ImuPacket {
  uint64_t sys_ns = 0, accel_ns = 0, gyro_ns = 0;
  Vec3 accel_g = Vec3::Zero();
  Vec3 gyro_dps = Vec3::Zero();
};

/// Throws PacketError if `size` is not an IMU packet's.
ImuPacket decode_imu_packet(const uint8_t* data, size_t size);

/// The sample in base_link: the accelerometer (it reads +1 g up at rest) as
/// specific force in m/s^2 and the gyro in rad/s, rotated by R_base_imu. The
/// IMU's lever arm is not applied (a rigid body's rates are the same at every
/// point; the centripetal terms it would add are below the sensor's noise on
/// a multirotor). No attitude: has_orientation = false.
ImuSample to_imu_sample(const ImuPacket& p, double t, const Mat3& R_base_imu);

}  // namespace kestrel::ouster
