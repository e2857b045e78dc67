#pragma once
// What the replay tests share: a fresh folder under the system's temp
// directory, and a `kestrel run` of a config with its output in a log.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace kestrel::replay::testing {

inline std::string tmpdir(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("kestrel-replay-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

/// `kestrel run CFG --quiet --out OUT`, everything it prints in OUT.log; its exit status.
inline int run(const std::string& cfg, const std::string& out) {
  const std::string cmd = std::string(KESTREL_CLI) + " run " + cfg + " --quiet --out " + out + " > " + out + ".log 2>&1";
  return std::system(cmd.c_str());
}

}  // namespace kestrel::replay::testing
