#include "hrik_rt/realtime_setup.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace hrik::rt {

std::string applyThreadSetup(const char* thread_name, const ThreadSetup& setup, bool* fifo) {
  std::string line = std::string(thread_name) + ": ";
  *fifo = false;
  pthread_setname_np(pthread_self(), thread_name);
  if (setup.priority > 0) {
    sched_param p{};
    p.sched_priority = setup.priority;
    const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    if (e == 0) {
      *fifo = true;
      line += "SCHED_FIFO priority " + std::to_string(setup.priority);
    } else {
      line += "SCHED_FIFO priority " + std::to_string(setup.priority) + " NOT granted (" + std::strerror(e) +
              "), running with normal scheduling";
    }
  } else {
    line += "normal scheduling (priority 0 requested)";
  }
  if (setup.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(setup.cpu, &set);
    const int e = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    line += e == 0 ? ", pinned to CPU " + std::to_string(setup.cpu)
                   : ", CPU " + std::to_string(setup.cpu) + " NOT granted (" + std::strerror(e) + ")";
  }
  if (setup.spin_ns > 0) line += ", polls the clock for the last " + std::to_string(setup.spin_ns / 1000) + " us before each deadline";
  return line;
}

void prefaultStack() {
  constexpr int kBytes = 256 * 1024;
  volatile unsigned char stack[kBytes];
  for (int i = 0; i < kBytes; i += 4096) stack[i] = 0;
  (void)stack[0];
}

std::string lockFutureMemoryOnFault() {
  // Mappings made from here on are locked page by page as they are touched,
  // not all at once: a mapping nobody touches costs nothing. Without this a
  // sender's LCM fragment header claiming hundreds of MiB made the LCM
  // library's buffer for it fault in and lock that much memory at once,
  // stalling the LCM thread for 60-100 ms a packet.
  if (mlockall(MCL_FUTURE | MCL_ONFAULT) == 0) return "memory: later mappings locked as they are touched";
  return std::string("memory: later mappings stay locked in full (MCL_ONFAULT NOT granted: ") + std::strerror(errno) +
         ")";
}

std::string lockMemory(bool* locked) {
  *locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  return *locked ? "memory: locked (mlockall)"
                 : std::string("memory: mlockall NOT granted (") + std::strerror(errno) + "), pages may fault";
}

}  // namespace hrik::rt
