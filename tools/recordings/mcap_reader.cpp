#include "mcap_reader.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cstring>
#include <memory>
#include <stdexcept>

#include "kestrel/telemetry/mcap_format.hpp"

namespace kestrel::recordings {
namespace {

using namespace kestrel::mcap;

// Little-endian fields of a record's content, bounds checked.
struct Fields {
  const char* p;
  uint64_t n, pos = 0;
  template <class T>
  T le() {
    need(sizeof(T));
    uint64_t v = 0;
    for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<uint64_t>(static_cast<uint8_t>(p[pos + i])) << (8 * i);
    pos += sizeof(T);
    return static_cast<T>(v);
  }
  std::string str() {
    const uint32_t len = le<uint32_t>();
    need(len);
    std::string s(p + pos, len);
    pos += len;
    return s;
  }
  void skip(uint64_t len) {
    need(len);
    pos += len;
  }
  void need(uint64_t len) const {
    if (len > n - pos) throw std::length_error("a field runs past its record's end");
  }
};

std::string decompress(const std::string& compression, const char* data, uint64_t size, uint64_t expected) {
  std::string out(expected, '\0');
  if (compression == "zstd") {
    const size_t got = ZSTD_decompress(out.data(), out.size(), data, size);
    if (ZSTD_isError(got)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(got));
    if (got != expected) throw std::runtime_error("zstd gave " + std::to_string(got) + " bytes");
    return out;
  }
  if (compression == "lz4") {
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) throw std::runtime_error("lz4: no context");
    const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(raw, LZ4F_freeDecompressionContext);
    size_t in_pos = 0, out_pos = 0;
    while (in_pos < size) {
      size_t in_n = size - in_pos, out_n = out.size() - out_pos;
      const size_t r = LZ4F_decompress(ctx.get(), out.data() + out_pos, &out_n, data + in_pos, &in_n, nullptr);
      if (LZ4F_isError(r)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(r));
      in_pos += in_n;
      out_pos += out_n;
      if (r == 0) break;  // frame complete
      if (in_n == 0 && out_n == 0) throw std::runtime_error("lz4: the frame is cut short");
    }
    if (out_pos != expected) throw std::runtime_error("lz4 gave " + std::to_string(out_pos) + " bytes");
    return out;
  }
  throw std::runtime_error("chunk compression '" + compression + "' is not supported (only none, zstd and lz4)");
}

}  // namespace

McapReader::McapReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw std::runtime_error("cannot open MCAP file '" + path + "'");
  in_.seekg(0, std::ios::end);
  file_size_ = static_cast<uint64_t>(in_.tellg());
  in_.seekg(0);
  char magic[kMagicSize] = {};
  in_.read(magic, kMagicSize);
  if (!in_ || std::memcmp(magic, kMagic, kMagicSize) != 0)
    throw std::runtime_error("'" + path + "' is not an MCAP file (no magic \\x89MCAP0\\r\\n)");
  offset_ = kMagicSize;
}

void McapReader::fail(uint64_t offset, const std::string& what) const {
  throw std::runtime_error("MCAP file '" + path_ + "', byte " + std::to_string(offset) + ": " + what);
}

bool McapReader::next_record(uint8_t* op, std::string* content) {
  if (offset_ == file_size_) fail(offset_, "the file ends without its footer: it is truncated");
  char head[9];
  in_.read(head, 9);
  if (!in_) fail(offset_, "truncated: the file ends inside a record's opcode and length");
  *op = static_cast<uint8_t>(head[0]);
  uint64_t len = 0;
  for (int i = 0; i < 8; ++i) len |= static_cast<uint64_t>(static_cast<uint8_t>(head[1 + i])) << (8 * i);
  if (len > file_size_ - offset_ - 9)
    fail(offset_, "truncated: record (opcode " + std::to_string(*op) + ") needs " + std::to_string(len) +
                      " bytes, the file has " + std::to_string(file_size_ - offset_ - 9) + " left");
  content->resize(len);
  in_.read(content->data(), static_cast<std::streamsize>(len));
  if (!in_) fail(offset_, "cannot read the record");
  offset_ += 9 + len;
  return true;
}

void McapReader::take_definition(uint8_t op, const char* content, uint64_t size) {
  Fields f{content, size};
  if (op == kSchema) {
    McapSchema s;
    s.id = f.le<uint16_t>();
    s.name = f.str();
    s.encoding = f.str();
    s.data = f.str();
    schemas_[s.id] = s;
  } else if (op == kChannel) {
    McapChannel c;
    c.id = f.le<uint16_t>();
    c.schema_id = f.le<uint16_t>();
    c.topic = f.str();
    c.message_encoding = f.str();
    channels_[c.id] = c;  // the metadata map that follows is not needed
  }
}

