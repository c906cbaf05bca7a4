#pragma once
// Runs body(i) for i in [0, count) on `threads` threads (the caller itself when 1), each index
// once, in no fixed order. An exception thrown by any body stops the others from taking new
// indices and reaches the caller, rethrown after every thread has ended (the first one thrown
// wins); without this, an exception in a worker thread would end the process.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "simulate/worker_pool.h"

namespace isu {

template <typename Body>
void parallel_for(int count, int threads, const Body& body) {
  // Indices are taken in chunks: a body that writes its result at its index (a trial's error in
  // a shared array) would otherwise share each cache line with the other threads' writes. Up to
  // 64, and small enough that every thread gets about eight.
  threads = std::max(1, threads);
  const int kChunk = std::clamp(count / (8 * threads), 1, 64);
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&]() {
    for (int start; !stop.load(std::memory_order_relaxed) && (start = next.fetch_add(kChunk)) < count;) {
      const int end = std::min(count, start + kChunk);
      for (int i = start; i < end && !stop.load(std::memory_order_relaxed); ++i) {
        try {
          body(i);
        } catch (...) {
          const std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          stop.store(true);  // no new indices for anyone
        }
      }
    }
  };
  // On more than one thread the bodies run on the process's workers and the caller waits
  // (worker_pool.h says why); one copy runs on the caller.
  run_on_workers(threads, worker);
  if (failure) std::rethrow_exception(failure);
}

}  // namespace isu
