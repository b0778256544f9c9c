#include "oris/importer/core/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace oris::importer {

namespace detail {

void run_workers(int count, int threads, const std::function<void(int, const std::function<int()>&)>& body) {
  if (count <= 0) return;
  const int n = std::max(1, std::min(threads, count));
  std::atomic<int> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const std::function<int()> next_index = [&]() -> int {
    const int i = next++;
    return i < count ? i : -1;
  };
  const auto run = [&](int worker) {
    try {
      body(worker, next_index);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = count;  // stop handing out work
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(n - 1));
  for (int w = 1; w < n; ++w) pool.emplace_back(run, w);
  run(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace detail

void parallel_for(int count, int threads, const std::function<void(int)>& job) {
  detail::run_workers(count, threads, [&](int, const std::function<int()>& next_index) {
    for (int i = next_index(); i >= 0; i = next_index()) job(i);
  });
}

}  // namespace oris::importer
