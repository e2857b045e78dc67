#pragma once
// The sensor's live stream: a non-blocking UDP socket per port (lidar_port,
// imu_port), drained by next() until nothing is waiting. The kernel
// reassembles fragments; the receive buffer is enlarged so that a loop
// iteration's worth of 12 kB packets (about 64 per 100 ms at 1024x10) waits
// without loss.
#include <cstdint>
#include <string>
#include <vector>

#include "datagram.hpp"

namespace kestrel::ouster {

class UdpFeed final : public PacketFeed {
 public:
  /// Binds every port on `address` (empty: all interfaces). Throws
  /// std::runtime_error naming the port it cannot bind.
  UdpFeed(const std::vector<uint16_t>& ports, const std::string& address = "");
  ~UdpFeed() override;
  UdpFeed(const UdpFeed&) = delete;
  UdpFeed& operator=(const UdpFeed&) = delete;

  bool next(Datagram* out) override;
  bool ended() const override { return false; }
  std::string where(const Datagram& d) const override { return "UDP port " + std::to_string(d.port); }

 private:
  void open(const std::vector<uint16_t>& ports, const std::string& address);
  struct Socket {
    int fd;
    uint16_t port;
  };
  std::vector<Socket> sockets_;
  size_t turn_ = 0;  ///< round robin, so that one port cannot starve the other
  uint64_t received_ = 0;
};

}  // namespace kestrel::ouster
