// The MAVLink codec (codec/): the checksum against its published check
// value, every message's CRC_EXTRA and lengths against the values the MAVLink
// project publishes for common.xml (derived here from the field lists, not
// copied), round trips of every typed message, and a parser fed the stream
// a serial line delivers: garbage, cuts, damaged and signed frames,
// MAVLink 1, messages it does not know.
#include <gtest/gtest.h>

#include <cstring>
#include <map>

#include "frame.hpp"

using namespace kestrel::mavlink;

static_assert(sizeof(float) == 4);

TEST(MavlinkCrc, MatchesTheCheckValueOfCrc16Mcrf4xx) {
  EXPECT_EQ(crc_accumulate(std::string_view("123456789"), kCrcInit), 0x6F91);
}

// Published (mavlink/c_library_v2 and node-mavlink's mavlink-mappings for
// common.xml): id -> CRC_EXTRA, MAVLink 2 length, MAVLink 1 length.
TEST(MavlinkMessages, CrcExtraAndLengthsAreThePublishedOnes) {
  struct Published {
    uint8_t crc, length, base_length;
  };
  const std::map<uint32_t, Published> published = {
      {0, {50, 9, 9}},     {1, {124, 43, 31}},  {26, {170, 24, 22}},  {31, {246, 48, 32}},  {65, {118, 42, 42}},
      {76, {152, 33, 33}}, {77, {143, 10, 3}},  {82, {49, 51, 39}},   {105, {93, 63, 62}},  {111, {34, 18, 16}}, {32, {185, 28, 28}}, {253, {83, 54, 51}}};
  for (const auto& [id, p] : published) {
    const MessageDef* d = find_message(id);
    ASSERT_NE(d, nullptr) << id;
    EXPECT_EQ(d->crc_extra, p.crc) << d->name;
    EXPECT_EQ(d->length, p.length) << d->name;
    EXPECT_EQ(d->base_length, p.base_length) << d->name;
  }
  EXPECT_EQ(find_message(9999), nullptr);
}

namespace {
/// Frames through a parser, collected.
std::vector<Frame> parse(const std::vector<uint8_t>& bytes, Parser* p) {
  std::vector<Frame> out;
  p->feed(bytes.data(), bytes.size(), [&](const Frame& f) { out.push_back(f); });
  return out;
}
template <class M>
M round_trip(const M& m) {
  Parser p;
  const std::vector<Frame> f = parse(encode(m, 1, 191, 7), &p);
  EXPECT_EQ(f.size(), 1u);
  EXPECT_EQ(f.at(0).sysid, 1);
  EXPECT_EQ(f.at(0).compid, 191);
  EXPECT_EQ(f.at(0).seq, 7);
  EXPECT_FALSE(f.at(0).v1);
  return *decode<M>(f.at(0));
}
}  // namespace

