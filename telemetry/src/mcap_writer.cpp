#include "kestrel/telemetry/mcap_writer.hpp"

#include "kestrel/telemetry/mcap_format.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <stdexcept>

namespace kestrel::telemetry {
namespace {

using namespace kestrel::mcap;  // kMagic and the opcodes

// Little-endian serialization of the spec's field types.
template <class T>
void le(std::string& b, T v) {
  for (size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xff));
}
void str(std::string& b, const std::string& s) {
  le<uint32_t>(b, static_cast<uint32_t>(s.size()));
  b += s;
}
std::string record(uint8_t op, const std::string& content) {
  std::string r;
  r.reserve(9 + content.size());
  r.push_back(static_cast<char>(op));
  le<uint64_t>(r, content.size());
  r += content;
  return r;
}

std::string compress(McapCompression c, const std::string& in) {
  if (c == McapCompression::Zstd) {
    std::string out(ZSTD_compressBound(in.size()), '\0');
    const size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    out.resize(n);
    return out;
  }
  if (c == McapCompression::Lz4) {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = in.size();
    std::string out(LZ4F_compressFrameBound(in.size(), &prefs), '\0');
    const size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
    if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
    out.resize(n);
    return out;
  }
  return in;
}

const char* compression_name(McapCompression c) {
  return c == McapCompression::Zstd ? "zstd" : c == McapCompression::Lz4 ? "lz4" : "";
}

}  // namespace

uint32_t crc32(const void* data, size_t n, uint32_t crc) {
  // zlib's: the same CRC-32 (IEEE, reflected), several bytes per step.
  return static_cast<uint32_t>(::crc32_z(crc, static_cast<const Bytef*>(data), n));
}

McapCompression parse_mcap_compression(const std::string& name) {
  if (name == "zstd") return McapCompression::Zstd;
  if (name == "lz4") return McapCompression::Lz4;
  if (name == "none") return McapCompression::None;
  throw std::invalid_argument("MCAP compression must be zstd, lz4 or none, got '" + name + "'");
}

McapWriter::McapWriter(const std::string& path, McapCompression compression, size_t chunk_size)
    : path_(path), compression_(compression), chunk_size_(std::max<size_t>(chunk_size, 1024)) {
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) throw std::runtime_error("cannot create MCAP file '" + path + "'");
  put(std::string(kMagic, 8));
  std::string h;
  str(h, "");  // no well-known profile: JSON messages with JSON schemas
  str(h, "kestrel");
  put(record(kHeader, h));
  std::fflush(f_);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; the file ends at its last complete chunk.
  }
  if (f_) std::fclose(f_);
}

void McapWriter::put(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size())
    throw std::runtime_error("cannot write MCAP file '" + path_ + "' (disk full?)");
  pos_ += bytes.size();
}

uint16_t McapWriter::add_json_channel(const std::string& topic, const std::string& schema_name,
                                      const std::string& schema) {
  const uint16_t sid = next_schema_++;
  std::string s;
  le<uint16_t>(s, sid);
  str(s, schema_name);
  str(s, "jsonschema");
  str(s, schema);
  const uint16_t cid = next_channel_++;
  std::string c;
  le<uint16_t>(c, cid);
  le<uint16_t>(c, sid);
  str(c, topic);
  str(c, "json");
  le<uint32_t>(c, 0);  // empty metadata map
  schema_records_.push_back(record(kSchema, s));
  channel_records_.push_back(record(kChannel, c));
  // In the data section, before any chunk that uses them, so that a streamed
  // (or truncated) file can be decoded without its summary.
  put(schema_records_.back());
  put(channel_records_.back());
  std::fflush(f_);
  return cid;
}

