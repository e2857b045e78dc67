#pragma once
// Runs the kestrel CLI from a test: exit status and everything it printed.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace kestrel::testing {

struct CliResult {
  int status = -1;
  std::string output;  ///< stdout and stderr
};

inline CliResult run_cli(const std::string& args) {
  CliResult r;
  const std::string cmd = std::string(KESTREL_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int rc = pclose(p);
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return r;
}

}  // namespace kestrel::testing