TEST(MavlinkMessages, EveryTypedMessageRoundTrips) {
  Heartbeat hb{0x12345678u, 2, 12, 0x81, 4, 3};
  const Heartbeat hb2 = round_trip(hb);
  EXPECT_EQ(hb2.custom_mode, hb.custom_mode);
  EXPECT_EQ(hb2.type, 2);
  EXPECT_EQ(hb2.autopilot, 12);
  EXPECT_EQ(hb2.base_mode, 0x81);
  EXPECT_EQ(hb2.system_status, 4);
  EXPECT_EQ(hb2.mavlink_version, 3);

  SysStatus s;
  s.voltage_battery = 24300;
  s.current_battery = -1;
  s.battery_remaining = 57;
  s.load = 450;
  const SysStatus s2 = round_trip(s);
  EXPECT_EQ(s2.voltage_battery, 24300);
  EXPECT_EQ(s2.current_battery, -1);
  EXPECT_EQ(s2.battery_remaining, 57);
  EXPECT_EQ(s2.load, 450);

  ScaledImu si{123456u, {{-12, 34, -1003}}, {{5, -6, 7}}};
  const ScaledImu si2 = round_trip(si);
  EXPECT_EQ(si2.time_boot_ms, 123456u);
  EXPECT_EQ(si2.acc, si.acc);
  EXPECT_EQ(si2.gyro, si.gyro);

  AttitudeQuaternion aq{4242u, {{0.9f, 0.1f, -0.2f, 0.3f}}, {{0.01f, -0.02f, 0.5f}}};
  const AttitudeQuaternion aq2 = round_trip(aq);
  EXPECT_EQ(aq2.time_boot_ms, 4242u);
  EXPECT_EQ(aq2.q, aq.q);
  EXPECT_EQ(aq2.rates, aq.rates);

  RcChannels rc;
  for (size_t i = 0; i < 18; ++i) rc.raw[i] = static_cast<uint16_t>(1000 + 50 * i);
  rc.chancount = 16;
  rc.rssi = 200;
  const RcChannels rc2 = round_trip(rc);
  EXPECT_EQ(rc2.raw, rc.raw);
  EXPECT_EQ(rc2.chancount, 16);
  EXPECT_EQ(rc2.rssi, 200);

  CommandLong cl{1, 1, 0, 400, {{1.f, 21196.f, 0, 0, 0, 0, 0}}};  // arm, forced
  const CommandLong cl2 = round_trip(cl);
  EXPECT_EQ(cl2.command, 400);
  EXPECT_EQ(cl2.param, cl.param);
  EXPECT_EQ(cl2.target_system, 1);

  const CommandAck ca2 = round_trip(CommandAck{176, 4});
  EXPECT_EQ(ca2.command, 176);
  EXPECT_EQ(ca2.result, 4);

  SetAttitudeTarget sat;
  sat.time_boot_ms = 99;
  sat.target_system = 1;
  sat.target_component = 1;
  sat.type_mask = 0x03;  // ignore body roll and pitch rates: attitude, yaw rate and thrust fly
  sat.q = {0.99f, 0.01f, 0.02f, 0.1f};
  sat.body_rates = {0, 0, -0.3f};
  sat.thrust = 0.47f;
  const SetAttitudeTarget sat2 = round_trip(sat);
  EXPECT_EQ(sat2.q, sat.q);
  EXPECT_EQ(sat2.body_rates, sat.body_rates);
  EXPECT_EQ(sat2.thrust, 0.47f);
  EXPECT_EQ(sat2.type_mask, 0x03);

  HighresImu hi{1234567890123ull, {{0.1f, -0.2f, -9.81f}}, {{0.001f, 0.002f, -0.003f}}, 0x3F};
  const HighresImu hi2 = round_trip(hi);
  EXPECT_EQ(hi2.time_usec, hi.time_usec);
  EXPECT_EQ(hi2.acc, hi.acc);
  EXPECT_EQ(hi2.gyro, hi.gyro);
  EXPECT_EQ(hi2.fields_updated, 0x3F);

  const Timesync ts2 = round_trip(Timesync{0, -123456789012345ll});
  EXPECT_EQ(ts2.tc1, 0);
  EXPECT_EQ(ts2.ts1, -123456789012345ll);
}

TEST(MavlinkFrames, TrailingZerosAreDroppedAndReadBackAsZeros) {
  Heartbeat hb;  // everything after custom_mode... mavlink_version 3 is the last byte: keep one zero run inside
  hb.mavlink_version = 0;
  hb.custom_mode = 5;
  const std::vector<uint8_t> f = encode(hb, 1, 1, 0);
  EXPECT_EQ(f[1], 1u) << "payload length";  // only custom_mode's first byte is not zero
  EXPECT_EQ(f.size(), 10u + 1u + 2u);
  Parser p;
  const std::vector<Frame> got = parse(f, &p);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(decode<Heartbeat>(got[0])->custom_mode, 5u);
  CommandAck zero;  // an all-zero payload keeps one byte
  EXPECT_EQ(encode(zero, 1, 1, 0)[1], 1u);
}

