// The Context's thread contract (context.hpp): a plugin's own threads call
// now() and log() while the loop ticks the clock and writes deferred lines.
// Meant for ThreadSanitizer as much as for the assertions: before issue 24
// the clock was a plain double and the log's print filter an unguarded map.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "exec_context.hpp"

using namespace kestrel;

TEST(ContextThreads, NowAndLogFromPluginThreadsWhileTheLoopTicks) {
  std::atomic<double> tick{0.0};
  const std::function<double()> clock = [&] { return tick.load(std::memory_order_relaxed); };
  ExecContext ctx("mapping/test", clock, 1, true, ".", "", nullptr);
  std::atomic<bool> stop{false};
  std::vector<std::thread> plugin_threads;
  std::atomic<int> backwards{0};
  for (int k = 0; k < 3; ++k)
    plugin_threads.emplace_back([&, k] {
      double last = 0;
      for (int i = 0; i < 2000; ++i) {
        const double t = ctx.now();
        backwards += t < last;
        last = t;
        ctx.log(LogLevel::Debug, "thread " + std::to_string(k) + " line " + std::to_string(i));
      }
    });
  std::thread loop([&] {
    for (int i = 1; !stop.load(); ++i) {
      tick.store(i * 0.005, std::memory_order_relaxed);
      ctx.flush_deferred_logs(i * 0.005);
    }
  });
  for (std::thread& th : plugin_threads) th.join();
  stop = true;
  loop.join();
  EXPECT_EQ(backwards.load(), 0) << "the clock went backwards for a reader";
}
