// The autopilot side of the mavlink plugin, piece by piece: the frames'
// sign conventions, the climb-rate-to-thrust loop and its hover-thrust
// estimate, the clock sync, the hand-over state machine and the UDP link.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "climb_thrust.hpp"
#include "dialect.hpp"
#include "frames.hpp"
#include "handshake.hpp"
#include "link/link.hpp"
#include "time_sync.hpp"

using namespace kestrel::mavlink;

namespace {
const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();
}

// Kestrel's positive roll accelerates left, its positive pitch forward
// (types.hpp): the thrust axis of the commanded attitude must lean that way,
// and the same attitude in FRD/NED must lean the same physical way.
TEST(MavlinkFrames, CommandAnglesLeanTheThrustTheWayKestrelMeans) {
  const Eigen::Matrix3d left = attitude_of_command(0, 0.2, 0);
  EXPECT_GT((left * kUp).y(), 0.1);  // FLU/z-up: +y is left
  const Eigen::Matrix3d fwd = attitude_of_command(0, 0, 0.2);
  EXPECT_GT((fwd * kUp).x(), 0.1);
  // In NED the body's up is -z of FRD; a heading of 0 in ENU is east.
  const Eigen::Quaterniond q = ned_frd_of(left);
  const Eigen::Vector3d thrust_ned = q * Eigen::Vector3d(0, 0, -1);
  EXPECT_GT(thrust_ned.x(), 0.1);  // heading 0 is east (ENU x): leaning left is leaning north, NED x
  EXPECT_LT(thrust_ned.z(), -0.9);  // mostly up
  // FRD roll is minus Kestrel's: the right wing comes up.
  const Eigen::Vector3d right_wing = q * Eigen::Vector3d(0, 1, 0);
  EXPECT_LT(right_wing.z(), -0.1);  // NED: negative z is up
}

TEST(MavlinkFrames, AttitudeRoundTripsThroughNed) {
  const Eigen::Matrix3d r = attitude_of_command(0.7, -0.1, 0.15);
  EXPECT_TRUE(enu_flu_of(ned_frd_of(r)).isApprox(r, 1e-12));
  EXPECT_NEAR(heading_of(r), 0.7, 1e-12);
  // At rest an FRD accelerometer reads -g on z; Kestrel's reads +g up.
  EXPECT_NEAR(flu_of_frd(Eigen::Vector3d(0, 0, -9.81)).z(), 9.81, 1e-12);
}

// A vertical model (thrust / hover thrust times g minus g, and drag) flown
// by the loop from a wrong initial estimate: the estimate converges near the
// true hover thrust and, with the integral taking out the drag, the climb
// rate settles on the command.
TEST(MavlinkClimbThrust, HoverThrustAdaptsAndTheClimbRateFollows) {
  ClimbThrustParams p;
  p.hover_thrust = 0.35;
  p.adapt_time = 1.0;
  ClimbThrust ct(p);
  const double true_hover = 0.55, dt = 0.01;
  double vz = 0;
  for (int i = 0; i < 2000; ++i) {
    const double cmd = i < 1000 ? 0.0 : 1.0;
    const double th = ct.thrust(cmd, vz, 1.0, dt);
    const double f_z = ClimbThrust::kG * th / true_hover;
    vz += dt * (f_z - ClimbThrust::kG - 0.3 * vz);
    ct.adapt(f_z, th, 1.0, dt);
  }
  EXPECT_NEAR(ct.hover_thrust(), true_hover, 0.02);  // drag reads as a little more hover thrust while climbing
  EXPECT_NEAR(vz, 1.0, 0.02);
  // Tilted, the same climb needs more thrust; idle measures nothing.
  EXPECT_GT(ct.thrust(0, 0, std::cos(0.3)), ct.thrust(0, 0, 1.0));
  const double before = ct.hover_thrust();
  ct.adapt(ClimbThrust::kG, 0.0, 1.0, dt);
  EXPECT_EQ(ct.hover_thrust(), before);
}

