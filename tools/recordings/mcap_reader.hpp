#pragma once
// Reads an MCAP file (mcap.dev/spec, major version 0) record by record in
// file order: its schemas, channels and messages, chunks unpacked
// (uncompressed, zstd or lz4, as the spec names them) and their CRC checked.
// Attachments, metadata and the indexes are skipped: the messages are read
// in the order they were written, which is what a recording's time checks
// want. The file is streamed, never held whole.
#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace kestrel::recordings {

struct McapSchema {
  uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannel {
  uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
};

struct McapMessage {
  uint16_t channel_id = 0;
  uint64_t log_time = 0;   ///< ns
  const uint8_t* data = nullptr;  ///< valid until the next call
  size_t size = 0;
};

struct McapDefinitions {
  std::map<uint16_t, McapSchema> schemas;
  std::map<uint16_t, McapChannel> channels;
};

class McapReader {
 public:
  /// Opens `path` and checks its leading magic. Throws std::runtime_error
  /// naming the file.
  explicit McapReader(const std::string& path);

  /// The next message in file order; false after the data section. Throws
  /// std::runtime_error naming the file and the byte offset for a truncated
  /// or malformed file (a record that runs past the end, a file with no
  /// footer, a chunk whose CRC or size is wrong, an unknown compression).
  bool next(McapMessage* message);

  /// Every schema and channel of the file: from its summary section where it
  /// has one, else by reading it through (a fresh reader: this one stays put).
  McapDefinitions all_definitions() const;

  /// Schemas and channels met so far (all of them, once next() returned false).
  const std::map<uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<uint16_t, McapChannel>& channels() const { return channels_; }
  const std::string& path() const { return path_; }

 private:
  bool next_record(uint8_t* op, std::string* content);
  bool next_in_chunk(uint8_t* op, const char** content, uint64_t* size);
  void take_definition(uint8_t op, const char* content, uint64_t size);
  void open_chunk(const std::string& content);
  [[noreturn]] void fail(uint64_t offset, const std::string& what) const;

  std::string path_;
  std::ifstream in_;
  uint64_t file_size_ = 0, offset_ = 0;
  bool data_end_ = false;
  std::string record_;     ///< the last top-level record's content
  std::string chunk_;      ///< the open chunk's records, uncompressed
  size_t chunk_pos_ = 0;
  uint64_t chunk_offset_ = 0;  ///< file offset of the open chunk, for messages
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
};

}  // namespace kestrel::recordings
