#pragma once
// MCAP's framing constants (mcap.dev/spec, major version 0), shared by the
// flight log's writer and the recordings reader (tools/recordings).
#include <cstdint>

namespace kestrel::mcap {

/// The 8 bytes a file starts and ends with.
constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr int kMagicSize = 8;

/// Record opcodes.
enum Op : uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kAttachment = 0x09, kAttachmentIndex = 0x0A, kStatistics = 0x0B,
  kMetadata = 0x0C, kMetadataIndex = 0x0D, kSummaryOffset = 0x0E, kDataEnd = 0x0F
};

}  // namespace kestrel::mcap
