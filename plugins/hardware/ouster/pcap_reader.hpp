#pragma once
// Reads the UDP datagrams to given ports out of a pcap capture (libpcap):
// Ethernet (with 802.1Q/802.1ad tags), Linux cooked (SLL, SLL2, as
// `tcpdump -i any` writes), raw IP and BSD loopback link types; IPv4 with
// its fragments reassembled. Everything else in the capture (ARP, TCP, IPv6,
// other ports) is skipped.
#include <cstdint>
#include <string>
#include <vector>

#include "datagram.hpp"
#include "ipv4_reassembly.hpp"

struct pcap;

namespace kestrel::ouster {

class PcapReader final : public PacketFeed {
 public:
  /// Throws std::runtime_error naming the file if it is not a readable capture.
  PcapReader(const std::string& path, std::vector<uint16_t> ports);
  ~PcapReader() override;
  PcapReader(const PcapReader&) = delete;
  PcapReader& operator=(const PcapReader&) = delete;

  /// Throws std::runtime_error naming the file and the record for a
  /// truncated file, a record cut short by the snap length, or a malformed
  /// header on the way to one of the ports.
  bool next(Datagram* out) override;
  bool ended() const override { return ended_; }
  std::string where(const Datagram& d) const override;

  const std::string& path() const { return path_; }
  uint64_t records() const { return record_; }
  uint64_t abandoned_fragments() const { return frag_.abandoned(); }

 private:
  bool wanted(uint16_t port) const;
  // The IPv4 packet inside a link-layer frame, or nullptr (not IPv4).
  const uint8_t* ipv4_of(const uint8_t* frame, size_t size, size_t* ip_size) const;

  std::string path_;
  std::vector<uint16_t> ports_;
  pcap* pcap_ = nullptr;
  int linktype_ = 0;
  uint64_t record_ = 0;
  bool ended_ = false;
  Ipv4Reassembler frag_;
  std::vector<uint8_t> payload_;
};

}  // namespace kestrel::ouster
