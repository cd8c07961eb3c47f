#pragma once
// Start-up of a real-time thread: SCHED_FIFO at a priority, CPU affinity,
// and a pre-faulted stack; and mlockall for the process. Each step reports
// plainly whether it was granted, so the daemon can say so at start-up.
#include <cstdint>
#include <string>

namespace hrik::rt {

struct ThreadSetup {
  int priority = 0;  // SCHED_FIFO priority, 0: normal scheduling
  int cpu = -1;      // -1: any CPU
  std::int64_t spin_ns = 0;  // poll the clock this long before each deadline (waitUntil)
};

// For the calling thread. Returns a line saying what was granted; sets
// *fifo to whether SCHED_FIFO is in effect.
std::string applyThreadSetup(const char* thread_name, const ThreadSetup& setup, bool* fifo);

// Touches the stack the thread will use, so page faults happen now.
void prefaultStack();

// mlockall(MCL_CURRENT | MCL_FUTURE); returns a line saying whether it worked.
std::string lockMemory(bool* locked);
// Once start-up is done (everything the real-time threads use is mapped and
// locked): later mappings are locked only as their pages are touched
// (MCL_FUTURE | MCL_ONFAULT); what is locked stays locked. Returns a line
// saying whether it worked.
std::string lockFutureMemoryOnFault();

}  // namespace hrik::rt
