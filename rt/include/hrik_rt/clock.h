#pragma once
// The two clocks of the runtime: CLOCK_MONOTONIC for deadlines and
// latencies inside the daemon, CLOCK_REALTIME for message utime fields
// (comparable between processes on one machine).
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdint>
#include <ctime>

namespace hrik::rt {

inline std::int64_t monotonicNs() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return std::int64_t{t.tv_sec} * 1000000000 + t.tv_nsec;
}

// Added to CLOCK_REALTIME by realtimeUs(): 0, except in tests that step the
// clock as NTP would (--clock-offset-file: the machine's clock cannot be
// stepped safely under a test). Lock-free; set by a non-real-time thread.
inline std::atomic<std::int64_t> g_realtime_offset_us{0};

inline std::int64_t realtimeUs() {
  timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return std::int64_t{t.tv_sec} * 1000000 + t.tv_nsec / 1000 + g_realtime_offset_us.load(std::memory_order_relaxed);
}

// Reads a clock offset (microseconds, one integer) from a file into
// g_realtime_offset_us; keeps the last one when the file is missing or bad.
// Start-up and non-real-time threads only (it opens a file).
inline void readRealtimeOffsetFile(const char* path) {
  FILE* f = std::fopen(path, "r");
  if (f == nullptr) return;
  long long us = 0;
  if (std::fscanf(f, "%lld", &us) == 1) g_realtime_offset_us.store(us, std::memory_order_relaxed);
  std::fclose(f);
}

inline timespec toTimespec(std::int64_t ns) {
  timespec t;
  t.tv_sec = static_cast<time_t>(ns / 1000000000);
  t.tv_nsec = static_cast<long>(ns % 1000000000);
  return t;
}

// Sleeps until the absolute monotonic time `deadline_ns` (no drift: the
// next deadline is computed from this one, not from the wake-up).
inline void sleepUntil(std::int64_t deadline_ns) {
  const timespec t = toTimespec(deadline_ns);
  // Only a signal interrupts an absolute sleep; resuming it keeps the deadline.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {
  }
}

// Sleeps until spin_ns before the deadline, then polls the clock until it.
// Timer wake-ups on virtual machines arrive tens to hundreds of microseconds
// late; the short spin takes that out of the loop's jitter at the price of
// spin_ns of CPU per cycle (docs/runtime.md has the figures).
inline void waitUntil(std::int64_t deadline_ns, std::int64_t spin_ns) {
  if (spin_ns > 0) sleepUntil(deadline_ns - spin_ns);
  else sleepUntil(deadline_ns);
  while (monotonicNs() < deadline_ns) {
  }
}

// While asleep, `running` is looked at least this often.
constexpr std::int64_t kStopCheckNs = 100000000;

// As waitUntil, but false at once (the deadline not reached) when `running`
// is false, looked at before the wait and every kStopCheckNs of it: a long
// period (a slow loop rate, a large IK divider) does not hold a stop back by
// a whole period. A wait shorter than kStopCheckNs is waitUntil's.
inline bool waitUntilWhile(std::int64_t deadline_ns, std::int64_t spin_ns, const std::atomic<bool>& running) {
  const std::int64_t wake = deadline_ns - (spin_ns > 0 ? spin_ns : 0);
  for (std::int64_t now = monotonicNs();; now = monotonicNs()) {
    if (!running.load(std::memory_order_relaxed)) return false;
    if (now + kStopCheckNs >= wake) break;
    sleepUntil(now + kStopCheckNs);
  }
  waitUntil(deadline_ns, spin_ns);
  return true;
}

}  // namespace hrik::rt
