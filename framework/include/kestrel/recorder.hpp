#pragma once
// The flight recorder. Every channel, time-stamped, in two append-only files
// (the format is documented in docs/flight-recording.md):
//   flight.jsonl  one JSON object per line: {"t": <s>, "ch": "<channel>", ...fields}
//   scans.bin     LiDAR sweeps, binary (see below)
//   timing.jsonl  measured compute times (the only part that varies run to run)
// Data is flushed to the OS at least every flush_period of wall time, so a
// crash, SIGKILL or Ctrl-C loses at most that much. Writes never throw: a
// full disk is reported once and recording continues best-effort.
// The files are written by the recorder's own thread: the control loop only
// appends to memory, so a slow disk (an SD card on the vehicle, a busy shared
// disk) never stalls a control step.
#include <array>
#include <atomic>
#include <chrono>
#include <initializer_list>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "kestrel/context.hpp"
#include "kestrel/record.hpp"
#include "kestrel/types.hpp"

namespace kestrel {

/// scans.bin: a sequence of records, each
///   char magic[4] = "KSCN"; uint32 version = 1; uint64 seq; double stamp; double period;
///   uint32 count; then count points of
///   int16 x, y, z  (units of 2 mm, LiDAR frame)   uint16 time (units of 2 us since stamp)
///   uint8 intensity  uint8 ring  uint16 column
/// Compact on purpose: an OS0-128 sweep is 1.5 MB instead of 3 MB.
constexpr double kScanPosUnit = 0.002;
constexpr double kScanTimeUnit = 2e-6;

class Recorder {
 public:
  /// Creates `dir` if needed and truncates the files. `nice`: the writer
  /// thread's nice increment (it only needs to keep up on average: what it
  /// has not written yet waits in memory, and flush() waits for it).
  Recorder(const std::string& dir, double flush_period_s, int scan_decimation, int nice = 0);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// One message on `channel` at time t.
  void write(const std::string& channel, double t, const Json& fields);
  /// Measured compute times go to timing.jsonl, apart from flight.jsonl, so
  /// that flight.jsonl is bit-for-bit identical for a seed.
  void write_timing(const std::string& channel, double t, const Json& fields);
  /// As write(), from `layout.numbers()` numbers and `layout.texts()` texts,
  /// each in field order (NaN and infinities are written as null). The line
  /// is made on the recorder's thread: this is what the control loop writes
  /// (record.hpp). `layout` must outlive the recorder (a static).
  void write_record(const RecordLayout& layout, double t, std::initializer_list<double> numbers,
                    std::initializer_list<std::string_view> texts = {});
  /// The thread whose write() and write_timing() calls are counted (the
  /// control loop's): it should make none. write_later() makes its JSON on
  /// the recorder's thread and is not counted.
  void watch_thread(std::thread::id id) { watched_.store(id, std::memory_order_relaxed); }
  /// How many records the watched thread made as JSON.
  uint64_t json_records_on_watched_thread() const { return json_on_watched_.load(); }
  /// As write(), but the fields are made on the recorder's thread (a large
  /// record, the obstacle map): `fields` must only read what it captured.
  void write_later(const std::string& channel, double t, std::function<Json()> fields);
  /// One sweep (every scan_decimation-th one is kept; 0 keeps none). The
  /// pointer form encodes it on the recorder's thread.
  void write_scan(const Scan& scan);
  void write_scan(ScanPtr scan);
  /// Returns once everything written so far is in the files and flushed to the OS.
  void flush();
  const std::string& dir() const { return dir_; }

 private:
  /// Bytes ready to write, then (if set) a line still to be made.
  struct Chunk {
    std::string bytes;
    std::function<std::string()> later;
    const RecordLayout* layout = nullptr;  ///< a plain record, then (write_record)
    double t = 0;
    std::array<double, kMaxRecordNumbers> numbers{};
    RecordTexts texts;
  };
  struct Pending {
    std::vector<Chunk> jsonl;
    std::vector<ScanPtr> scans;
    std::string timing;
    bool empty() const { return jsonl.empty() && scans.empty() && timing.empty(); }
    void clear();  ///< keeps the capacity
  };
  void writer();
  bool keeps_next_scan();  ///< counts the scan against scan_decimation
  /// Writes `p` to the files and flushes them (on the writer's thread).
  void write_out(Pending& p);

  std::string dir_;
  FILE* jsonl_ = nullptr;
  FILE* scans_ = nullptr;
  FILE* timing_ = nullptr;
  double flush_period_;
  int decimation_;
  uint64_t scan_count_ = 0;  ///< the loop's thread only
  bool warned_ = false;      ///< the writer's

  std::mutex mu_;  ///< guards pending_, stop_ and the flush tickets; the FILEs are the writer's
  std::condition_variable wake_, flushed_;
  Pending pending_;
  /// The writer's: what it last wrote, emptied, handed back to the loop at
  /// the next swap, so that the loop's queue keeps its grown capacity.
  Pending spare_;
  std::atomic<std::thread::id> watched_{};  ///< set once the loop starts, read by every writer
  std::atomic<uint64_t> json_on_watched_{0};
  bool stop_ = false;
  uint64_t flush_asked_ = 0, flush_done_ = 0;
  std::thread thread_;
};

/// Reads scans.bin one sweep at a time: a 2-minute recording of full
/// 128 x 1024 sweeps is gigabytes in memory, which read_scans() holds at once.
class ScanRecordReader {
 public:
  /// Throws std::runtime_error if the file cannot be opened.
  explicit ScanRecordReader(const std::string& path);
  /// The next sweep; false at the end. A truncated last record (a crash
  /// mid-write) also ends it, without allocating for the points it claims.
  /// Throws std::runtime_error naming the file and byte offset for a corrupt record.
  bool next(Scan* scan);

 private:
  std::string path_;
  std::unique_ptr<FILE, int (*)(FILE*)> f_;
  uint64_t size_ = 0;  ///< the file's bytes when opened
};

/// Reads scans.bin back (for the replay hardware and tools), as ScanRecordReader.
std::vector<Scan> read_scans(const std::string& path);

}  // namespace kestrel
