#pragma once
// IPv4 fragment reassembly (RFC 791) for captures: an Ouster lidar packet of
// 12 kB or more crosses a 1500-byte MTU as 9 or more fragments, and only the
// first carries the UDP header. Fragments are kept per (source,
// destination, identification, protocol) until they cover the datagram; a
// datagram still incomplete when kMaxPending newer ones are pending is
// abandoned and counted (a fragment the capture lost).
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace kestrel::ouster {

class Ipv4Reassembler {
 public:
  static constexpr size_t kMaxPending = 64;

  /// `ip` is one IPv4 packet (header and payload; link padding allowed).
  /// Returns true with the datagram's whole payload (the transport header
  /// first) and its protocol once complete. Throws std::runtime_error for a
  /// header that is not IPv4 or is shorter than it claims.
  bool add(const uint8_t* ip, size_t size, std::vector<uint8_t>* payload, uint8_t* protocol);
  uint64_t abandoned() const { return abandoned_; }

 private:
  struct Key {
    uint32_t src, dst;
    uint16_t id;
    uint8_t protocol;
    bool operator<(const Key& o) const {
      if (src != o.src) return src < o.src;
      if (dst != o.dst) return dst < o.dst;
      if (id != o.id) return id < o.id;
      return protocol < o.protocol;
    }
  };
  struct Pending {
    uint64_t order = 0;
    size_t total = 0;  ///< known once the last fragment (MF clear) arrived; 0 before
    std::map<size_t, std::vector<uint8_t>> pieces;  ///< by byte offset
  };
  std::map<Key, Pending> pending_;
  uint64_t order_ = 0, abandoned_ = 0;
};

}  // namespace kestrel::ouster
