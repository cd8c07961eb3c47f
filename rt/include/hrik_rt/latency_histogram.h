#pragma once
// A latency histogram with fixed log-linear buckets (32 per octave, so a
// bucket is at most 3 % wide) from 1 ns to about 18 minutes: fixed memory,
// O(1) recording, no allocation. One thread records; any thread may take a
// snapshot at any time (relaxed atomics: a snapshot taken while recording
// may be one sample behind in some field, never torn).
#include <array>
#include <atomic>
#include <cstdint>

namespace hrik::rt {

constexpr int kSubBuckets = 32;                             // per octave
constexpr int kHistogramBuckets = kSubBuckets + 36 * kSubBuckets;  // up to 2^41 ns

// The bucket of a value in nanoseconds, and the bucket's upper edge.
int bucketOf(std::int64_t ns);
std::int64_t bucketUpperNs(int bucket);

struct LatencySummary {
  std::int64_t count = 0;
  double min_us = 0, mean_us = 0, p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
  double budget_us = 0;
  std::int64_t deadline_misses = 0;
};

class LatencyHistogram {
 public:
  // budget_ns: samples above it count as deadline misses (0: no deadline).
  explicit LatencyHistogram(std::int64_t budget_ns = 0) : budget_ns_(budget_ns) {}

  // Writer (one thread).
  void record(std::int64_t ns);

  // Any thread.
  LatencySummary summary() const;
  std::int64_t bucketCount(int bucket) const { return buckets_[bucket].load(std::memory_order_relaxed); }
  std::int64_t count() const { return count_.load(std::memory_order_relaxed); }
  std::int64_t budgetNs() const { return budget_ns_; }
  // Value (ns) at quantile p in [0, 1]: the upper edge of its bucket, at most the maximum.
  std::int64_t quantileNs(double p) const;

 private:
  static void bump(std::atomic<std::int64_t>& a) { a.store(a.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed); }
  std::int64_t budget_ns_;
  std::array<std::atomic<std::int64_t>, kHistogramBuckets> buckets_{};
  std::atomic<std::int64_t> count_{0}, sum_ns_{0}, min_ns_{INT64_MAX}, max_ns_{0}, misses_{0};
};

}  // namespace hrik::rt
