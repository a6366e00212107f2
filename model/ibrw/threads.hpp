// Work shared over threads, for the kernels' callers (the golden renderer, the host's reading and
// counting, the ray caster): work(t) for t in [0, threads), t = 0 on the calling thread; or
// independent items shared out over them, the first failure rethrown. And how many threads the
// process may run at once.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>
#ifdef __linux__
#include <sched.h>
#endif

namespace we::ibrw {

// The cores this process may run on: its affinity mask's (taskset, a batch job's or a container's
// cpuset), which std::thread::hardware_concurrency, the machine's count, does not see; at least 1.
inline int available_cores() {
#ifdef __linux__
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Runs work(t) for every t in [0, threads) (at least one), each on its own thread, the calling
// thread taking t = 0; waits for all, then rethrows the exception of the lowest t that threw.
template <class Work>
void run_threads(int threads, const Work& work) {
  const int n = std::max(threads, 1);
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(n));
  auto guarded = [&](int t) {
    try {
      work(t);
    } catch (...) {
      failed[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < n; ++t) helpers.emplace_back(guarded, t);
  guarded(0);
  for (auto& h : helpers) h.join();
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

// Runs item(k) for every k in [0, n) on up to `threads` threads (at least one, at most n), the
// calling thread among them. Items are taken in order, one at a time, and none is taken after one
// throws; when all have stopped, the exception of the lowest k that threw is rethrown. Every item
// below it was taken first and ran to its end, so the failure reported is the one a single thread
// meets, whatever the thread count.
template <class Item>
void for_each_item(int threads, std::size_t n, const Item& item) {
  std::vector<std::exception_ptr> failed(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  const std::size_t used = std::max<std::size_t>(1, std::min(static_cast<std::size_t>(std::max(threads, 1)), n));
  run_threads(static_cast<int>(used), [&](int) {
    for (std::size_t k; !stop && (k = next.fetch_add(1)) < n;) try {
        item(k);
      } catch (...) {
        failed[k] = std::current_exception();
        stop = true;
      }
  });
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace we::ibrw
