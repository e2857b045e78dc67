// The serial link (serial:///dev/DEVICE[:BAUD]) on a pseudo-terminal pair:
// Kestrel opens the slave as it would an autopilot's UART, the test is the
// autopilot on the master side. A pty's slave has a real tty line discipline
// (echo, CR/LF translation, XON/XOFF, signals), so the link's raw 8N1 setup
// is what makes MAVLink's binary bytes cross it intact.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "frame.hpp"
#include "link/link.hpp"
#include "messages.hpp"

using namespace kestrel::mavlink;

namespace {

/// A pty pair, the slave left in the kernel's cooked defaults plus what a
/// previous user of the port might have left (two stop bits, XOFF sending).
class Pty {
 public:
  Pty() {
    char name[128] = {};
    if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0) return;
    path_ = name;
    termios t{};
    tcgetattr(slave_, &t);
    t.c_lflag |= ICANON | ECHO | ISIG;
    t.c_iflag |= ICRNL | IXON | IXOFF;
    t.c_oflag |= OPOST | ONLCR;
    t.c_cflag |= CSTOPB;
    tcsetattr(slave_, TCSANOW, &t);
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  }
  ~Pty() {
    if (slave_ >= 0) close(slave_);
    if (master_ >= 0) close(master_);
  }
  bool ok() const { return master_ >= 0 && !path_.empty(); }
  const std::string& path() const { return path_; }
  termios slave_attrs() const {
    termios t{};
    tcgetattr(slave_, &t);
    return t;
  }
  /// The autopilot writes.
  void write_master(const std::vector<uint8_t>& b) const { ASSERT_EQ(::write(master_, b.data(), b.size()), static_cast<ssize_t>(b.size())); }
  /// What Kestrel wrote, once `n` bytes came or a generous while passed.
  std::vector<uint8_t> read_master(size_t n) const {
    std::vector<uint8_t> got;
    uint8_t buf[512];
    for (int i = 0; i < 400 && got.size() < n; ++i) {
      const ssize_t r = ::read(master_, buf, sizeof buf);
      if (r > 0) got.insert(got.end(), buf, buf + r);
      else std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return got;
  }

 private:
  int master_ = -1, slave_ = -1;
  std::string path_;
};

/// Drains the link into a parser until `n` frames came or a generous while passed.
std::vector<Frame> receive_frames(Link& link, Parser& parser, size_t n, int tries = 400) {
  std::vector<Frame> frames;
  std::vector<uint8_t> rx;
  for (int i = 0; i < tries && frames.size() < n; ++i) {
    rx.clear();
    link.receive(rx);
    parser.feed(rx.data(), rx.size(), [&](const Frame& f) { frames.push_back(f); });
    if (frames.size() < n) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return frames;
}

std::vector<uint8_t> heartbeat_frame(uint8_t seq) {
  Heartbeat h;
  h.type = 2;
  h.autopilot = 3;  // ArduPilot's, on a TELEM port
  h.base_mode = 0x51;
  h.custom_mode = 20;
  h.system_status = 3;
  return encode(h, 1, 1, seq);
}

/// Every byte value, the tty's special ones (CR, LF, ^C, ^D, XON, XOFF, DEL) among them.
std::vector<uint8_t> all_bytes() {
  std::vector<uint8_t> b(256);
  for (int i = 0; i < 256; ++i) b[i] = static_cast<uint8_t>(i);
  return b;
}

std::string open_error(const std::string& url) {
  try {
    open_link(url);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MavlinkSerialLink, OpensRaw8N1AtTheBaudRate) {
  Pty pty;
  ASSERT_TRUE(pty.ok()) << "openpty";
  auto link = open_link("serial://" + pty.path() + ":57600");
  EXPECT_EQ(link->describe(), "serial://" + pty.path() + ":57600");
  const termios t = pty.slave_attrs();
  EXPECT_EQ(cfgetospeed(&t), B57600);
  EXPECT_EQ(cfgetispeed(&t), B57600);
  EXPECT_EQ(t.c_lflag & (ICANON | ECHO | ISIG | IEXTEN), 0u) << "not raw: line editing, echo or signals";
  EXPECT_EQ(t.c_iflag & (ICRNL | INLCR | IGNCR | IXON | IXOFF | IXANY | ISTRIP), 0u) << "input translated or flow-controlled";
  EXPECT_EQ(t.c_oflag & OPOST, 0u) << "output translated";
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(t.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u) << "not 8N1 without flow control";
}

TEST(MavlinkSerialLink, EveryByteValueCrossesBothWaysUnchanged) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  auto link = open_link("serial://" + pty.path() + ":115200");
  const auto bytes = all_bytes();
  pty.write_master(bytes);
  std::vector<uint8_t> got;
  for (int i = 0; i < 400 && got.size() < bytes.size(); ++i) {
    link->receive(got);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(got, bytes) << "autopilot to Kestrel";
  ASSERT_TRUE(link->send(bytes));
  EXPECT_EQ(pty.read_master(bytes.size() + 1), bytes) << "Kestrel to autopilot (nothing echoed, nothing added)";
}

TEST(MavlinkSerialLink, FramesBothWaysSplitAndAfterGarbage) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  auto link = open_link("serial://" + pty.path() + ":57600");
  Parser parser;
  // The autopilot's heartbeat, whole.
  pty.write_master(heartbeat_frame(0));
  auto frames = receive_frames(*link, parser, 1);
  ASSERT_EQ(frames.size(), 1u);
  auto hb = decode<Heartbeat>(frames[0]);
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->autopilot, 3);
  EXPECT_EQ(hb->custom_mode, 20u);
  EXPECT_EQ(frames[0].sysid, 1);
  // Split across two writes, the second a while after the first (a UART's pace).
  const auto split = heartbeat_frame(1);
  pty.write_master({split.begin(), split.begin() + 5});
  EXPECT_TRUE(receive_frames(*link, parser, 1, 20).empty()) << "a frame from half a frame";
  pty.write_master({split.begin() + 5, split.end()});
  frames = receive_frames(*link, parser, 1);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, 1);
  // Line noise first (a start byte among it), then a STATUSTEXT.
  StatusText st;
  st.severity = 2;
  const std::string said = "PreArm: RC not calibrated";
  std::copy(said.begin(), said.end(), st.text.begin());
  auto noisy = std::vector<uint8_t>{0x00, 0x55, 0xFD, 0x03, 0xAA, 0x0D, 0x0A, 0x13, 0xFE, 0x01};
  const auto text_frame = encode(st, 1, 1, 2);
  noisy.insert(noisy.end(), text_frame.begin(), text_frame.end());
  pty.write_master(noisy);
  frames = receive_frames(*link, parser, 1);
  ASSERT_EQ(frames.size(), 1u);
  auto got = decode<StatusText>(frames[0]);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->str(), said);
  EXPECT_GT(parser.counts().skipped_bytes + parser.counts().bad_checksum, 0u);
  // Kestrel to the autopilot: an attitude setpoint and an arming command, decoded on the far side.
  SetAttitudeTarget sp;
  sp.type_mask = 0x07;
  sp.q = {0.9961947f, 0.0871557f, 0, 0};
  sp.thrust = 0.42f;
  CommandLong arm;
  arm.command = 400;
  arm.param[0] = 1;
  auto out = encode(sp, 1, 191, 7);
  const auto arm_frame = encode(arm, 1, 191, 8);
  ASSERT_TRUE(link->send(out));
  ASSERT_TRUE(link->send(arm_frame));
  out.insert(out.end(), arm_frame.begin(), arm_frame.end());
  const auto wire = pty.read_master(out.size());
  EXPECT_EQ(wire, out);
  Parser far;
  std::vector<Frame> back;
  far.feed(wire.data(), wire.size(), [&](const Frame& f) { back.push_back(f); });
  ASSERT_EQ(back.size(), 2u);
  auto sp_back = decode<SetAttitudeTarget>(back[0]);
  ASSERT_TRUE(sp_back);
  EXPECT_EQ(sp_back->type_mask, 0x07);
  EXPECT_FLOAT_EQ(sp_back->q[1], 0.0871557f);
  EXPECT_FLOAT_EQ(sp_back->thrust, 0.42f);
  auto arm_back = decode<CommandLong>(back[1]);
  ASSERT_TRUE(arm_back);
  EXPECT_EQ(arm_back->command, 400);
  EXPECT_EQ(back[1].compid, 191);
}

