#pragma once
// The two clocks of the runtime: CLOCK_MONOTONIC for deadlines and
// latencies inside the daemon, CLOCK_REALTIME for message utime fields
// (comparable between processes on one machine).
#include <cerrno>
#include <cstdint>
#include <ctime>

namespace hrik::rt {

inline std::int64_t monotonicNs() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return std::int64_t{t.tv_sec} * 1000000000 + t.tv_nsec;
}

inline std::int64_t realtimeUs() {
  timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return std::int64_t{t.tv_sec} * 1000000 + t.tv_nsec / 1000;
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

}  // namespace hrik::rt
