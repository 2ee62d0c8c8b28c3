#pragma once
// Runs independent jobs on a few threads (the experiment's runs share nothing).
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace mrac::experiment {

/// Calls job(i) for i in [0, count) on `threads` threads (0 = the machine's cores); each i once.
template <class Job>
void parallel_for(std::size_t count, unsigned threads, Job job) {
  if (threads == 0) {
    threads = std::max(1U, std::thread::hardware_concurrency());
  }
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      job(i);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::min<std::size_t>(threads, count); ++t) {
    pool.emplace_back(worker);
  }
  worker();
  for (std::thread& thread : pool) {
    thread.join();
  }
}

}  // namespace mrac::experiment
