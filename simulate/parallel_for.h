#pragma once
// Runs body(i) for i in [0, count) on `threads` threads (the caller's among them), each index
// once, in no fixed order. An exception thrown by any body stops the others from taking new
// indices and reaches the caller, rethrown after every thread has ended (the first one thrown
// wins); without this, an exception in a worker thread would end the process.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace isu {

template <typename Body>
void parallel_for(int count, int threads, const Body& body) {
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&]() {
    for (int i; (i = next.fetch_add(1)) < count;) {
      try {
        body(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next.store(count);  // no new indices for anyone
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace isu
