#pragma once
/// Work spread over threads (sweeps, calibration scans): plain std::thread, the caller's
/// thread among them. Internal to the library.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace bridgepound::core {

/// The threads to use: `asked` (0: every core), at least 1 and at most `work` items.
inline int thread_count(int asked, std::size_t work) {
  const std::size_t want = asked > 0 ? static_cast<std::size_t>(asked)
                                     : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<int>(std::clamp<std::size_t>(want, 1, std::max<std::size_t>(1, work)));
}

/// Runs body(t) for t = 0 .. threads - 1, each on a thread of its own (t = 0 on the
/// caller's), and waits for all. body must not throw.
template <class Body>
void on_threads(int threads, Body&& body) {
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back([&body, t] { body(t); });
  body(0);
  for (auto& th : pool) th.join();
}

/// body(i, t) for every i < n, the threads taking the indices in turn (t: the thread's
/// number, for per-thread workspace). An exception thrown by body is kept; once every index
/// has run, the one of the lowest i is rethrown, so the error does not depend on `threads`.
template <class Body>
void for_each_index(std::size_t n, int threads, Body&& body) {
  std::vector<std::exception_ptr> failed(n);
  std::atomic<std::size_t> next{0};
  on_threads(threads, [&](int t) {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        body(i, t);
      } catch (...) {
        failed[i] = std::current_exception();
      }
    }
  });
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace bridgepound::core
