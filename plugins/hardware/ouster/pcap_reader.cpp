// pcap captures through libpcap (see pcap_reader.hpp).
#include "pcap_reader.hpp"

#include <pcap/pcap.h>

#include <algorithm>
#include <stdexcept>

namespace kestrel::ouster {

namespace {
uint16_t be16(const uint8_t* p) { return uint16_t((p[0] << 8) | p[1]); }
constexpr uint16_t kEtherIpv4 = 0x0800, kEtherVlan = 0x8100, kEtherQinQ = 0x88A8;
constexpr uint8_t kUdp = 17;
}  // namespace

PcapReader::PcapReader(const std::string& path, std::vector<uint16_t> ports) : path_(path), ports_(std::move(ports)) {
  char err[PCAP_ERRBUF_SIZE] = {0};
  pcap_ = pcap_open_offline(path.c_str(), err);
  if (!pcap_) throw std::runtime_error("cannot read pcap '" + path + "': " + err);
  linktype_ = pcap_datalink(pcap_);
  switch (linktype_) {
    case DLT_EN10MB:
    case DLT_LINUX_SLL:
    case DLT_LINUX_SLL2:
    case DLT_RAW:
    case DLT_IPV4:
    case DLT_NULL:
      break;
    default: {
      const char* name = pcap_datalink_val_to_name(linktype_);
      pcap_close(pcap_);
      pcap_ = nullptr;
      throw std::runtime_error("pcap '" + path + "': link type " + std::to_string(linktype_) + " (" +
                               (name ? name : "unknown") +
                               ") is not supported; Ethernet, Linux cooked, raw IP and loopback captures are");
    }
  }
}

PcapReader::~PcapReader() {
  if (pcap_) pcap_close(pcap_);
}

bool PcapReader::wanted(uint16_t port) const { return std::find(ports_.begin(), ports_.end(), port) != ports_.end(); }

std::string PcapReader::where(const Datagram& d) const {
  return "pcap '" + path_ + "', record " + std::to_string(d.record);
}

const uint8_t* PcapReader::ipv4_of(const uint8_t* f, size_t n, size_t* ip_size) const {
  size_t off = 0;
  uint16_t type = 0;
  switch (linktype_) {
    case DLT_EN10MB:
      if (n < 14) return nullptr;
      type = be16(f + 12);
      off = 14;
      while ((type == kEtherVlan || type == kEtherQinQ) && n >= off + 4) {
        type = be16(f + off + 2);
        off += 4;
      }
      break;
    case DLT_LINUX_SLL:
      if (n < 16) return nullptr;
      type = be16(f + 14);
      off = 16;
      break;
    case DLT_LINUX_SLL2:
      if (n < 20) return nullptr;
      type = be16(f);
      off = 20;
      break;
    case DLT_NULL: {
      // The address family in the capturing host's byte order; AF_INET is 2 everywhere.
      if (n < 4) return nullptr;
      const bool inet = (f[0] == 2 && f[1] == 0 && f[2] == 0 && f[3] == 0) || (f[3] == 2 && !f[0] && !f[1] && !f[2]);
      type = inet ? kEtherIpv4 : 0;
      off = 4;
      break;
    }
    default:  // raw IP
      type = (n > 0 && (f[0] >> 4) == 4) ? kEtherIpv4 : 0;
      off = 0;
  }
  if (type != kEtherIpv4 || n < off + 20) return nullptr;
  *ip_size = n - off;
  return f + off;
}

bool PcapReader::next(Datagram* out) {
  if (ended_) return false;
  for (;;) {
    pcap_pkthdr* h = nullptr;
    const u_char* frame = nullptr;
    const int rc = pcap_next_ex(pcap_, &h, &frame);
    if (rc == PCAP_ERROR_BREAK) {
      ended_ = true;
      return false;
    }
    ++record_;
    const std::string at = "pcap '" + path_ + "', record " + std::to_string(record_);
    if (rc != 1) throw std::runtime_error(at + ": " + pcap_geterr(pcap_) + " (the file is truncated or damaged)");
    size_t ip_size = 0;
    const uint8_t* ip = ipv4_of(frame, h->caplen, &ip_size);
    if (!ip) continue;
    const uint8_t protocol = ip[9];
    const bool fragment = (be16(ip + 6) & 0x3FFF) != 0;
    const size_t ihl = size_t(ip[0] & 0x0F) * 4;
    const bool to_us = protocol == kUdp && ip_size >= ihl + 4 && wanted(be16(ip + ihl + 2));
    if (protocol != kUdp || (!fragment && !to_us)) continue;
    if (h->caplen < h->len)
      throw std::runtime_error(at + ": the frame was cut to " + std::to_string(h->caplen) + " of its " +
                               std::to_string(h->len) + " bytes when captured (capture with a larger snap length, " +
                               "tcpdump -s 0)");
    uint8_t proto = 0;
    try {
      if (!frag_.add(ip, ip_size, &payload_, &proto)) continue;
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(at + ": " + e.what());
    }
    if (payload_.size() < 8) throw std::runtime_error(at + ": UDP datagram shorter than its header");
    const uint16_t port = be16(payload_.data() + 2), udp_len = be16(payload_.data() + 4);
    if (!wanted(port)) continue;
    if (udp_len < 8 || udp_len > payload_.size())
      throw std::runtime_error(at + ": UDP length " + std::to_string(udp_len) + " beyond the " +
                               std::to_string(payload_.size()) + " bytes of its IP datagram");
    out->port = port;
    out->record = record_;
    out->payload.assign(payload_.begin() + 8, payload_.begin() + udp_len);
    return true;
  }
}

}  // namespace kestrel::ouster
