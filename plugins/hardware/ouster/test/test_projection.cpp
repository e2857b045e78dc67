// Range to XYZ: a synthetic sensor in a known room is recovered to within a
// millimetre, and the sense of rotation is Ouster's (measurement id 0 looks
// along the sensor's -x, the head turns clockwise seen from above). A wrong
// sense would deskew backwards: the last test shows what that costs.
#include <gtest/gtest.h>

#include "beam_projection.hpp"
#include "box_scene.hpp"
#include "sensor_info.hpp"
#include "sweep_assembler.hpp"
#include "synthetic_ouster.hpp"

using namespace kestrel;
using namespace kestrel::ouster;
using namespace kestrel::ouster::testing;

namespace {
// Decodes frames [0, frames) of the synthetic sensor into sweeps.
std::vector<Scan> sweeps_of(const SyntheticOuster& syn, int frames, SensorClock* clock, const SensorInfo& info) {
  std::vector<Scan> out;
  SweepAssembler a(info, *clock);
  LidarPacket p;
  for (const TimedPacket& tp : syn.lidar_packets(frames)) {
    decode_lidar_packet(tp.payload.data(), tp.payload.size(), info, &p);
    if (!clock->started()) clock->start(p.columns[0].timestamp_ns, 0.0);
    a.add(p, &out);
  }
  a.finish(&out);
  return out;
}

Iso3 pose(const Vec3& t, double yaw, double roll = 0) {
  Iso3 T = Iso3::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
  T.translation() = t;
  return T;
}
}  // namespace

TEST(OusterProjection, AStaticSensorsReturnsLieOnTheRoomsFacesToAMillimetre) {
  const BoxScene room;
  for (WireProfile profile : {WireProfile::Legacy, WireProfile::Rng19}) {
    SyntheticSensor s;
    s.profile = profile;
    const Iso3 T_world_sensor = pose(Vec3(0.7, -0.4, 0.3), 0.6, 0.2);
    const SyntheticOuster syn(s, [&](const Vec3& o, const Vec3& d) { return room.range(o, d); },
                              [&](double) { return T_world_sensor; });
    const SensorInfo info = parse_metadata(s.metadata_json(), "m.json");
    SensorClock clock;
    const std::vector<Scan> scans = sweeps_of(syn, 1, &clock, info);
    ASSERT_EQ(scans.size(), 1u);
    ASSERT_EQ(scans[0].points.size(), size_t(s.columns * s.beams)) << "every beam hits a face";
    double worst = 0;
    for (const LidarPoint& p : scans[0].points)
      worst = std::max(worst, room.distance_to_faces(T_world_sensor * Vec3(p.x, p.y, p.z)));
    // Ranges are whole millimetres: half of one, plus float rounding.
    EXPECT_LT(worst, 0.0008) << "profile " << int(profile);
  }
}

TEST(OusterProjection, MeasurementIdZeroLooksAlongMinusXAndTheHeadTurnsClockwise) {
  SyntheticSensor s;
  s.columns = 1024;
  s.window = {0, 1023};
  const SensorInfo info = parse_metadata(s.metadata_json(), "m.json");
  const BeamProjection proj(info);
  // The beam nearest the horizon, with its azimuth offset taken out.
  int flat = 0;
  for (int i = 0; i < s.beams; ++i)
    if (std::abs(info.beam_altitude_deg[size_t(i)]) < std::abs(info.beam_altitude_deg[size_t(flat)])) flat = i;
  auto bearing = [&](int mid) {
    const Vec3 p = proj.point(flat, mid, 10000) - proj.point(flat, mid, 5000);  // the ray's direction
    return std::atan2(p.y(), p.x()) * 180 / M_PI + info.beam_azimuth_deg[size_t(flat)];  // undo the offset (deg)
  };
  auto wrap = [](double a) { return std::remainder(a, 360.0); };
  // Ouster: frames start at the connector, the sensor frame's -x.
  EXPECT_NEAR(wrap(bearing(0) - 180), 0, 1e-6);
  // Clockwise seen from above: -x, then +y, +x, -y.
  EXPECT_NEAR(wrap(bearing(256) - 90), 0, 1e-6);
  EXPECT_NEAR(wrap(bearing(512) - 0), 0, 1e-6);
  EXPECT_NEAR(wrap(bearing(768) + 90), 0, 1e-6);
  for (int m = 1; m < 1024; ++m) EXPECT_LT(wrap(bearing(m) - bearing(m - 1)), 0) << "measurement id " << m;
  // ring 0 is the lowest beam; Ouster's beam 0 is the top one.
  EXPECT_EQ(proj.ring(0), s.beams - 1);
  EXPECT_EQ(proj.ring(s.beams - 1), 0);
}

TEST(OusterProjection, PointTimesFollowTheTurnSoAYawingSweepDeskewsOntoTheRoom) {
  // Yawing at 3 rad/s and flying at 2 m/s: 17 deg and 20 cm within a sweep.
  const BoxScene room;
  SyntheticSensor s;
  auto traj = [](double t) { return pose(Vec3(-1 + 2 * t, 0.5, 0.2), 0.3 + 3.0 * t); };
  const SyntheticOuster syn(s, [&](const Vec3& o, const Vec3& d) { return room.range(o, d); }, traj);
  const SensorInfo info = parse_metadata(s.metadata_json(), "m.json");
  SensorClock clock;
  const std::vector<Scan> scans = sweeps_of(syn, 2, &clock, info);
  ASSERT_EQ(scans.size(), 2u);
  const Scan& sc = scans[1];
  EXPECT_NEAR(sc.stamp, 0.1, 1e-9);
  double right = 0, reversed = 0, raw = 0;
  for (const LidarPoint& p : sc.points) {
    const Vec3 x(p.x, p.y, p.z);
    right = std::max(right, room.distance_to_faces(traj(sc.stamp + p.time) * x));
    // A decoder with the opposite sense would put the column of time t where the head is at period - t.
    reversed = std::max(reversed, room.distance_to_faces(traj(sc.stamp + sc.period - p.time) * x));
    raw = std::max(raw, room.distance_to_faces(traj(sc.stamp) * x));
  }
  EXPECT_LT(right, 0.001);
  EXPECT_GT(reversed, 0.3) << "the reversed sense must visibly fail";
  EXPECT_GT(raw, 0.3) << "the motion distorts the sweep";
}
