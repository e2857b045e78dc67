#pragma once
// Writes Ouster packets byte by byte from the documented layout (Ouster's
// "Lidar Data Format" for LEGACY and RNG19_RFL8_SIG16_NIR16, "IMU Data
// Format"), for tests: an independent writer, so that a decoder error is not
// mirrored by its own encoder.
#include <cstdint>
#include <string>
#include <vector>

namespace kestrel::ouster::testing {

enum class WireProfile { Legacy, Rng19 };

struct WireColumn {
  uint64_t timestamp_ns = 0;
  uint16_t measurement_id = 0;
  uint16_t frame_id = 0;
  uint32_t encoder_count = 0;  ///< LEGACY only
  bool valid = true;
  std::vector<uint32_t> range_mm;  ///< per beam; bits above the profile's range field are kept (flags)
  std::vector<uint16_t> reflectivity, signal, near_ir;  ///< per beam (empty: zeros)
};

struct WireHeader {  ///< RNG19 only
  uint16_t packet_type = 1;
  uint32_t init_id = 0x123456;
  uint64_t serial_no = 0x9876543210ull;
  uint8_t thermal_countdown = 0, shot_countdown = 0, thermal_state = 0, shot_state = 0;
};

/// One lidar packet of `columns` (16 for LEGACY; columns_per_packet for
/// RNG19, whose frame id is taken from the first column).
std::vector<uint8_t> lidar_packet(WireProfile profile, int beams, const std::vector<WireColumn>& columns,
                                  const WireHeader& header = {});

struct WireImu {
  uint64_t sys_ns = 0, accel_ns = 0, gyro_ns = 0;
  float accel_g[3] = {0, 0, 1};
  float gyro_dps[3] = {0, 0, 0};
};
std::vector<uint8_t> imu_packet(const WireImu& imu);

}  // namespace kestrel::ouster::testing