TEST(MavlinkTimeSync, TheQuickestRoundTripSetsTheOffset) {
  TimeSync s(10'000'000);
  EXPECT_FALSE(s.offset());
  const int64_t offset = 5'000'000'000;  // the autopilot booted 5 s before the host's clock's zero
  // A slow answer (8 ms, the autopilot read its clock 7 ms in) and a quick one (1 ms, symmetric).
  s.answer(1'000'000 + 7'000'000 + offset, 1'000'000, 1'000'000 + 8'000'000);
  s.answer(20'000'000 + 500'000 + offset, 20'000'000, 21'000'000);
  ASSERT_TRUE(s.offset());
  EXPECT_EQ(*s.offset(), offset);
  EXPECT_EQ(s.rtt(), 1'000'000);
  s.answer(offset, 30'000'000, 90'000'000);  // 60 ms: refused
  EXPECT_EQ(s.refused(), 1u);
  EXPECT_EQ(s.host_of(offset + 42), 42);
}

namespace {
HeartbeatState beat(bool armed, uint32_t mode) { return {true, armed, mode}; }
constexpr uint32_t kPx4Offboard = 6u << 16, kPx4Posctl = 3u << 16;
}  // namespace

TEST(MavlinkHandshake, Px4StreamsThenAsksOffboardThenArms) {
  Handshake h(Dialect::named("px4"), {1.0, 0.5, 5.0});
  EXPECT_FALSE(h.step(0.0, false, beat(false, kPx4Posctl)));  // not wanted yet
  EXPECT_EQ(h.phase(), Handshake::Phase::Idle);
  EXPECT_FALSE(h.step(0.1, true, beat(false, kPx4Posctl)));
  EXPECT_EQ(h.phase(), Handshake::Phase::Preroll);
  EXPECT_FALSE(h.step(0.6, true, beat(false, kPx4Posctl)));  // still streaming
  EXPECT_FALSE(h.step(1.2, true, beat(false, kPx4Posctl)));  // preroll over: SetMode
  auto mode = h.step(1.22, true, beat(false, kPx4Posctl));
  ASSERT_TRUE(mode);
  EXPECT_EQ(mode->command, kCmdDoSetMode);
  EXPECT_EQ(mode->param[1], 6.0f);
  EXPECT_FALSE(h.step(1.3, true, beat(false, kPx4Posctl)));  // within the retry period
  auto again = h.step(1.8, true, beat(false, kPx4Posctl));   // repeated, confirmation counts up
  ASSERT_TRUE(again);
  EXPECT_EQ(again->confirmation, mode->confirmation + 1);
  auto arm = h.step(1.9, true, beat(false, kPx4Offboard));
  ASSERT_TRUE(arm);
  EXPECT_EQ(arm->command, kCmdComponentArmDisarm);
  EXPECT_EQ(arm->param[0], 1.0f);
  EXPECT_FALSE(h.step(2.0, true, beat(true, kPx4Offboard)));
  EXPECT_TRUE(h.in_control());
  // Landed: the executive disarms.
  auto disarm = h.step(9.0, false, beat(true, kPx4Offboard));
  ASSERT_TRUE(disarm);
  EXPECT_EQ(disarm->param[0], 0.0f);
  h.step(9.1, false, beat(false, kPx4Offboard));
  EXPECT_EQ(h.phase(), Handshake::Phase::Done);
}

// ArduPilot: GUIDED_NOGPS (20) at once (no preroll needed, none asked), then
// the arming; a disarm refused on the ground (its land detector not done) is
// asked again, and a disarm never granted fails naming the refusal.
namespace {
constexpr uint32_t kCopterStabilize = 0, kCopterGuidedNoGps = 20;
/// An ArduPilot hand-over taken to in control, then asked to disarm at t = 10 and refused.
Handshake ardupilot_disarm_refused() {
  Handshake h(Dialect::named("ardupilot"), {0.0, 0.5, 5.0});
  h.step(0.0, true, beat(false, kCopterStabilize));
  h.step(0.01, true, beat(false, kCopterStabilize));
  auto mode = h.step(0.02, true, beat(false, kCopterStabilize));
  EXPECT_TRUE(mode && mode->command == kCmdDoSetMode && mode->param[0] == 1.0f && mode->param[1] == 20.0f);
  auto arm = h.step(0.5, true, beat(false, kCopterGuidedNoGps));
  EXPECT_TRUE(arm && arm->command == kCmdComponentArmDisarm && arm->param[0] == 1.0f);
  h.step(0.6, true, beat(true, kCopterGuidedNoGps));
  EXPECT_TRUE(h.in_control());
  EXPECT_TRUE(h.step(10.0, false, beat(true, kCopterGuidedNoGps)));
  CommandAck no;
  no.command = kCmdComponentArmDisarm;
  no.result = 4;  // MAV_RESULT_FAILED
  h.ack(no, 10.05, "");
  return h;
}
}  // namespace

TEST(MavlinkHandshake, ArduPilotGuidedNoGpsThenArmsAndRepeatsARefusedDisarm) {
  Handshake h = ardupilot_disarm_refused();
  EXPECT_EQ(h.phase(), Handshake::Phase::Disarm);
  EXPECT_TRUE(h.step(10.6, false, beat(true, kCopterGuidedNoGps))) << "asked again";
  h.step(11.0, false, beat(false, kCopterGuidedNoGps));
  EXPECT_EQ(h.phase(), Handshake::Phase::Done);
  // Never granted: the timeout, with the refusal.
  Handshake g = ardupilot_disarm_refused();
  for (double t = 10.5; t < 16; t += 0.5) g.step(t, false, beat(true, kCopterGuidedNoGps));
  EXPECT_EQ(g.phase(), Handshake::Phase::Failed);
  EXPECT_NE(g.reason().find("no disarming after 5 s"), std::string::npos) << g.reason();
  EXPECT_NE(g.reason().find("ArduPilot refused disarming: MAV_RESULT_FAILED"), std::string::npos) << g.reason();
}

TEST(MavlinkHandshake, ARefusalFailsWithTheAutopilotsWords) {
  Handshake h(Dialect::named("px4"), {0.0, 0.5, 5.0});
  h.step(0, true, beat(false, kPx4Posctl));
  h.step(0.01, true, beat(false, kPx4Posctl));
  ASSERT_TRUE(h.step(0.02, true, beat(false, kPx4Posctl)));
  CommandAck a;
  a.command = kCmdDoSetMode;
  a.result = 2;
  h.ack(a, 0.05, "Offboard: no setpoints");
  EXPECT_EQ(h.phase(), Handshake::Phase::Failed);
  EXPECT_NE(h.reason().find("MAV_RESULT_DENIED"), std::string::npos) << h.reason();
  EXPECT_NE(h.reason().find("Offboard: no setpoints"), std::string::npos) << h.reason();
}

TEST(MavlinkHandshake, NoEffectWithinTheTimeoutFails) {
  Handshake h(Dialect::named("ardupilot"), {0.0, 0.5, 2.0});
  h.step(0, true, beat(false, 0));
  for (double t = 0.01; t < 3.0; t += 0.02) h.step(t, true, beat(false, 0));  // never GUIDED_NOGPS
  EXPECT_EQ(h.phase(), Handshake::Phase::Failed);
  EXPECT_NE(h.reason().find("GUIDED_NOGPS"), std::string::npos) << h.reason();
}

TEST(MavlinkHandshake, ArmedAlreadyIsRefusedAndModeChangesYield) {
  Handshake armed(Dialect::named("px4"), {});
  armed.step(0, true, beat(true, kPx4Posctl));
  EXPECT_EQ(armed.phase(), Handshake::Phase::Failed);

  Handshake h(Dialect::named("px4"), {0.0, 0.5, 5.0});
  h.step(0, true, beat(false, kPx4Posctl));
  h.step(0.01, true, beat(false, kPx4Posctl));
  h.step(0.02, true, beat(false, kPx4Posctl));
  h.step(0.03, true, beat(false, kPx4Offboard));
  h.step(0.04, true, beat(true, kPx4Offboard));
  ASSERT_TRUE(h.in_control());
  h.step(5, true, beat(true, kPx4Posctl));  // the pilot flipped the mode switch
  EXPECT_EQ(h.phase(), Handshake::Phase::Yielded);
  EXPECT_NE(h.reason().find("POSCTL"), std::string::npos) << h.reason();
  EXPECT_FALSE(h.step(6, true, beat(true, kPx4Offboard)));  // for good
  EXPECT_EQ(h.phase(), Handshake::Phase::Yielded);
}

TEST(MavlinkDialect, ModeNamesAndTheLandMode) {
  const Dialect px4 = Dialect::named("px4");
  EXPECT_EQ(px4.mode_name(kPx4Offboard), "OFFBOARD");
  EXPECT_EQ(px4.mode_name((4u << 16) | (6u << 24)), "AUTO.LAND");
  float p2 = 0, p3 = 0;
  px4.land_params(p2, p3);
  EXPECT_EQ(p2, 4.0f);
  EXPECT_EQ(p3, 6.0f);
  EXPECT_EQ(Dialect::named("ardupilot").mode_name(20), "GUIDED_NOGPS");
  EXPECT_THROW(Dialect::of_heartbeat(8), std::runtime_error);
  EXPECT_THROW(Dialect::named("betaflight"), std::invalid_argument);
}

// ArduCopter takes SET_ATTITUDE_TARGET's body rates all three or none, and
// refuses a mask that ignores only some (GCS_Mavlink.cpp); PX4 takes the yaw
// rate alone. GUIDED_NOGPS is asked for by its number in param2.
TEST(MavlinkDialect, TheSetpointMaskEachAutopilotTakes) {
  const Dialect px4 = Dialect::named("px4"), ap = Dialect::of_heartbeat(kMavAutopilotArdupilot);
  EXPECT_EQ(px4.attitude_type_mask(), 0x03);
  EXPECT_TRUE(px4.takes_yaw_rate());
  const uint8_t rates = ap.attitude_type_mask() & 0x07;
  EXPECT_TRUE(rates == 0 || rates == 0x07) << "some body rates ignored, not all: ArduPilot refuses the setpoint";
  EXPECT_EQ(ap.attitude_type_mask() & 0xC0, 0) << "thrust and attitude must be used";
  EXPECT_FALSE(ap.takes_yaw_rate());
  float p2 = 0, p3 = 0;
  ap.guided_params(p2, p3);
  EXPECT_EQ(p2, 20.0f);
  EXPECT_TRUE(ap.is_guided(20));
  ap.land_params(p2, p3);
  EXPECT_EQ(p2, 9.0f);
}

TEST(MavlinkLink, UdpLoopbackBothWaysAndClearErrors) {
  auto listen = open_link("udp://127.0.0.1:24711");
  EXPECT_FALSE(listen->send({1, 2, 3}));  // listening: nobody spoke yet
  auto out = open_link("udpout://127.0.0.1:24711");
  ASSERT_TRUE(out->send({0xFD, 1, 2}));
  std::vector<uint8_t> got;
  for (int i = 0; i < 100 && got.empty(); ++i) {
    listen->receive(got);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(got, (std::vector<uint8_t>{0xFD, 1, 2}));
  ASSERT_TRUE(listen->send({7}));  // answers whoever spoke
  got.clear();
  for (int i = 0; i < 100 && got.empty(); ++i) {
    out->receive(got);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(got, (std::vector<uint8_t>{7}));
  auto message = [](const std::string& url) {
    try {
      open_link(url);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("tcp://x:1").find("unknown scheme"), std::string::npos);
  EXPECT_NE(message("udp://:99999").find("bad port"), std::string::npos);
  EXPECT_NE(message("udpout://127.0.0.1:0").find("bad port"), std::string::npos);
  EXPECT_NE(message("udp://127.0.0.1:24711").find("cannot listen"), std::string::npos);
  EXPECT_NE(message("serial:///dev/kestrel-no-such-tty").find("cannot open"), std::string::npos);
}
