#pragma once
// MAVLink frames on a byte stream (UDP datagrams or a serial line): writing
// MAVLink 2 frames, and a parser that finds frames of either version in
// whatever arrives, resynchronising after garbage, a bad checksum or a cut.
//
// MAVLink 2 frame: 0xFD, length, incompat flags, compat flags, sequence,
// system id, component id, message id (3 bytes, little-endian), payload
// (trailing zero bytes dropped), checksum (CRC over everything after the
// magic, then the message's CRC_EXTRA), and 13 bytes of signature when the
// incompat flag 0x01 is set (skipped: Kestrel does not sign).
// MAVLink 1: 0xFE, length, sequence, system, component, message id (1
// byte), payload, checksum.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "messages.hpp"

namespace kestrel::mavlink {

constexpr uint8_t kMagicV2 = 0xFD, kMagicV1 = 0xFE;
constexpr uint8_t kIncompatSigned = 0x01;

struct Frame {
  uint32_t msgid = 0;
  uint8_t sysid = 0, compid = 0, seq = 0;
  bool v1 = false;              ///< arrived as MAVLink 1
  std::vector<uint8_t> payload; ///< as received (the reader pads it)
};

/// One MAVLink 2 frame of a known message; throws std::invalid_argument for an unknown id.
std::vector<uint8_t> encode_frame(uint32_t msgid, const std::vector<uint8_t>& payload, uint8_t sysid, uint8_t compid,
                                  uint8_t seq);

/// A typed message as a frame.
template <class M>
std::vector<uint8_t> encode(const M& m, uint8_t sysid, uint8_t compid, uint8_t seq) {
  return encode_frame(M::kId, payload_of(m), sysid, compid, seq);
}

/// The typed message in a frame, if the frame holds one.
template <class M>
std::optional<M> decode(const Frame& f) {
  if (f.msgid != M::kId) return std::nullopt;
  return message_from<M>(PayloadReader(*find_message(M::kId), f.payload));
}

class Parser {
 public:
  struct Counts {
    size_t frames = 0;        ///< good frames handed on
    size_t bad_checksum = 0;  ///< a frame-shaped run whose checksum failed (noise, a cut)
    size_t unknown = 0;       ///< frame starts of messages Kestrel does not know (stepped over)
    size_t skipped_bytes = 0; ///< bytes outside any frame
  };
  using OnFrame = std::function<void(const Frame&)>;
  /// Feeds bytes; calls on_frame for each complete good frame, in order.
  void feed(const uint8_t* data, size_t n, const OnFrame& on_frame);
  const Counts& counts() const { return counts_; }

 private:
  /// Tries to take one frame from the front of buf_: true if it consumed
  /// bytes (a frame or garbage), false if it needs more.
  bool take_one(const OnFrame& on_frame);
  std::vector<uint8_t> buf_;
  Counts counts_;
};

}  // namespace kestrel::mavlink
