// libpcap's writer with hand-built Ethernet, IPv4 and UDP headers.
#include "pcap_writer.hpp"

#include <pcap/pcap.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kestrel::ouster::testing {

namespace {
void put16(std::vector<uint8_t>& b, uint16_t v) {
  b.push_back(uint8_t(v >> 8));
  b.push_back(uint8_t(v));
}
std::vector<uint8_t> ethernet(uint16_t type) {
  std::vector<uint8_t> f = {0x02, 0, 0, 0, 0, 0x01, 0xbc, 0x0f, 0xa7, 0, 0, 0x01};  // dst, src (Ouster's OUI)
  put16(f, type);
  return f;
}
uint16_t checksum(const uint8_t* p, size_t n) {
  uint32_t s = 0;
  for (size_t i = 0; i + 1 < n; i += 2) s += uint32_t((p[i] << 8) | p[i + 1]);
  while (s >> 16) s = (s & 0xFFFF) + (s >> 16);
  return uint16_t(~s);
}
}  // namespace

PcapWriter::PcapWriter(const std::string& path, size_t mtu, size_t snaplen) : mtu_(mtu), snaplen_(snaplen) {
  pcap_ = pcap_open_dead(DLT_EN10MB, int(snaplen));
  dump_ = pcap_dump_open(pcap_, path.c_str());
  if (!dump_) throw std::runtime_error("cannot write pcap '" + path + "': " + pcap_geterr(pcap_));
}

PcapWriter::~PcapWriter() { close(); }

void PcapWriter::close() {
  if (dump_) pcap_dump_close(dump_);
  if (pcap_) pcap_close(pcap_);
  dump_ = nullptr;
  pcap_ = nullptr;
}

void PcapWriter::frame(const std::vector<uint8_t>& bytes, double t) {
  pcap_pkthdr h{};
  h.ts.tv_sec = long(std::floor(t));
  h.ts.tv_usec = long((t - std::floor(t)) * 1e6);
  h.len = uint32_t(bytes.size());
  h.caplen = uint32_t(std::min(bytes.size(), snaplen_));
  pcap_dump(reinterpret_cast<u_char*>(dump_), &h, bytes.data());
  ++frames_;
}

void PcapWriter::arp(double t) {
  std::vector<uint8_t> f = ethernet(0x0806);
  f.resize(f.size() + 28, 0);
  frame(f, t);
}

void PcapWriter::udp(uint16_t port, const std::vector<uint8_t>& payload, double t) {
  std::vector<uint8_t> dgram;  // UDP header + payload
  put16(dgram, 7502);          // source port
  put16(dgram, port);
  put16(dgram, uint16_t(8 + payload.size()));
  put16(dgram, 0);  // no checksum (allowed over IPv4)
  dgram.insert(dgram.end(), payload.begin(), payload.end());
  const size_t max_data = mtu_ ? (mtu_ - 20) / 8 * 8 : dgram.size();
  const uint16_t id = ip_id_++;
  for (size_t off = 0; off < dgram.size(); off += max_data) {
    const size_t n = std::min(max_data, dgram.size() - off);
    const bool more = off + n < dgram.size();
    std::vector<uint8_t> f = ethernet(0x0800);
    const size_t ip0 = f.size();
    f.push_back(0x45);
    f.push_back(0);
    put16(f, uint16_t(20 + n));
    put16(f, id);
    put16(f, uint16_t((more ? 0x2000 : 0) | (off / 8)));
    f.push_back(64);
    f.push_back(17);
    put16(f, 0);
    for (uint8_t a : {169, 254, 10, 1, 169, 254, 10, 2}) f.push_back(a);
    const uint16_t c = checksum(f.data() + ip0, 20);
    f[ip0 + 10] = uint8_t(c >> 8);
    f[ip0 + 11] = uint8_t(c);
    f.insert(f.end(), dgram.begin() + long(off), dgram.begin() + long(off + n));
    frame(f, t);
  }
}

}  // namespace kestrel::ouster::testing
