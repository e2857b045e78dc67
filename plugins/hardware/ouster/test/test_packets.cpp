// Lidar and IMU packets written from the documented layout decode to what
// was written, for both profiles; packets of another layout are refused.
#include <gtest/gtest.h>

#include "imu_packet.hpp"
#include "lidar_packet.hpp"
#include "packet_writer.hpp"

using namespace kestrel;
using namespace kestrel::ouster;
using namespace kestrel::ouster::testing;

namespace {
SensorInfo sensor(Profile p, int beams, int per_packet = 16) {
  SensorInfo s;
  s.profile = p;
  s.pixels_per_column = beams;
  s.columns_per_packet = per_packet;
  s.columns_per_frame = 1024;
  return s;
}

std::vector<WireColumn> columns(int n, int beams, uint32_t flag_bits) {
  std::vector<WireColumn> cols;
  for (int c = 0; c < n; ++c) {
    WireColumn w;
    w.timestamp_ns = 1'700'000'123'456'789'000ull + uint64_t(c) * 97'656;
    w.measurement_id = uint16_t(1000 + c);
    w.frame_id = 0xFFFE;
    w.encoder_count = uint32_t(88 * (1000 + c));
    w.valid = c != 3;
    for (int b = 0; b < beams; ++b) {
      w.range_mm.push_back(flag_bits | uint32_t(1000 * c + 17 * b + 1));
      w.reflectivity.push_back(uint16_t(b + 1));
      w.signal.push_back(uint16_t(300 + b));
      w.near_ir.push_back(uint16_t(600 + c));
    }
    cols.push_back(w);
  }
  return cols;
}
}  // namespace

TEST(OusterPackets, LegacyDecodesEveryFieldAndMasksTheRangeTo20Bits) {
  const int beams = 32;
  const SensorInfo s = sensor(Profile::Legacy, beams);
  // Bits above the 20-bit range field (the bloom flag and reserved bits) must not leak into the range.
  const std::vector<WireColumn> w = columns(16, beams, 0xFFF00000u);
  const std::vector<uint8_t> bytes = lidar_packet(WireProfile::Legacy, beams, w);
  ASSERT_EQ(bytes.size(), 16u * (16 + 12 * beams + 4));
  EXPECT_EQ(lidar_packet_size(s), bytes.size());
  LidarPacket p;
  decode_lidar_packet(bytes.data(), bytes.size(), s, &p);
  ASSERT_EQ(p.columns.size(), 16u);
  for (size_t c = 0; c < 16; ++c) {
    EXPECT_EQ(p.columns[c].timestamp_ns, w[c].timestamp_ns);
    EXPECT_EQ(p.columns[c].measurement_id, w[c].measurement_id);
    EXPECT_EQ(p.columns[c].frame_id, 0xFFFE);
    EXPECT_EQ(p.columns[c].encoder_count, w[c].encoder_count);
    EXPECT_EQ(p.columns[c].valid, c != 3);
    if (c == 3) continue;
    for (size_t b = 0; b < size_t(beams); ++b) {
      const ChannelData& ch = p.channel(c, b, size_t(beams));
      EXPECT_EQ(ch.range_mm, w[c].range_mm[b] & 0xFFFFF);
      EXPECT_EQ(ch.reflectivity, w[c].reflectivity[b]);
      EXPECT_EQ(ch.signal, w[c].signal[b]);
      EXPECT_EQ(ch.near_ir, w[c].near_ir[b]);
    }
  }
}

TEST(OusterPackets, Rng19DecodesHeaderColumnsAndMasksTheRangeTo19Bits) {
  const int beams = 64, per = 16;
  const SensorInfo s = sensor(Profile::Rng19Rfl8Sig16Nir16, beams, per);
  std::vector<WireColumn> w = columns(per, beams, 0xFFF80000u);
  WireHeader h;
  h.thermal_countdown = 30;
  h.shot_countdown = 12;
  h.thermal_state = 1;
  h.shot_state = 5;
  const std::vector<uint8_t> bytes = lidar_packet(WireProfile::Rng19, beams, w, h);
  ASSERT_EQ(bytes.size(), 32u + per * (12 + 12 * beams) + 32);
  LidarPacket p;
  decode_lidar_packet(bytes.data(), bytes.size(), s, &p);
  EXPECT_EQ(p.header.packet_type, 1);
  EXPECT_EQ(p.header.frame_id, 0xFFFE);
  EXPECT_EQ(p.header.init_id, 0x123456u);
  EXPECT_EQ(p.header.serial_no, 0x9876543210ull);
  EXPECT_EQ(p.header.thermal_shutdown_countdown, 30);
  EXPECT_EQ(p.header.shot_limiting_countdown, 12);
  EXPECT_EQ(p.header.thermal_shutdown, 1);
  EXPECT_EQ(p.header.shot_limiting, 5);
  for (size_t c = 0; c < size_t(per); ++c) {
    EXPECT_EQ(p.columns[c].timestamp_ns, w[c].timestamp_ns);
    EXPECT_EQ(p.columns[c].measurement_id, w[c].measurement_id);
    EXPECT_EQ(p.columns[c].frame_id, 0xFFFE);
    EXPECT_EQ(p.columns[c].valid, c != 3);
    for (size_t b = 0; b < size_t(beams); ++b) {
      const ChannelData& ch = p.channel(c, b, size_t(beams));
      EXPECT_EQ(ch.range_mm, w[c].range_mm[b] & 0x7FFFF);
      EXPECT_EQ(ch.reflectivity, w[c].reflectivity[b] & 0xFF);
      EXPECT_EQ(ch.signal, w[c].signal[b]);
      EXPECT_EQ(ch.near_ir, w[c].near_ir[b]);
    }
  }
}

