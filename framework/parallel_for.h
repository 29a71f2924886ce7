// Runs body(i) for i in [0, n) on up to `threads` threads (the caller's included), on a pool of
// worker threads that lives for the process, because an NLP evaluation makes several short calls
// in a row and starting threads for each would cost more than the work.
// An idle worker spins for 200 µs, then blocks on a condition variable; a call does not wait for
// workers that have not woken by the time its items are all taken. A fork()ed child starts a pool
// of its own. A call made from inside a body, or while another thread is using the pool, runs
// serially. The first exception thrown by any body is rethrown in the caller after every worker
// that took part has finished the call.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace lobatto {

// 0 means one thread per hardware thread.
inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

// Runs task() (which must not throw) on `workers` pool threads and on the caller, returning
// when all have returned. False (nothing run) when the pool is busy or the caller is inside it.
bool run_on_pool(int workers, const std::function<void()>& task);

// The number of threads parallel_for(n, threads, ...) runs on: workers are numbered below it.
inline int parallel_workers(int n, int threads) { return std::max(1, std::min(resolve_threads(threads), n)); }

// Runs body(i, worker) for i in [0, n), where worker (below parallel_workers(n, threads)) numbers
// the thread running it during this call, so that a caller can give each its own workspace.
template <class Body>
void parallel_for_workers(int n, int threads, Body&& body) {
  const int t = std::min(resolve_threads(threads), n);
  auto serial = [&] {
    for (int i = 0; i < n; ++i) body(i, 0);
  };
  if (t <= 1) return serial();
  std::atomic<int> next{0}, workers{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const std::function<void()> work = [&] {
    const int worker = workers++;
    for (int i = next++; i < n; i = next++) {
      try {
        body(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;  // the others stop at their next item
      }
    }
  };
  if (!run_on_pool(t - 1, work)) return serial();
  if (error) std::rethrow_exception(error);
}

template <class Body>
void parallel_for(int n, int threads, Body&& body) {
  parallel_for_workers(n, threads, [&body](int i, int /*worker*/) { body(i); });
}

}  // namespace lobatto
