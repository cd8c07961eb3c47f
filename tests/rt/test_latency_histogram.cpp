// Fixed-bucket histograms: every value lands in a bucket at most 3 % wide
// that contains it; percentiles, min, max, mean and misses are right.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "hrik_rt/latency_histogram.h"

namespace hrik::rt {
namespace {

TEST(LatencyHistogram, BucketsContainTheirValuesAndAreNarrow) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t v = static_cast<std::int64_t>(std::exp(std::uniform_real_distribution<double>(0, 28)(rng)));
    const int b = bucketOf(v);
    ASSERT_GE(b, 0);
    ASSERT_LT(b, kHistogramBuckets);
    const std::int64_t upper = bucketUpperNs(b);
    const std::int64_t lower = b == 0 ? 0 : bucketUpperNs(b - 1);
    ASSERT_LE(lower, v) << v;
    ASSERT_LT(v, upper) << v;
    ASSERT_LE(static_cast<double>(upper - lower), 0.032 * static_cast<double>(upper) + 1.0) << v;
  }
  for (int b = 1; b < kHistogramBuckets; ++b) ASSERT_GT(bucketUpperNs(b), bucketUpperNs(b - 1));
}

TEST(LatencyHistogram, SummaryMatchesTheSamples) {
  LatencyHistogram h(5000);
  std::mt19937_64 rng(5);
  std::vector<std::int64_t> v;
  for (int i = 0; i < 20000; ++i) v.push_back(std::uniform_int_distribution<std::int64_t>(100, 10000)(rng));
  for (std::int64_t x : v) h.record(x);
  std::sort(v.begin(), v.end());
  const LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 20000);
  EXPECT_DOUBLE_EQ(s.min_us, v.front() * 1e-3);
  EXPECT_DOUBLE_EQ(s.max_us, v.back() * 1e-3);
  double mean = 0;
  for (std::int64_t x : v) mean += x;
  EXPECT_NEAR(s.mean_us, mean / v.size() * 1e-3, 1e-9);
  const auto exact = [&](double p) { return v[static_cast<std::size_t>(std::ceil(p * v.size())) - 1] * 1e-3; };
  for (auto [p, got] : {std::pair{0.5, s.p50_us}, std::pair{0.99, s.p99_us}, std::pair{0.999, s.p999_us}}) {
    EXPECT_GE(got, exact(p)) << p;             // the bucket's upper edge
    EXPECT_LE(got, exact(p) * 1.032 + 1e-3) << p;
  }
  const long above = std::count_if(v.begin(), v.end(), [](std::int64_t x) { return x > 5000; });
  EXPECT_EQ(s.deadline_misses, above);
}

TEST(LatencyHistogram, EmptyAndNegativeSamples) {
  LatencyHistogram h;
  EXPECT_EQ(h.summary().count, 0);
  EXPECT_EQ(h.quantileNs(0.99), 0);
  h.record(-5);  // clock steps: clamped to 0, never an out-of-range bucket
  EXPECT_EQ(h.summary().count, 1);
  EXPECT_EQ(h.summary().max_us, 0.0);
  h.record(std::int64_t{1} << 50);  // beyond the last bucket: lands in it
  EXPECT_EQ(h.bucketCount(kHistogramBuckets - 1), 1);
}

}  // namespace
}  // namespace hrik::rt