void McapReader::open_chunk(const std::string& content) {
  Fields f{content.data(), content.size()};
  f.le<uint64_t>();  // message start time
  f.le<uint64_t>();  // message end time
  const uint64_t uncompressed_size = f.le<uint64_t>();
  const uint32_t crc = f.le<uint32_t>();
  const std::string compression = f.str();
  const uint64_t records = f.le<uint64_t>();
  f.need(records);
  if (compression.empty()) chunk_.assign(content.data() + f.pos, records);
  else chunk_ = decompress(compression, content.data() + f.pos, records, uncompressed_size);
  if (chunk_.size() != uncompressed_size)
    throw std::runtime_error("the chunk holds " + std::to_string(chunk_.size()) + " bytes, its header says " +
                             std::to_string(uncompressed_size));
  // A CRC of 0 means none was computed (the spec's rule).
  if (crc != 0 && static_cast<uint32_t>(::crc32_z(0, reinterpret_cast<const Bytef*>(chunk_.data()), chunk_.size())) != crc)
    throw std::runtime_error("the chunk's CRC does not match its records");
  chunk_pos_ = 0;
}

bool McapReader::next_in_chunk(uint8_t* op, const char** content, uint64_t* size) {
  if (chunk_pos_ >= chunk_.size()) return false;
  if (chunk_.size() - chunk_pos_ < 9) fail(chunk_offset_, "a record inside the chunk is cut short");
  *op = static_cast<uint8_t>(chunk_[chunk_pos_]);
  uint64_t len = 0;
  for (int i = 0; i < 8; ++i) len |= static_cast<uint64_t>(static_cast<uint8_t>(chunk_[chunk_pos_ + 1 + i])) << (8 * i);
  if (len > chunk_.size() - chunk_pos_ - 9) fail(chunk_offset_, "a record inside the chunk runs past its end");
  *content = chunk_.data() + chunk_pos_ + 9;
  *size = len;
  chunk_pos_ += 9 + len;
  return true;
}

bool McapReader::next(McapMessage* m) {
  for (;;) {
    uint8_t op = 0;
    const char* content = nullptr;
    uint64_t size = 0;
    uint64_t at = chunk_offset_;
    if (!next_in_chunk(&op, &content, &size)) {
      if (data_end_) return false;
      at = offset_;
      next_record(&op, &record_);
      if (op == kDataEnd || op == kFooter) {
        data_end_ = true;  // the summary that may follow holds no messages
        chunk_.clear();
        return false;
      }
      if (op == kChunk) {
        chunk_offset_ = at;
        try {
          open_chunk(record_);
        } catch (const std::exception& e) {
          fail(at, e.what());
        }
        continue;
      }
      content = record_.data();
      size = record_.size();
    }
    try {
      if (op == kSchema || op == kChannel) {
        take_definition(op, content, size);
      } else if (op == kMessage) {
        Fields f{content, size};
        m->channel_id = f.le<uint16_t>();
        f.le<uint32_t>();  // sequence
        m->log_time = f.le<uint64_t>();
        f.le<uint64_t>();  // publish time
        if (!channels_.count(m->channel_id))
          throw std::runtime_error("a message on channel " + std::to_string(m->channel_id) + ", which no Channel record defined before it");
        m->data = reinterpret_cast<const uint8_t*>(content + f.pos);
        m->size = size - f.pos;
        return true;
      }
    } catch (const std::length_error& e) {
      fail(at, std::string("malformed record: ") + e.what());
    } catch (const std::runtime_error& e) {
      fail(at, e.what());
    }
  }
}

McapDefinitions McapReader::all_definitions() const {
  McapReader r(path_);
  // The footer: opcode, length 20, summary start, summary offset start, CRC, then the magic.
  constexpr uint64_t kFooter = 1 + 8 + 20;
  uint64_t summary_start = 0;
  if (file_size_ >= 2 * kMagicSize + kFooter) {
    std::string tail(kFooter, '\0');
    r.in_.seekg(static_cast<std::streamoff>(file_size_ - kMagicSize - kFooter));
    r.in_.read(tail.data(), kFooter);
    if (r.in_ && static_cast<uint8_t>(tail[0]) == mcap::kFooter) {
      Fields f{tail.data() + 9, 20};
      summary_start = f.le<uint64_t>();
    }
  }
  if (summary_start > 0 && summary_start < file_size_) {
    r.in_.clear();
    r.in_.seekg(static_cast<std::streamoff>(summary_start));
    r.offset_ = summary_start;
    uint8_t op = 0;
    while (r.next_record(&op, &r.record_) && op != mcap::kFooter) {
      try {
        r.take_definition(op, r.record_.data(), r.record_.size());
      } catch (const std::length_error& e) {
        r.fail(r.offset_, std::string("malformed summary record: ") + e.what());
      }
    }
  } else {
    r.in_.clear();
    r.in_.seekg(kMagicSize);
    McapMessage m;
    while (r.next(&m)) {
    }
  }
  return {r.schemas_, r.channels_};
}

}  // namespace kestrel::recordings