TEST(OusterPackets, ColumnsPerPacketComesFromTheMetadataForRng19) {
  const SensorInfo s = sensor(Profile::Rng19Rfl8Sig16Nir16, 16, 8);
  const std::vector<uint8_t> bytes = lidar_packet(WireProfile::Rng19, 16, columns(8, 16, 0));
  LidarPacket p;
  decode_lidar_packet(bytes.data(), bytes.size(), s, &p);
  EXPECT_EQ(p.columns.size(), 8u);
  EXPECT_EQ(p.columns[7].measurement_id, 1007);
}

TEST(OusterPackets, APacketOfAnotherLayoutIsRefusedSayingWhy) {
  const std::vector<uint8_t> legacy = lidar_packet(WireProfile::Legacy, 32, columns(16, 32, 0));
  LidarPacket p;
  try {
    decode_lidar_packet(legacy.data(), legacy.size(), sensor(Profile::Rng19Rfl8Sig16Nir16, 32), &p);
    FAIL() << "a LEGACY packet decoded as RNG19";
  } catch (const PacketError& e) {
    EXPECT_NE(std::string(e.what()).find("RNG19_RFL8_SIG16_NIR16 profile with 32 channels"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(decode_lidar_packet(legacy.data(), legacy.size(), sensor(Profile::Legacy, 64), &p), PacketError);
  WireHeader h;
  h.packet_type = 7;
  const std::vector<uint8_t> odd = lidar_packet(WireProfile::Rng19, 32, columns(16, 32, 0), h);
  EXPECT_THROW(decode_lidar_packet(odd.data(), odd.size(), sensor(Profile::Rng19Rfl8Sig16Nir16, 32), &p), PacketError);
  std::vector<WireColumn> far = columns(16, 32, 0);
  far[0].measurement_id = 1024;  // beyond a 1024-column frame
  const std::vector<uint8_t> bad = lidar_packet(WireProfile::Legacy, 32, far);
  EXPECT_THROW(decode_lidar_packet(bad.data(), bad.size(), sensor(Profile::Legacy, 32), &p), PacketError);
}

TEST(OusterPackets, ImuDecodesTimesAndReadingsAndConvertsThemToSiInBaseLink) {
  WireImu w;
  w.sys_ns = 111;
  w.accel_ns = 222;
  w.gyro_ns = 333;
  w.accel_g[0] = 0.5f;
  w.accel_g[1] = -0.25f;
  w.accel_g[2] = 1.0f;
  w.gyro_dps[0] = 90.0f;
  w.gyro_dps[1] = 0.0f;
  w.gyro_dps[2] = -45.0f;
  const std::vector<uint8_t> bytes = imu_packet(w);
  ASSERT_EQ(bytes.size(), kImuPacketSize);
  const ImuPacket p = decode_imu_packet(bytes.data(), bytes.size());
  EXPECT_EQ(p.sys_ns, 111u);
  EXPECT_EQ(p.accel_ns, 222u);
  EXPECT_EQ(p.gyro_ns, 333u);
  EXPECT_DOUBLE_EQ(p.accel_g.x(), 0.5);
  EXPECT_DOUBLE_EQ(p.gyro_dps.z(), -45.0);
  // Mounted yawed by 90 degrees: the IMU's x is base_link's y.
  const Mat3 R = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  const ImuSample s = to_imu_sample(p, 4.5, R);
  EXPECT_DOUBLE_EQ(s.t, 4.5);
  EXPECT_FALSE(s.has_orientation);
  EXPECT_NEAR(s.specific_force.x(), 0.25 * 9.80665, 1e-9);
  EXPECT_NEAR(s.specific_force.y(), 0.5 * 9.80665, 1e-9);
  EXPECT_NEAR(s.specific_force.z(), 9.80665, 1e-9);
  EXPECT_NEAR(s.angular_velocity.y(), M_PI / 2, 1e-9);
  EXPECT_NEAR(s.angular_velocity.z(), -M_PI / 4, 1e-9);
  EXPECT_THROW(decode_imu_packet(bytes.data(), 40), PacketError);
}
