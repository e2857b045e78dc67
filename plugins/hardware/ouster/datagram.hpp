#pragma once
// A UDP payload as the Ouster input sees it, from a capture or a socket, and
// the interface both deliver it through.
#include <cstdint>
#include <string>
#include <vector>

namespace kestrel::ouster {

struct Datagram {
  uint16_t port = 0;             ///< destination UDP port
  std::vector<uint8_t> payload;
  uint64_t record = 0;           ///< pcap: 1-based record of its last fragment; live: receive count
};

/// Where datagrams come from: a pcap capture or the sensor's live stream.
class PacketFeed {
 public:
  virtual ~PacketFeed() = default;
  /// The next datagram for one of the feed's ports; false when none is
  /// waiting (live) or the capture has ended (see ended()).
  virtual bool next(Datagram* out) = 0;
  /// True once a capture has no more datagrams (a live feed never ends).
  virtual bool ended() const = 0;
  /// "pcap 'FILE', record N" or "UDP port P": the prefix of an error's message.
  virtual std::string where(const Datagram& d) const = 0;
};

}  // namespace kestrel::ouster
