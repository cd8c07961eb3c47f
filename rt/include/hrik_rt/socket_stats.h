#pragma once
// What the kernel knows about our LCM receive socket, which LCM's C library
// does not pass on: how many packets it dropped (receive buffer full) and how
// big that buffer is. LCM owns the socket; we find it among this process's
// descriptors (a UDP socket bound to the LCM URL's port) and only query it,
// or enlarge its receive buffer at start-up. Linux only (SO_MEMINFO, 4.12+).
// Not real-time: the LCM thread polls it once per statistics period.
#include <cstdint>
#include <string>
#include <vector>

namespace hrik::rt {

// The UDP port of a udpm:// LCM URL (7667 when none is given); -1 for any
// other provider.
int lcmUrlPort(const std::string& url);

// Descriptors of this process's UDP sockets bound to `port`.
std::vector<int> udpSocketsOnPort(int port);

struct SocketStats {
  std::int64_t drops = 0;          // packets the kernel dropped on it since it was opened
  std::int64_t receive_buffer = 0; // bytes (the kernel's doubled SO_RCVBUF value)
};
bool readSocketStats(int fd, SocketStats* out);

// Asks for a receive buffer of `bytes` (SO_RCVBUFFORCE when permitted, which
// passes net.core.rmem_max; else SO_RCVBUF, capped by it). Returns a line
// saying what was granted.
std::string setReceiveBuffer(int fd, int bytes);

}  // namespace hrik::rt
