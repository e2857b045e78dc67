#include "kestrel/stop_signal.hpp"

#include <atomic>
#include <csignal>

namespace kestrel {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop(int sig) {
  if (g_signal == 0) g_signal = sig;  // async-signal-safe: a store, nothing else
}

}  // namespace

void install_stop_handlers() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // a signal must not fail the recorder's writes
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int pending_stop_signal() { return g_signal; }

void reset_stop_signal() { g_signal = 0; }

}  // namespace kestrel