TEST(MavlinkFrames, TheParserResynchronisesAfterGarbageCutsAndDamage) {
  const std::vector<uint8_t> a = encode(Timesync{1, 2}, 1, 1, 0);
  std::vector<uint8_t> damaged = encode(Heartbeat{}, 1, 1, 1);
  damaged[12] ^= 0x40;  // a payload bit flipped on the line
  std::vector<uint8_t> stream = {0x00, 0x13, kMagicV2, 0x37};  // noise, with a stray magic byte
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), damaged.begin(), damaged.end());
  // The line keeps streaming: 20 heartbeats, seq 2 to 21. A false start
  // (the stray magic claims 0x37 bytes, a signature by the next magic's low
  // bit, and an id no one knows) is refused a byte at a time, so no frame it
  // spans is lost; only the last frames can wait behind a false start for
  // more bytes (a frame is at most 280).
  for (uint8_t seq = 2; seq < 22; ++seq) {
    const std::vector<uint8_t> b = encode(Heartbeat{}, 1, 1, seq);
    stream.insert(stream.end(), b.begin(), b.end());
  }
  Parser p;
  std::vector<Frame> got;
  for (uint8_t byte : stream) p.feed(&byte, 1, [&](const Frame& f) { got.push_back(f); });  // byte by byte: a serial line
  ASSERT_GE(got.size(), 1u + 7u);
  EXPECT_EQ(got[0].msgid, Timesync::kId);
  EXPECT_EQ(decode<Timesync>(got[0])->ts1, 2);
  for (size_t k = 1; k < got.size(); ++k) {  // the damaged heartbeat (seq 1) refused, the rest in order
    EXPECT_EQ(got[k].msgid, Heartbeat::kId);
    EXPECT_EQ(got[k].seq, k + 1);
  }
  EXPECT_EQ(p.counts().frames, got.size());
  EXPECT_GE(p.counts().bad_checksum, 1u);                          // the damaged frame
  EXPECT_GE(p.counts().bad_checksum + p.counts().unknown, 2u);     // and the stray magic's false start
  EXPECT_GE(p.counts().skipped_bytes, 2u);
}

TEST(MavlinkFrames, SignedFramesMavlink1AndUnknownMessagesAreTakenApart) {
  // A signed frame: the flag and 13 bytes of signature after the checksum.
  std::vector<uint8_t> s = encode(CommandAck{400, 0}, 1, 1, 3);
  s[2] |= kIncompatSigned;
  {  // the flag is inside the checksum: recompute it
    const size_t n = s.size() - 2;
    uint16_t crc = crc_accumulate(s.data() + 1, n - 1, kCrcInit);
    crc = crc_accumulate(find_message(CommandAck::kId)->crc_extra, crc);
    s[n] = static_cast<uint8_t>(crc & 0xFF);
    s[n + 1] = static_cast<uint8_t>(crc >> 8);
  }
  s.insert(s.end(), 13, 0xAB);
  // MAVLink 1: HEARTBEAT, 9 bytes.
  const std::vector<uint8_t> hb = payload_of(Heartbeat{77, 1, 3, 0, 4, 3});
  std::vector<uint8_t> v1 = {kMagicV1, 9, 5, 42, 1, 0};
  v1.insert(v1.end(), hb.begin(), hb.end());
  uint16_t crc = crc_accumulate(v1.data() + 1, v1.size() - 1, kCrcInit);
  crc = crc_accumulate(find_message(Heartbeat::kId)->crc_extra, crc);
  v1.push_back(static_cast<uint8_t>(crc & 0xFF));
  v1.push_back(static_cast<uint8_t>(crc >> 8));
  // A message Kestrel does not know (id 9999), whatever its checksum.
  std::vector<uint8_t> unknown = {kMagicV2, 2, 0, 0, 0, 1, 1, 0x0F, 0x27, 0x00, 0xAA, 0xBB, 0x00, 0x00};
  std::vector<uint8_t> stream = s;
  stream.insert(stream.end(), unknown.begin(), unknown.end());
  stream.insert(stream.end(), v1.begin(), v1.end());
  Parser p;
  const std::vector<Frame> got = parse(stream, &p);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(decode<CommandAck>(got[0])->command, 400);
  EXPECT_TRUE(got[1].v1);
  EXPECT_EQ(got[1].sysid, 42);
  EXPECT_EQ(decode<Heartbeat>(got[1])->custom_mode, 77u);
  EXPECT_EQ(p.counts().unknown, 1u);
  EXPECT_EQ(p.counts().bad_checksum, 0u);
}

TEST(MavlinkMessages, AFieldWrittenWithTheWrongTypeOrNameIsAnError) {
  PayloadWriter w(*find_message(Heartbeat::kId));
  try {
    w.put("custom_mode", uint16_t(3));
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("HEARTBEAT.custom_mode is 4 bytes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(w.put("no_such_field", uint8_t(1)), std::logic_error);
}
