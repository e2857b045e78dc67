#pragma once
// An MCAP writer (mcap.dev/spec, major version 0), written against the spec
// because Debian packages no C++ MCAP library. Messages go into chunks,
// compressed with zstd or lz4 (the LZ4 frame format), each chunk followed by
// its message indexes; close() writes the summary section (schemas, channels,
// chunk indexes, statistics), the summary offsets and the footer.
//
// Crash safety: the file is flushed to the OS after every chunk, so a writer
// killed mid-flight leaves a file that a streaming MCAP reader reads up to the
// last complete chunk (only the summary and footer are missing).
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace kestrel::telemetry {

enum class McapCompression { None, Zstd, Lz4 };
/// "none", "zstd" or "lz4"; throws std::invalid_argument naming the value otherwise.
McapCompression parse_mcap_compression(const std::string& name);

class McapWriter {
 public:
  /// Creates (truncates) `path`. `chunk_size`: uncompressed bytes after which a chunk is closed.
  McapWriter(const std::string& path, McapCompression compression, size_t chunk_size);
  ~McapWriter();  ///< close()s
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A channel with a JSON schema and JSON messages; returns its id.
  uint16_t add_json_channel(const std::string& topic, const std::string& schema_name, const std::string& schema);
  /// One message; log times should not decrease (they are clamped to be monotonic).
  void write(uint16_t channel, uint64_t log_time_ns, const std::string& data);
  /// Ends the current chunk now (it is on disk when this returns).
  void flush_chunk();
  /// Writes the summary and footer. Further writes are ignored.
  void close();

  uint64_t message_count() const { return message_count_; }
  uint32_t chunk_count() const { return static_cast<uint32_t>(chunk_indexes_.size()); }

 private:
  struct ChunkIndex {
    uint64_t start_time, end_time, offset, length, index_length, compressed, uncompressed;
    std::map<uint16_t, uint64_t> index_offsets;
  };
  void put(const std::string& bytes);

  FILE* f_ = nullptr;
  std::string path_;
  McapCompression compression_;
  size_t chunk_size_;
  uint64_t pos_ = 0;  ///< bytes written so far
  bool closed_ = false;
  std::vector<std::string> schema_records_, channel_records_;
  uint16_t next_schema_ = 1, next_channel_ = 0;
  // The open chunk.
  std::string chunk_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;  ///< channel -> (log time, offset)
  std::vector<ChunkIndex> chunk_indexes_;
  // Statistics.
  uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
  std::map<uint16_t, uint64_t> channel_counts_;
  std::map<uint16_t, uint32_t> sequence_;
};

/// CRC-32 (IEEE 802.3, as zlib), used for chunk and summary checksums.
uint32_t crc32(const void* data, size_t n, uint32_t crc = 0);

}  // namespace kestrel::telemetry
