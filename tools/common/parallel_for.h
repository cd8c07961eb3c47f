#pragma once
// parallelFor(workers, count, body): body(worker, i) for every i in [0, count),
// each index exactly once, on `workers` threads (the calling thread is worker
// 0); returns when every index is done. Indices are handed out in increasing
// order by one counter, so which worker gets which index varies from run to
// run: for results that do not depend on the thread count, what body writes
// for i must depend only on i (per-worker state such as a solver must not
// carry anything from one index to the next). The first exception a body
// throws is rethrown here once every thread has stopped; the indices not yet
// started are then skipped.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace hrik::tools {

// The worker count for a --threads option: requested if > 0, else every core.
inline int workerCount(int requested) {
  if (requested > 0) return requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

template <class Body>
void parallelFor(int workers, std::size_t count, Body&& body) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto work = [&](int worker) {
    try {
      for (std::size_t i = next++; i < count && !failed; i = next++) body(worker, i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  const int threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(workers, 1)), count));
  std::vector<std::thread> helpers;
  helpers.reserve(static_cast<std::size_t>(std::max(threads - 1, 0)));
  try {
    for (int w = 1; w < threads; ++w) helpers.emplace_back(work, w);
  } catch (...) {  // no thread to be had: stop the ones started, report
    failed = true;
    for (std::thread& t : helpers) t.join();
    throw;
  }
  work(0);
  for (std::thread& t : helpers) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace hrik::tools
