// The plugins' thread pool (kestrel/worker_pool.hpp): every item runs exactly
// once per job, on the caller and the helpers; a throw comes back to the
// caller; helpers inherit the nice value of the thread that first used them.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "kestrel/worker_pool.hpp"
#include "slot_worker.hpp"

using namespace kestrel;

namespace {
int my_nice() { return getpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid))); }
}  // namespace

TEST(WorkerPool, RunsEveryItemOnceInEveryJob) {
  WorkerPool pool(2);
  for (int job = 0; job < 300; ++job) {  // many short jobs: helpers join late or not at all
    const int n = 1 + job % 37;
    std::vector<std::atomic<int>> hits(static_cast<size_t>(n));
    pool.parallel_for(n, [&](int i, int thread) {
      ASSERT_GE(thread, 0);
      ASSERT_LT(thread, 2);
      hits[static_cast<size_t>(i)].fetch_add(1);
    });
    for (int i = 0; i < n; ++i) ASSERT_EQ(hits[static_cast<size_t>(i)].load(), 1) << "job " << job << " item " << i;
  }
}

TEST(WorkerPool, UsesItsHelperThreadsAndTheCaller) {
  WorkerPool pool(3);
  std::mutex mu;
  std::condition_variable all_in;
  std::set<std::thread::id> ran_on;
  std::set<int> thread_slots;
  // Each item waits until three different threads hold one: the job can only
  // finish if the caller and both helpers run items at the same time.
  pool.parallel_for(3, [&](int, int thread) {
    std::unique_lock<std::mutex> lock(mu);
    ran_on.insert(std::this_thread::get_id());
    thread_slots.insert(thread);
    all_in.notify_all();
    ASSERT_TRUE(all_in.wait_for(lock, std::chrono::seconds(20), [&] { return ran_on.size() == 3; }))
        << "the items did not run on three threads at once";
  });
  EXPECT_EQ(thread_slots, (std::set<int>{0, 1, 2}));
  EXPECT_TRUE(ran_on.count(std::this_thread::get_id()));  // the caller works too
}

// Two jobs on one pool would share its item counter and mix their items:
// the second caller gets a clear error instead (a missing wait for an
// asynchronous job is the usual cause).
TEST(WorkerPool, RefusesASecondJobWhileOneRuns) {
  for (int threads : {1, 2}) {
    WorkerPool pool(threads);
    std::promise<void> inside, release;
    std::shared_future<void> released = release.get_future().share();
    std::thread first([&] {
      pool.parallel_for(2, [&](int i, int) {
        if (i == 0) {
          inside.set_value();
          released.wait();
        }
      });
    });
    inside.get_future().wait();  // the first job holds the pool now
    EXPECT_THROW(pool.parallel_for(2, [](int, int) {}), std::logic_error) << threads << " threads";
    EXPECT_THROW(pool.parallel_for(1, [](int, int) {}), std::logic_error) << threads << " threads";
    release.set_value();
    first.join();
    std::atomic<int> ran{0};
    pool.parallel_for(3, [&](int, int) { ran.fetch_add(1); });  // free again once the first job returned
    EXPECT_EQ(ran.load(), 3);
  }
  WorkerPool pool(2);  // from inside an item too
  std::atomic<int> refused{0};
  pool.parallel_for(2, [&](int, int) {
    try {
      pool.parallel_for(2, [](int, int) {});
    } catch (const std::logic_error&) {
      refused.fetch_add(1);
    }
  });
  EXPECT_EQ(refused.load(), 2);
}

TEST(WorkerPool, OneThreadRunsInlineInOrder) {
  WorkerPool pool(1);
  std::vector<int> order;
  const std::thread::id caller = std::this_thread::get_id();
  pool.parallel_for(5, [&](int i, int thread) {
    EXPECT_EQ(thread, 0);
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
  pool.parallel_for(0, [&](int, int) { ADD_FAILURE() << "no items, no calls"; });
}

TEST(WorkerPool, RethrowsTheFirstErrorAfterEveryItemRan) {
  WorkerPool pool(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.parallel_for(64,
                                 [&](int i, int) {
                                   ran.fetch_add(1);
                                   if (i % 10 == 3) throw std::runtime_error("item failed");
                                 }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 64);
  // The pool is still usable after a failed job.
  std::atomic<int> again{0};
  pool.parallel_for(16, [&](int, int) { again.fetch_add(1); });
  EXPECT_EQ(again.load(), 16);
}

TEST(WorkerPool, HelpersTakeTheNiceValueOfTheThreadThatFirstUsesThem) {
  // A slot worker at nice +5 stands for a mapping slot: a pool it uses must
  // not run its items ahead of the flight loop.
  const int base = my_nice();
  SlotWorker background(true, 5);
  WorkerPool pool(2);
  std::mutex mu;
  std::set<int> nices;
  background
      .post(0.0,
            [&] {
              pool.parallel_for(20, [&](int, int) {
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
                std::lock_guard<std::mutex> lock(mu);
                nices.insert(my_nice());
              });
            })
      .get();
  EXPECT_EQ(nices, (std::set<int>{std::min(19, base + 5)}));
}
