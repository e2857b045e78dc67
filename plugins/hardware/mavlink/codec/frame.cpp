#include "frame.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace kestrel::mavlink {

std::vector<uint8_t> encode_frame(uint32_t msgid, const std::vector<uint8_t>& payload, uint8_t sysid, uint8_t compid,
                                  uint8_t seq) {
  const MessageDef* def = find_message(msgid);
  if (!def) throw std::invalid_argument("mavlink: no definition of message " + std::to_string(msgid));
  // MAVLink 2 drops trailing zeros (at least one byte stays).
  size_t len = std::min<size_t>(payload.size(), def->length);
  while (len > 1 && payload[len - 1] == 0) --len;
  std::vector<uint8_t> out(10 + len + 2);
  out[0] = kMagicV2;
  out[1] = static_cast<uint8_t>(len);
  out[2] = out[3] = 0;  // incompat (not signed), compat flags
  out[4] = seq;
  out[5] = sysid;
  out[6] = compid;
  for (int b = 0; b < 3; ++b) out[7 + size_t(b)] = static_cast<uint8_t>((msgid >> (8 * b)) & 0xFF);
  std::copy(payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(len), out.begin() + 10);
  uint16_t crc = crc_accumulate(out.data() + 1, 9 + len, kCrcInit);
  crc = crc_accumulate(def->crc_extra, crc);
  out[10 + len] = static_cast<uint8_t>(crc & 0xFF);
  out[11 + len] = static_cast<uint8_t>(crc >> 8);
  return out;
}

void Parser::feed(const uint8_t* data, size_t n, const OnFrame& on_frame) {
  buf_.insert(buf_.end(), data, data + n);
  while (!buf_.empty() && take_one(on_frame)) {
  }
}

bool Parser::take_one(const OnFrame& on_frame) {
  auto drop = [&](size_t k) { buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(k)); };
  // Up to the next magic byte is not a frame.
  const auto magic = std::find_if(buf_.begin(), buf_.end(), [](uint8_t b) { return b == kMagicV2 || b == kMagicV1; });
  if (magic != buf_.begin()) {
    const size_t k = static_cast<size_t>(magic - buf_.begin());
    counts_.skipped_bytes += k;
    drop(k);
    return !buf_.empty();
  }
  const bool v2 = buf_[0] == kMagicV2;
  const size_t header = v2 ? 10 : 6;
  if (buf_.size() < header) return false;
  const size_t len = buf_[1];
  const bool is_signed = v2 && (buf_[2] & kIncompatSigned);
  const size_t total = header + len + 2 + (is_signed ? 13 : 0);
  if (buf_.size() < total) return false;
  Frame f;
  f.v1 = !v2;
  f.seq = v2 ? buf_[4] : buf_[2];
  f.sysid = v2 ? buf_[5] : buf_[3];
  f.compid = v2 ? buf_[6] : buf_[4];
  f.msgid = v2 ? uint32_t(buf_[7]) | uint32_t(buf_[8]) << 8 | uint32_t(buf_[9]) << 16 : buf_[5];
  const MessageDef* def = find_message(f.msgid);
  if (!def) {
    // Its checksum cannot be checked without its CRC_EXTRA, so it may be no
    // frame at all: a stray magic byte whose "length" spans good frames.
    // Stepping one byte on (not over its length) loses none of them; a real
    // frame of an unknown message is then read past as bytes.
    ++counts_.unknown;
    drop(1);
    return true;
  }
  uint16_t crc = crc_accumulate(buf_.data() + 1, header - 1 + len, kCrcInit);
  crc = crc_accumulate(def->crc_extra, crc);
  const uint16_t sent = uint16_t(buf_[header + len]) | uint16_t(buf_[header + len + 1]) << 8;
  if (crc != sent) {
    // Not a frame after all (or a damaged one): look for the next magic byte
    // inside it rather than throwing away what may be a good frame.
    ++counts_.bad_checksum;
    drop(1);
    return true;
  }
  f.payload.assign(buf_.begin() + static_cast<std::ptrdiff_t>(header),
                   buf_.begin() + static_cast<std::ptrdiff_t>(header + len));
  drop(total);
  ++counts_.frames;
  on_frame(f);
  return true;
}

}  // namespace kestrel::mavlink
