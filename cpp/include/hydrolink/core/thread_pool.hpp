// Run `task(i)` for i = 0..n-1 over `threads` threads (<= 0: all cores), each index once,
// in order of claim. The calling thread is one of the workers. `task` must not throw.
#pragma once

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace hydrolink {

template <class Task>
void parallel_for(size_t n, int threads, Task&& task) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<size_t>(1, n))));
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    for (size_t i; (i = next.fetch_add(1)) < n;) task(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
}

}  // namespace hydrolink
