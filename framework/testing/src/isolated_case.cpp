// A case in a child process of its own (conformance.hpp, run_case_isolated):
// for `kestrel plugins --check`, whose user wants a verdict on a plugin they
// downloaded even when it crashes or hangs in one case.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>

#include "kestrel/testing/conformance.hpp"

namespace kestrel::testing {

namespace {

void write_all(int fd, const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

}  // namespace

CaseResult run_case_isolated(const ConformanceCase& c, ConformanceSubject& subject, double timeout_s) {
  int fds[2];
  if (::pipe(fds) != 0) return {c.point, Verdict::Fail, std::string("cannot make a pipe: ") + std::strerror(errno)};
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return {c.point, Verdict::Fail, std::string("cannot fork: ") + std::strerror(errno)};
  }
  if (pid == 0) {  // the child: the verdict's letter, then its message
    ::close(fds[0]);
    const CaseResult r = run_case(c, subject);
    write_all(fds[1], std::string(1, "PFS"[static_cast<int>(r.verdict)]) + r.message);
    ::close(fds[1]);
    ::_exit(0);  // no static destructors: the parent's state is not the child's to tear down
  }
  ::close(fds[1]);
  std::string out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n <= 0) break;  // the child closed its end: done (or dead)
    out.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (timed_out) return {c.point, Verdict::Fail, "did not finish within " + std::to_string(timeout_s) + " s"};
  if (WIFSIGNALED(status))
    return {c.point, Verdict::Fail, std::string("crashed: ") + ::strsignal(WTERMSIG(status))};
  if (out.empty()) return {c.point, Verdict::Fail, "the case's process ended without a verdict"};
  const Verdict v = out[0] == 'P' ? Verdict::Pass : out[0] == 'S' ? Verdict::Skip : Verdict::Fail;
  return {c.point, v, out.substr(1)};
}

}  // namespace kestrel::testing
