#pragma once
// The byte link to an autopilot, named by a connection URL as MAVSDK and
// QGroundControl name theirs:
//   udp://[HOST]:PORT        listen on PORT (0: any free port; HOST: the local address, default
//                            all); reply to whoever sent the last datagram
//                            (PX4's offboard port 14540, ArduPilot's 14550)
//   udpout://HOST:PORT       send to HOST:PORT from an ephemeral port first
//                            (an autopilot that waits to be spoken to)
//   serial:///dev/ttyX[:BAUD]  a serial line, raw 8N1 without flow control, default 921600
//                            baud (BAUD: the digits after the last colon)
// Every call is non-blocking: the flight loop drains what arrived once a step.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace kestrel::mavlink {

class Link {
 public:
  virtual ~Link() = default;
  /// Sends one frame; false if it could not go (no peer yet, a full buffer).
  virtual bool send(const std::vector<uint8_t>& bytes) = 0;
  /// Appends what arrived since the last call to `out`; never blocks.
  virtual void receive(std::vector<uint8_t>& out) = 0;
  /// The URL it was opened with, for messages.
  virtual std::string describe() const = 0;
};

/// Opens the link a URL names. Throws std::invalid_argument for a malformed
/// URL and std::runtime_error (with the OS's reason) when it cannot open.
std::unique_ptr<Link> open_link(const std::string& url);

}  // namespace kestrel::mavlink
