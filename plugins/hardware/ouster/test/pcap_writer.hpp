#pragma once
// Writes a pcap with libpcap's own writer (pcap_open_dead, pcap_dump):
// Ethernet II / IPv4 / UDP frames from the sensor's address to the host's,
// fragmented at an MTU as a real network does with 12 kB lidar packets.
#include <cstdint>
#include <string>
#include <vector>

struct pcap;
struct pcap_dumper;

namespace kestrel::ouster::testing {

class PcapWriter {
 public:
  /// mtu: the IP packet size above which a datagram is fragmented (0: never);
  /// snaplen: frames longer than this are captured cut to it, as tcpdump -s does.
  explicit PcapWriter(const std::string& path, size_t mtu = 1500, size_t snaplen = 65535);
  ~PcapWriter();
  PcapWriter(const PcapWriter&) = delete;
  PcapWriter& operator=(const PcapWriter&) = delete;
  /// One UDP datagram to `port`, captured at `t` (s since the epoch).
  void udp(uint16_t port, const std::vector<uint8_t>& payload, double t);
  /// A frame that is not for the sensor's ports (ARP), which readers skip.
  void arp(double t);
  void close();
  size_t frames() const { return frames_; }

 private:
  void frame(const std::vector<uint8_t>& bytes, double t);
  pcap* pcap_ = nullptr;
  pcap_dumper* dump_ = nullptr;
  size_t mtu_, snaplen_;
  uint16_t ip_id_ = 1;
  size_t frames_ = 0;
};

}  // namespace kestrel::ouster::testing
