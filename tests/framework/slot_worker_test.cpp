// The slot worker the flight loop hands odometry and mapping calls to: calls
// run in order, off the loop's thread, at the simulated time they were made;
// a throw comes back through the call's future.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <thread>
#include <vector>

#include "slot_worker.hpp"

using namespace kestrel;

TEST(SlotWorker, RunsCallsInOrderOffTheCallersThreadAtTheirTime) {
  std::vector<double> seen;  // only the worker touches it until drain()
  std::thread::id ran_on;
  {
    SlotWorker w(true);
    ASSERT_TRUE(w.threaded());
    for (int k = 0; k < 2000; ++k)
      w.post(0.01 * k, [&] {
        seen.push_back(*pinned_clock());
        ran_on = std::this_thread::get_id();
      });
    w.drain();
    ASSERT_EQ(seen.size(), 2000u);
    for (int k = 0; k < 2000; ++k) ASSERT_DOUBLE_EQ(seen[k], 0.01 * k) << "call " << k;
    EXPECT_NE(ran_on, std::this_thread::get_id());
  }
  EXPECT_EQ(pinned_clock(), nullptr) << "the caller's clock is never pinned";
}

TEST(SlotWorker, AThrowComesBackThroughItsFutureAndLaterCallsStillRun) {
  SlotWorker w(true);
  int after = 0;
  std::future<void> bad = w.post(1.0, [] { throw std::invalid_argument("bad scan"); });
  std::future<void> good = w.post(1.1, [&] { ++after; });
  EXPECT_THROW(bad.get(), std::invalid_argument);
  good.get();
  EXPECT_EQ(after, 1);
}

TEST(SlotWorker, DestructorFinishesQueuedCalls) {
  int done = 0;
  {
    SlotWorker w(true);
    for (int k = 0; k < 100; ++k) w.post(k, [&] { ++done; });
  }
  EXPECT_EQ(done, 100);
}

TEST(SlotWorker, UnthreadedRunsAtOnceOnTheCallersThread) {
  SlotWorker w(false);
  EXPECT_FALSE(w.threaded());
  std::thread::id ran_on;
  double at = -1;
  std::future<void> f = w.post(2.5, [&] {
    ran_on = std::this_thread::get_id();
    at = *pinned_clock();
  });
  EXPECT_EQ(f.wait_for(std::chrono::seconds(0)), std::future_status::ready);
  EXPECT_EQ(ran_on, std::this_thread::get_id());
  EXPECT_DOUBLE_EQ(at, 2.5);
  EXPECT_EQ(pinned_clock(), nullptr);
}

// Mapping and planning workers yield the CPU to odometry and the loop: their
// nice value is the process's plus the one asked for.
TEST(SlotWorker, ABackgroundWorkerRunsAtAHigherNiceThanItsProcess) {
  const int base = getpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid)));
  kestrel::SlotWorker background(true, 5), normal(true);
  int nice_bg = 99, nice_normal = 99;
  background.post(0.0, [&] { nice_bg = getpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid))); }).get();
  normal.post(0.0, [&] { nice_normal = getpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid))); }).get();
  EXPECT_EQ(nice_bg, std::min(19, base + 5));  // 19 is the lowest priority there is
  EXPECT_EQ(nice_normal, base);
}
