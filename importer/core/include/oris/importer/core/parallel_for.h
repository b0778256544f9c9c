// parallel_for: job(i) for every i in [0, count) on `threads` threads, the caller's among them.
// Indices are handed out one at a time in increasing order; a job must not depend on which thread
// runs it (every use here writes slot i only, so results do not depend on the thread count).
// Errors: the first exception a job throws, on any thread, stops further hand-outs; once every
// worker has joined it is rethrown on the caller's thread (a throw on a worker never ends the process).
#pragma once

#include <functional>

namespace oris::importer {

void parallel_for(int count, int threads, const std::function<void(int)>& job);

// The same with a state of each worker's own, made on that worker's thread before its first index
// (a GL context, scratch): job(state, i). `after_caller_index` (may be empty) runs on the caller's
// thread after each index it ran, for progress.
template <class MakeState, class Job>
void parallel_for_with_state(int count, int threads, const MakeState& make_state, const Job& job,
                             const std::function<void()>& after_caller_index = {});

namespace detail {
// Runs body(worker, next_index) on workers 0 (the caller) .. n-1 and rethrows the first failure;
// next_index() hands out the next index, or -1 when there is none left or a worker failed.
void run_workers(int count, int threads, const std::function<void(int, const std::function<int()>&)>& body);
}  // namespace detail

template <class MakeState, class Job>
void parallel_for_with_state(int count, int threads, const MakeState& make_state, const Job& job,
                             const std::function<void()>& after_caller_index) {
  detail::run_workers(count, threads, [&](int worker, const std::function<int()>& next_index) {
    int i = next_index();
    if (i < 0) return;
    auto state = make_state();
    for (; i >= 0; i = next_index()) {
      job(state, i);
      if (worker == 0 && after_caller_index) after_caller_index();
    }
  });
}

}  // namespace oris::importer
