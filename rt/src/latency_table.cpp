#include "hrik_rt/latency_table.h"

#include <cstdio>

#include "hrik_lcm/rt_stats_t.hpp"

namespace hrik::rt {

namespace {

std::int64_t counter(const hrik_lcm::rt_stats_t& s, const char* name) {
  for (int i = 0; i < s.num_counters; ++i)
    if (s.counter_name[i] == name) return s.counter_value[i];
  return 0;
}

const hrik_lcm::latency_histogram_t* histogram(const hrik_lcm::rt_stats_t& s, const char* name) {
  for (const auto& h : s.histogram)
    if (h.name == name) return &h;
  return nullptr;
}

}  // namespace

std::string latencyTable(const hrik_lcm::rt_stats_t& s) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "latency over %.1f s (%s, memory %s), microseconds:\n", s.uptime_s,
                s.realtime_scheduling ? "SCHED_FIFO" : "normal scheduling", s.memory_locked ? "locked" : "not locked");
  out += line;
  std::snprintf(line, sizeof line, "%-13s %9s %9s %9s %9s %9s %9s %9s %9s %7s\n", "measure", "count", "min", "mean",
                "p50", "p99", "p99.9", "max", "budget", "misses");
  out += line;
  for (const auto& h : s.histogram) {
    char budget[32] = "-";
    if (h.budget_us > 0) std::snprintf(budget, sizeof budget, "%.0f", h.budget_us);
    std::snprintf(line, sizeof line, "%-13s %9lld %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f %9s %7lld\n", h.name.c_str(),
                  static_cast<long long>(h.count), h.min_us, h.mean_us, h.p50_us, h.p99_us, h.p999_us, h.max_us,
                  budget, h.budget_us > 0 ? static_cast<long long>(h.deadline_misses) : 0LL);
    out += line;
  }
  out += "counters:";
  for (int i = 0; i < s.num_counters; ++i) {
    std::snprintf(line, sizeof line, "%s %s=%lld", i % 4 == 0 ? "\n " : "", s.counter_name[i].c_str(),
                  static_cast<long long>(s.counter_value[i]));
    out += line;
  }
  out += "\n";
  return out;
}

std::string statusLine(const hrik_lcm::rt_stats_t& s) {
  const auto* ik = histogram(s, "ik_compute");
  const auto* jitter = histogram(s, "loop_jitter");
  const auto* e2e = histogram(s, "end_to_end");
  char line[320];
  std::snprintf(line, sizeof line,
                "t=%6.1fs targets=%lld solved=%lld unreachable=%lld reconfigurations=%lld | ik p50 %.1f max %.1f us | jitter p99 %.1f us | "
                "end-to-end p99 %.0f us | overruns loop %lld ik %lld%s",
                s.uptime_s, static_cast<long long>(counter(s, "targets_accepted")),
                static_cast<long long>(counter(s, "solved")), static_cast<long long>(counter(s, "unreachable")),
                static_cast<long long>(counter(s, "reconfigurations")),
                ik ? ik->p50_us : 0.0, ik ? ik->max_us : 0.0, jitter ? jitter->p99_us : 0.0, e2e ? e2e->p99_us : 0.0,
                static_cast<long long>(counter(s, "loop_overruns")), static_cast<long long>(counter(s, "ik_overruns")),
                s.holding ? " | HOLDING (targets stale)" : "");
  return line;
}

}  // namespace hrik::rt
