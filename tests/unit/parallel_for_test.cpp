// parallel_for: every index runs once on the threads asked for, and a job that throws on a worker
// thread (not the caller's) is rethrown on the caller's thread instead of ending the process.
#include "oris/importer/core/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace oris::importer;

namespace {

TEST(ParallelFor, RunsEveryIndexOnce) {
  for (const int threads : {1, 2, 7}) {
    std::vector<std::atomic<int>> runs(1000);
    oris::importer::parallel_for(1000, threads, [&](int i) { ++runs[static_cast<size_t>(i)]; });
    for (const auto& r : runs) ASSERT_EQ(r.load(), 1) << threads << " threads";
  }
  int calls = 0;
  oris::importer::parallel_for(0, 4, [&](int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, UsesTheThreadsAskedForTheCallersAmongThem) {
  const std::thread::id caller = std::this_thread::get_id();
  std::mutex m;
  std::set<std::thread::id> seen;
  std::atomic<int> waiting{0};
  oris::importer::parallel_for(2, 2, [&](int) {
    {
      const std::lock_guard<std::mutex> lock(m);
      seen.insert(std::this_thread::get_id());
    }
    ++waiting;  // both indices are held until both threads have one: two threads ran them
    while (waiting.load() < 2) std::this_thread::yield();
  });
  EXPECT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen.count(caller), 1u);
}

// The shot solver's step-2 pool once let such a throw call std::terminate.
TEST(ParallelFor, AThrowOnAWorkerThreadReachesTheCaller) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> started{0};
  try {
    oris::importer::parallel_for(64, 4, [&](int) {
      ++started;
      if (std::this_thread::get_id() != caller) throw std::runtime_error("step 2 failed on a worker");
      while (started.load() < 2) std::this_thread::yield();  // make sure a worker gets an index
    });
    FAIL() << "expected the worker's exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "step 2 failed on a worker");
  }
  // (Work stops being handed out once the failure is recorded; indices fetched before that still run,
  // so how many started is not a property to test.)
}

TEST(ParallelFor, EachWorkerMakesItsOwnStateOnItsOwnThread) {
  const std::thread::id caller = std::this_thread::get_id();
  std::mutex m;
  std::set<std::thread::id> made_on;
  std::atomic<int> caller_reports{0}, caller_indices{0};
  std::vector<int> owner(200, -1);
  std::atomic<int> states{0};
  oris::importer::parallel_for_with_state(
      200, 3,
      [&] {
        const std::lock_guard<std::mutex> lock(m);
        made_on.insert(std::this_thread::get_id());
        return std::make_unique<int>(states++);
      },
      [&](std::unique_ptr<int>& state, int i) {
        owner[static_cast<size_t>(i)] = *state;
        if (std::this_thread::get_id() == caller) ++caller_indices;
      },
      [&] { ++caller_reports; });
  EXPECT_EQ(static_cast<int>(made_on.size()), states.load());  // one state a worker, made on its thread
  for (const int o : owner) EXPECT_GE(o, 0);
  // The progress hook runs on the caller's thread after each index the caller ran, and only then.
  EXPECT_EQ(caller_reports.load(), caller_indices.load());
  // One thread: the caller runs every index, so it reports every one.
  int reports = 0;
  oris::importer::parallel_for_with_state(
      50, 1, [] { return 0; }, [](int&, int) {}, [&] { ++reports; });
  EXPECT_EQ(reports, 50);
}

}  // namespace
