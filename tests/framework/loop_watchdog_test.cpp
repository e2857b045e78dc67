// The flight loop's watchdog (loop_watchdog.hpp): quiet while the loop
// beats, calls back once naming the call the loop hung in, never without a
// thread when disabled.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "loop_watchdog.hpp"

using namespace kestrel;
using namespace std::chrono_literals;

TEST(LoopWatchdog, QuietWhileTheLoopBeats) {
  std::atomic<int> calls{0};
  LoopWatchdog w(0.2, [&](const char*, double) { ++calls; });
  for (int k = 0; k < 30; ++k) {  // 0.6 s of a loop stepping every 20 ms
    w.beat("loop");
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(calls.load(), 0);
  EXPECT_FALSE(w.tripped());
}

TEST(LoopWatchdog, AHungCallIsNamedOnceAndOnlyOnce) {
  std::atomic<int> calls{0};
  std::string where;
  double stalled = 0;
  LoopWatchdog w(0.1, [&](const char* at, double s) {
    where = at;
    stalled = s;
    ++calls;
  });
  w.beat("control");
  // Waits for the trip itself rather than a fixed time: the machine may be slow.
  for (int k = 0; k < 500 && !w.tripped(); ++k) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(w.tripped());
  std::this_thread::sleep_for(300ms);  // longer than two more timeouts
  EXPECT_EQ(calls.load(), 1);
  EXPECT_EQ(where, "control");
  EXPECT_GE(stalled, 0.1);
}

TEST(LoopWatchdog, ZeroTimeoutIsNoWatchdog) {
  std::atomic<int> calls{0};
  {
    LoopWatchdog w(0.0, [&](const char*, double) { ++calls; });
    std::this_thread::sleep_for(50ms);
    EXPECT_FALSE(w.tripped());
  }
  EXPECT_EQ(calls.load(), 0);
}

// On a simulated clock a loaded machine slows the steps: the stall the
// watchdog allows grows with the slowest recent step (kStallSteps of it),
// never below the timeout, and a hang after slow steps still trips. No
// timing is asserted, only what the beats imply.
TEST(LoopWatchdog, OnASimulatedClockTheAllowanceFollowsTheSteps) {
  std::atomic<int> calls{0};
  LoopWatchdog w(0.05, [&](const char*, double) { ++calls; }, /*scale_with_steps=*/true);
  EXPECT_DOUBLE_EQ(w.allowed_s(), 0.05);
  for (int k = 0; k < 20; ++k) {  // steps of at least 10 ms: 20 of them at least 0.2 s
    w.beat(LoopWatchdog::kLoop);
    w.beat("mapping");  // a slot call inside the step does not count as a step
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_GE(w.allowed_s(), LoopWatchdog::kStallSteps * 0.009);
  w.beat("control");
  for (int k = 0; k < 1000 && !w.tripped(); ++k) std::this_thread::sleep_for(10ms);
  EXPECT_TRUE(w.tripped());
  EXPECT_EQ(calls.load(), 1);
}

// On the real-time clock the timeout alone holds, however slow the steps.
TEST(LoopWatchdog, OnTheRealTimeClockTheTimeoutAloneHolds) {
  LoopWatchdog w(0.05, [](const char*, double) {});
  for (int k = 0; k < 3; ++k) {
    w.beat(LoopWatchdog::kLoop);
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_DOUBLE_EQ(w.allowed_s(), 0.05);
}
