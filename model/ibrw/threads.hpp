// Work shared over threads, for the kernels' callers (the golden renderer, the host's reading and
// counting): work(t) for t in [0, threads), t = 0 on the calling thread.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace we::ibrw {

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

}  // namespace we::ibrw