void McapWriter::write(uint16_t channel, uint64_t log_time_ns, const std::string& data) {
  if (closed_) return;
  if (channel >= next_channel_) throw std::invalid_argument("MCAP: unknown channel id " + std::to_string(channel));
  log_time_ns = std::max(log_time_ns, last_time_);
  if (message_count_ == 0) first_time_ = log_time_ns;
  last_time_ = log_time_ns;
  if (chunk_.empty()) chunk_start_ = log_time_ns;
  chunk_end_ = log_time_ns;
  std::string m;
  m.reserve(22 + data.size());
  le<uint16_t>(m, channel);
  le<uint32_t>(m, sequence_[channel]++);
  le<uint64_t>(m, log_time_ns);
  le<uint64_t>(m, log_time_ns);  // publish time: the executive's clock is the only one
  m += data;
  chunk_index_[channel].push_back({log_time_ns, chunk_.size()});
  chunk_ += record(kMessage, m);
  ++message_count_;
  ++channel_counts_[channel];
  if (chunk_.size() >= chunk_size_) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (closed_ || chunk_.empty()) return;
  const std::string packed = compress(compression_, chunk_);
  std::string c;
  le<uint64_t>(c, chunk_start_);
  le<uint64_t>(c, chunk_end_);
  le<uint64_t>(c, chunk_.size());
  le<uint32_t>(c, crc32(chunk_.data(), chunk_.size()));
  str(c, compression_name(compression_));
  le<uint64_t>(c, packed.size());
  c += packed;
  ChunkIndex ci{chunk_start_, chunk_end_, pos_, 0, 0, packed.size(), chunk_.size(), {}};
  const std::string rec = record(kChunk, c);
  ci.length = rec.size();
  put(rec);
  const uint64_t index_start = pos_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string mi;
    le<uint16_t>(mi, channel);
    le<uint32_t>(mi, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      le<uint64_t>(mi, t);
      le<uint64_t>(mi, off);
    }
    ci.index_offsets[channel] = pos_;
    put(record(kMessageIndex, mi));
  }
  ci.index_length = pos_ - index_start;
  chunk_indexes_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  std::fflush(f_);  // the chunk is complete on disk: a crash from here on keeps it
}

void McapWriter::close() {
  if (closed_ || !f_) return;
  flush_chunk();
  closed_ = true;
  std::string de;
  le<uint32_t>(de, 0);  // no data-section CRC
  put(record(kDataEnd, de));

  const uint64_t summary_start = pos_;
  std::string summary;
  std::vector<std::pair<uint8_t, std::pair<uint64_t, uint64_t>>> groups;  // opcode -> (start, length)
  auto group = [&](uint8_t op, const std::vector<std::string>& recs) {
    if (recs.empty()) return;
    const uint64_t start = summary_start + summary.size();
    for (const auto& r : recs) summary += r;
    groups.push_back({op, {start, summary_start + summary.size() - start}});
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  std::vector<std::string> cis;
  for (const ChunkIndex& ci : chunk_indexes_) {
    std::string r;
    le<uint64_t>(r, ci.start_time);
    le<uint64_t>(r, ci.end_time);
    le<uint64_t>(r, ci.offset);
    le<uint64_t>(r, ci.length);
    le<uint32_t>(r, static_cast<uint32_t>(ci.index_offsets.size() * 10));
    for (const auto& [ch, off] : ci.index_offsets) {
      le<uint16_t>(r, ch);
      le<uint64_t>(r, off);
    }
    le<uint64_t>(r, ci.index_length);
    str(r, compression_name(compression_));
    le<uint64_t>(r, ci.compressed);
    le<uint64_t>(r, ci.uncompressed);
    cis.push_back(record(kChunkIndex, r));
  }
  group(kChunkIndex, cis);
  std::string st;
  le<uint64_t>(st, message_count_);
  le<uint16_t>(st, static_cast<uint16_t>(schema_records_.size()));
  le<uint32_t>(st, static_cast<uint32_t>(channel_records_.size()));
  le<uint32_t>(st, 0);  // attachments
  le<uint32_t>(st, 0);  // metadata
  le<uint32_t>(st, static_cast<uint32_t>(chunk_indexes_.size()));
  le<uint64_t>(st, message_count_ ? first_time_ : 0);
  le<uint64_t>(st, message_count_ ? last_time_ : 0);
  le<uint32_t>(st, static_cast<uint32_t>(channel_counts_.size() * 10));
  for (const auto& [ch, n] : channel_counts_) {
    le<uint16_t>(st, ch);
    le<uint64_t>(st, n);
  }
  group(kStatistics, {record(kStatistics, st)});

  const uint64_t offsets_start = summary_start + summary.size();
  for (const auto& [op, range] : groups) {
    std::string so;
    so.push_back(static_cast<char>(op));
    le<uint64_t>(so, range.first);
    le<uint64_t>(so, range.second);
    summary += record(kSummaryOffset, so);
  }
  // Footer: the CRC covers the summary, the offsets and the footer up to its CRC field.
  std::string footer;
  footer.push_back(static_cast<char>(kFooter));
  le<uint64_t>(footer, 20);
  le<uint64_t>(footer, summary_start);
  le<uint64_t>(footer, offsets_start);
  uint32_t crc = crc32(summary.data(), summary.size());
  crc = crc32(footer.data(), footer.size(), crc);
  le<uint32_t>(footer, crc);
  put(summary);
  put(footer);
  put(std::string(kMagic, 8));
  std::fclose(f_);
  f_ = nullptr;
}

}  // namespace kestrel::telemetry
