#pragma once
// Streams the sweeps of a flight recording's scans.bin (format in
// docs/flight-recording.md) one at a time: a 2-minute recording of full
// 128 x 1024 sweeps is gigabytes in memory, which kestrel::read_scans() holds
// all at once.
#include <cstdio>
#include <memory>
#include <string>

#include "kestrel/types.hpp"

namespace kestrel::scanio {

class RecordingScanReader {
 public:
  /// Throws std::runtime_error if the file cannot be opened.
  explicit RecordingScanReader(const std::string& path);
  /// The next sweep; false at the end (a record torn by a crash also ends it).
  /// Throws std::runtime_error naming the file and byte offset for a corrupt record.
  bool next(Scan* scan);

 private:
  std::string path_;
  std::unique_ptr<FILE, int (*)(FILE*)> f_;
};

}  // namespace kestrel::scanio
