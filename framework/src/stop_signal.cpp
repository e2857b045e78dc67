#include "kestrel/stop_signal.hpp"

#include <atomic>
#include <csignal>

namespace kestrel {
namespace {

volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_count = 0;

extern "C" void on_stop(int sig) {
  // async-signal-safe: stores, nothing else
  if (g_signal == 0) g_signal = sig;
  g_count = g_count + 1;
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

int stop_signal_count() { return g_count; }

void reset_stop_signal() {
  g_signal = 0;
  g_count = 0;
}

}  // namespace kestrel
