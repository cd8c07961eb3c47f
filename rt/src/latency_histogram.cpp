#include "hrik_rt/latency_histogram.h"

#include <algorithm>

namespace hrik::rt {

int bucketOf(std::int64_t ns) {
  if (ns < kSubBuckets) return ns < 0 ? 0 : static_cast<int>(ns);
  const int octave = 63 - __builtin_clzll(static_cast<unsigned long long>(ns));  // >= 5
  const int shift = octave - 5;
  const int bucket = kSubBuckets + shift * kSubBuckets + static_cast<int>((ns >> shift) - kSubBuckets);
  return std::min(bucket, kHistogramBuckets - 1);
}

std::int64_t bucketUpperNs(int bucket) {
  if (bucket < kSubBuckets) return bucket + 1;
  const int shift = (bucket - kSubBuckets) / kSubBuckets;
  const int sub = (bucket - kSubBuckets) % kSubBuckets;
  return std::int64_t{kSubBuckets + sub + 1} << shift;
}

void LatencyHistogram::record(std::int64_t ns) {
  if (ns < 0) ns = 0;
  bump(buckets_[bucketOf(ns)]);
  sum_ns_.store(sum_ns_.load(std::memory_order_relaxed) + ns, std::memory_order_relaxed);
  if (ns < min_ns_.load(std::memory_order_relaxed)) min_ns_.store(ns, std::memory_order_relaxed);
  if (ns > max_ns_.load(std::memory_order_relaxed)) max_ns_.store(ns, std::memory_order_relaxed);
  if (budget_ns_ > 0 && ns > budget_ns_) bump(misses_);
  bump(count_);
}

std::int64_t LatencyHistogram::quantileNs(double p) const {
  std::int64_t total = 0;
  for (const auto& b : buckets_) total += b.load(std::memory_order_relaxed);
  if (total == 0) return 0;
  // The smallest bucket holding at least ceil(p * total) samples.
  std::int64_t rank = static_cast<std::int64_t>(p * static_cast<double>(total) + 0.999999);
  rank = std::clamp<std::int64_t>(rank, 1, total);
  std::int64_t seen = 0;
  for (int i = 0; i < kHistogramBuckets; ++i) {
    seen += buckets_[i].load(std::memory_order_relaxed);
    if (seen >= rank) return std::min(bucketUpperNs(i), max_ns_.load(std::memory_order_relaxed));
  }
  return max_ns_.load(std::memory_order_relaxed);
}

LatencySummary LatencyHistogram::summary() const {
  LatencySummary s;
  s.count = count_.load(std::memory_order_relaxed);
  s.budget_us = budget_ns_ * 1e-3;
  s.deadline_misses = misses_.load(std::memory_order_relaxed);
  if (s.count == 0) return s;
  s.min_us = min_ns_.load(std::memory_order_relaxed) * 1e-3;
  s.max_us = max_ns_.load(std::memory_order_relaxed) * 1e-3;
  s.mean_us = static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) * 1e-3 / static_cast<double>(s.count);
  s.p50_us = quantileNs(0.5) * 1e-3;
  s.p99_us = quantileNs(0.99) * 1e-3;
  s.p999_us = quantileNs(0.999) * 1e-3;
  return s;
}

}  // namespace hrik::rt