TEST(MavlinkSerialLink, ClearErrorsNamingTheDevice) {
  const std::string missing = open_error("serial:///dev/kestrel-no-such-tty:57600");
  EXPECT_NE(missing.find("cannot open /dev/kestrel-no-such-tty"), std::string::npos) << missing;
  EXPECT_NE(missing.find("No such file"), std::string::npos) << missing;  // the OS's reason
  EXPECT_NE(open_error("serial:///dev/null").find("/dev/null is not a serial line"), std::string::npos);
  Pty pty;
  ASSERT_TRUE(pty.ok());
  EXPECT_NE(open_error("serial://" + pty.path() + ":12345").find("unsupported baud rate 12345"), std::string::npos);
  // Not all digits after the colon: part of the device's name, which does not exist.
  EXPECT_NE(open_error("serial://" + pty.path() + ":57600x").find("cannot open " + pty.path() + ":57600x"), std::string::npos);
}

// udev's by-path names hold colons (pci-0000:00:14.0-usb-0:2:1.0): the baud
// rate is the last colon's digits only, else the whole rest is the device.
TEST(MavlinkSerialLink, ADevicePathWithColons) {
  const std::string path = "/dev/serial/by-path/kestrel-pci-0000:00:14.0-usb-0:2:1.0-port0";
  const std::string e = open_error("serial://" + path);
  EXPECT_NE(e.find("cannot open " + path + ":"), std::string::npos) << e;
  const std::string with_baud = open_error("serial://" + path + ":921600");
  EXPECT_NE(with_baud.find("cannot open " + path + ":"), std::string::npos) << with_baud;
}
