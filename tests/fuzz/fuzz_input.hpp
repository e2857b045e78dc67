#pragma once
// What the fuzz targets share: a scratch folder of this process for the
// readers that take a path, the split of one input into several files or
// messages, and the check that a rejection is a clear error.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace kestrel::fuzz {

/// /dev/shm/kestrel-fuzz-<pid> (memory, not the disk: the input is written
/// once per execution), or under the temp folder where there is no /dev/shm.
inline const std::string& scratch_dir() {
  // Never destroyed: the exit handler that removes the folder runs after
  // the destructors of statics made before it was registered.
  static const std::string* dir = [] {
    const std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    const std::filesystem::path d = base / ("kestrel-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return new std::string(d.string());
  }();
  // Removed when the fuzzer exits normally; a crash leaves it for the reproduction.
  static const bool cleanup = std::atexit([] { std::filesystem::remove_all(*dir); }) == 0;
  (void)cleanup;
  return *dir;
}

/// Writes bytes to scratch_dir()/name and returns the path.
inline std::string write_scratch(const std::string& name, std::string_view bytes) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

/// The separator between the parts of an input that holds several files or
/// messages (the seeds under tests/fuzz use it; so does the dictionary).
constexpr std::string_view kPartSeparator = "\n~~~\n";

inline std::vector<std::string_view> split_parts(const uint8_t* data, size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> parts;
  for (size_t at = 0;;) {
    const size_t next = all.find(kPartSeparator, at);
    parts.push_back(all.substr(at, next == std::string_view::npos ? std::string_view::npos : next - at));
    if (next == std::string_view::npos) return parts;
    at = next + kPartSeparator.size();
  }
}

/// A rejection must say what is wrong and, for a file, which file: an empty
/// message or one without `must_name` is a finding, reported as a crash.
inline void require_clear(const std::exception& e, std::string_view must_name) {
  const std::string_view what = e.what();
  if (!what.empty() && what.find(must_name) != std::string_view::npos) return;
  std::fprintf(stderr, "unclear rejection (does not name '%.*s'): '%s'\n", static_cast<int>(must_name.size()),
               must_name.data(), e.what());
  std::abort();
}

}  // namespace kestrel::fuzz
