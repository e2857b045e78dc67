// Packets to sweeps: frame boundaries, a frame id that wraps, lost packets
// and frames, the fragments at a stream's ends, column windows, and stamps
// that go backwards or jump.
#include <gtest/gtest.h>

#include "box_scene.hpp"
#include "sweep_assembler.hpp"
#include "synthetic_ouster.hpp"

using namespace kestrel;
using namespace kestrel::ouster;
using namespace kestrel::ouster::testing;

namespace {
struct Stream {
  SyntheticSensor s;
  BoxScene room;
  std::unique_ptr<SyntheticOuster> syn;
  SensorInfo info;
  SensorClock clock;
  std::unique_ptr<SweepAssembler> a;
  std::vector<Scan> out;

  explicit Stream(SyntheticSensor sensor = {}, uint16_t first_frame = 100) : s(sensor) {
    syn = std::make_unique<SyntheticOuster>(s, [this](const Vec3& o, const Vec3& d) { return room.range(o, d); },
                                            [](double) { return Iso3(Iso3::Identity()); });
    syn->first_frame_id = first_frame;
    info = parse_metadata(s.metadata_json(), "m.json");
    a = std::make_unique<SweepAssembler>(info, clock, 1.0);
  }
  int packets_per_frame() const { return s.columns / 16; }
  void feed(const std::vector<uint8_t>& bytes) {
    LidarPacket p;
    decode_lidar_packet(bytes.data(), bytes.size(), info, &p);
    if (!clock.started()) clock.start(syn->ns(0), 0.0);
    a->add(p, &out);
  }
  // Frames [0, frames) except the packets `skip` says to drop.
  void play(int frames, const std::function<bool(int frame, int packet)>& skip = nullptr) {
    const std::vector<TimedPacket> all = syn->lidar_packets(frames);
    for (size_t i = 0; i < all.size(); ++i) {
      const int frame = int(i) / packets_per_frame(), packet = int(i) % packets_per_frame();
      if (skip && skip(frame, packet)) continue;
      feed(all[i].payload);
    }
    a->finish(&out);
  }
};
}  // namespace

TEST(OusterSweeps, EachFrameIsOneSweepStampedAtItsFirstColumn) {
  Stream r;
  r.play(3);
  ASSERT_EQ(r.out.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const Scan& s = r.out[k];
    EXPECT_EQ(s.seq, k);
    EXPECT_NEAR(s.stamp, 0.1 * double(k), 1e-9);
    EXPECT_DOUBLE_EQ(s.period, 0.1);
    ASSERT_EQ(s.points.size(), size_t(512 * 32));
    EXPECT_NEAR(s.points.front().time, 0.0, 1e-7);
    EXPECT_NEAR(s.points.back().time, 511 / 5120.0, 1e-6);
    EXPECT_EQ(s.points.back().column, 511);
    for (size_t i = 1; i < s.points.size(); ++i) ASSERT_LE(s.points[i - 1].time, s.points[i].time);
  }
  EXPECT_EQ(r.a->stats().missing_columns, 0u);
  EXPECT_EQ(r.a->stats().packets, 96u);
}

TEST(OusterSweeps, ADroppedPacketLeavesItsColumnsOutAndIsCounted) {
  Stream r;
  r.play(3, [](int f, int p) { return f == 1 && (p == 5 || p == 0); });  // frame 1's first and sixth packets
  ASSERT_EQ(r.out.size(), 3u);
  EXPECT_EQ(r.out[1].points.size(), size_t((512 - 32) * 32));
  EXPECT_NEAR(r.out[1].stamp, 0.1, 1e-9) << "the stamp keeps the frame's grid without its first packet";
  EXPECT_NEAR(r.out[1].points.front().time, 16 / 5120.0, 1e-6);
  EXPECT_EQ(r.a->stats().incomplete_sweeps, 1u);
  EXPECT_EQ(r.a->stats().missing_columns, 32u);
}

TEST(OusterSweeps, TheFrameIdWrapsWithoutLosingASweep) {
  Stream r({}, 65534);
  r.play(4);
  ASSERT_EQ(r.out.size(), 4u);
  EXPECT_EQ(r.a->stats().lost_sweeps, 0u);
  for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(r.out[k].stamp, 0.1 * double(k), 1e-9);
}

TEST(OusterSweeps, AWholeLostFrameIsCountedAcrossTheWrap) {
  Stream r({}, 65535);
  r.play(4, [](int f, int) { return f == 1; });  // frame id 0 never arrives
  ASSERT_EQ(r.out.size(), 3u);
  EXPECT_EQ(r.a->stats().lost_sweeps, 1u);
  EXPECT_NEAR(r.out[1].stamp, 0.2, 1e-9);
}

TEST(OusterSweeps, FragmentsAtTheStreamsEndsAreDropped) {
  Stream r;
  const int n = r.packets_per_frame();
  const std::vector<TimedPacket> all = r.syn->lidar_packets(4);
  for (size_t i = size_t(n / 2); i + size_t(n / 2) < all.size(); ++i) r.feed(all[i].payload);  // mid-frame to mid-frame
  r.a->finish(&r.out);
  ASSERT_EQ(r.out.size(), 2u) << "frames 1 and 2 whole; half of 0 and of 3";
  EXPECT_NEAR(r.out[0].stamp, 0.1, 1e-9);
  EXPECT_EQ(r.a->stats().fragments_dropped, 2u);
  EXPECT_EQ(r.a->stats().missing_columns, 0u);
}

TEST(OusterSweeps, AColumnWindowMakesShorterSweepsAndAWrappingOneStaysContiguous) {
  SyntheticSensor s;
  s.window = {100, 299};
  Stream r(s);
  r.play(3);
  ASSERT_EQ(r.out.size(), 3u);
  for (const Scan& sc : r.out) EXPECT_EQ(sc.points.size(), size_t(200 * 32));
  EXPECT_NEAR(r.out[1].stamp, 0.1 + 100 / 5120.0, 1e-9);

  s.window = {400, 99};  // across measurement id 0, where the frame id changes
  Stream w(s);
  w.play(3);
  ASSERT_GE(w.out.size(), 2u);
  for (const Scan& sc : w.out) {
    EXPECT_EQ(sc.points.size(), size_t(212 * 32));
    EXPECT_NEAR(sc.points.back().time - sc.points.front().time, 211 / 5120.0, 1e-6) << "one stretch of firing";
  }
  EXPECT_NEAR(w.out[0].stamp, 400 / 5120.0, 1e-9);
}

TEST(OusterSweeps, StampsGoingBackwardsOrJumpingAreErrorsSayingSo) {
  for (const int64_t shift_ns : {int64_t(-50'000'000), int64_t(5'000'000'000)}) {
    Stream r;
    const std::vector<TimedPacket> all = r.syn->lidar_packets(2);
    for (size_t i = 0; i < 40; ++i) r.feed(all[i].payload);
    std::vector<WireColumn> cols;
    for (int m = 0; m < 16; ++m) {
      WireColumn c = r.syn->column(1, 128 + m);
      c.timestamp_ns = uint64_t(int64_t(c.timestamp_ns) + shift_ns);
      cols.push_back(c);
    }
    try {
      r.feed(lidar_packet(WireProfile::Legacy, 32, cols));
      FAIL() << "a step of " << shift_ns << " ns was accepted";
    } catch (const TimeError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(shift_ns < 0 ? "went backwards" : "jumped"), std::string::npos) << m;
      EXPECT_NE(m.find("lidar column timestamp"), std::string::npos) << m;
    }
  }
}
