// IPv4 fragment reassembly (see ipv4_reassembly.hpp).
#include "ipv4_reassembly.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace kestrel::ouster {

namespace {
uint16_t be16(const uint8_t* p) { return uint16_t((p[0] << 8) | p[1]); }
uint32_t be32(const uint8_t* p) { return (uint32_t(be16(p)) << 16) | be16(p + 2); }
}  // namespace

bool Ipv4Reassembler::add(const uint8_t* ip, size_t size, std::vector<uint8_t>* payload, uint8_t* protocol) {
  if (size < 20 || (ip[0] >> 4) != 4) throw std::runtime_error("not an IPv4 header");
  const size_t ihl = size_t(ip[0] & 0x0F) * 4, total = be16(ip + 2);
  if (ihl < 20 || total < ihl || total > size)
    throw std::runtime_error("IPv4 header claims " + std::to_string(total) + " bytes, the frame holds " +
                             std::to_string(size));
  const uint16_t flags_offset = be16(ip + 6);
  const bool more = (flags_offset & 0x2000) != 0;
  const size_t offset = size_t(flags_offset & 0x1FFF) * 8;
  *protocol = ip[9];
  const uint8_t* data = ip + ihl;
  const size_t n = total - ihl;
  if (!more && offset == 0) {  // not fragmented: the common case
    payload->assign(data, data + n);
    return true;
  }
  const Key key{be32(ip + 12), be32(ip + 16), be16(ip + 4), ip[9]};
  Pending& p = pending_[key];
  if (p.pieces.empty()) p.order = order_++;
  p.pieces[offset].assign(data, data + n);
  if (!more) p.total = offset + n;
  // Complete when the pieces cover [0, total) without a hole.
  bool complete = p.total > 0;
  size_t covered = 0;
  for (const auto& [off, bytes] : p.pieces) {
    if (off > covered) {
      complete = false;
      break;
    }
    covered = std::max(covered, off + bytes.size());
  }
  if (complete && covered >= p.total) {
    payload->assign(p.total, 0);
    for (const auto& [off, bytes] : p.pieces)
      std::copy(bytes.begin(), bytes.begin() + long(std::min(bytes.size(), p.total - std::min(off, p.total))),
                payload->begin() + long(off));
    pending_.erase(key);
    return true;
  }
  if (pending_.size() > kMaxPending) {
    auto oldest = std::min_element(pending_.begin(), pending_.end(),
                                   [](const auto& a, const auto& b) { return a.second.order < b.second.order; });
    pending_.erase(oldest);
    ++abandoned_;
  }
  return false;
}

}  // namespace kestrel::ouster
