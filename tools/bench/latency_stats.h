#pragma once
// Order statistics of timing samples, for benchmark reports.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace hrik::bench {

struct LatencySummary {
  double median, p99, p999, max;
};

inline LatencySummary summarize(std::vector<double> ns) {
  std::sort(ns.begin(), ns.end());
  auto at = [&ns](double f) { return ns[std::min(ns.size() - 1, static_cast<size_t>(f * (ns.size() - 1) + 0.5))]; };
  return {at(0.5), at(0.99), at(0.999), ns.back()};
}

}  // namespace hrik::bench
