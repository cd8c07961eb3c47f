#include "hrik_rt/socket_stats.h"

#include <dirent.h>
#include <linux/sock_diag.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cstdlib>
#include <cstring>

namespace hrik::rt {

int lcmUrlPort(const std::string& url) {
  const std::string scheme = "udpm://";
  if (url.compare(0, scheme.size(), scheme) != 0) return -1;
  const std::string rest = url.substr(scheme.size(), url.find('?') == std::string::npos ? std::string::npos
                                                                                       : url.find('?') - scheme.size());
  const auto colon = rest.find(':');
  if (colon == std::string::npos) return 7667;
  char* end = nullptr;
  const long port = std::strtol(rest.c_str() + colon + 1, &end, 10);
  return end != rest.c_str() + colon + 1 && port > 0 && port < 65536 ? static_cast<int>(port) : -1;
}

std::vector<int> udpSocketsOnPort(int port) {
  std::vector<int> fds;
  if (port <= 0) return fds;
  DIR* d = opendir("/proc/self/fd");
  if (d == nullptr) return fds;
  while (const dirent* e = readdir(d)) {
    char* end = nullptr;
    const long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0') continue;
    int type = 0;
    socklen_t len = sizeof type;
    if (getsockopt(static_cast<int>(fd), SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) continue;
    sockaddr_in a{};
    len = sizeof a;
    if (getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&a), &len) != 0 || a.sin_family != AF_INET) continue;
    if (ntohs(a.sin_port) == port) fds.push_back(static_cast<int>(fd));
  }
  closedir(d);
  return fds;
}

bool readSocketStats(int fd, SocketStats* out) {
  std::uint32_t m[SK_MEMINFO_VARS] = {};
  socklen_t len = sizeof m;
  if (getsockopt(fd, SOL_SOCKET, SO_MEMINFO, m, &len) != 0 || len < sizeof(std::uint32_t) * (SK_MEMINFO_DROPS + 1))
    return false;
  out->drops = m[SK_MEMINFO_DROPS];
  out->receive_buffer = m[SK_MEMINFO_RCVBUF];
  return true;
}

std::string setReceiveBuffer(int fd, int bytes) {
  const bool forced = setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes) == 0;
  if (!forced) setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
  SocketStats s;
  readSocketStats(fd, &s);
  // The kernel doubles the request (bookkeeping overhead): granted means at least that.
  const bool granted = s.receive_buffer >= 2 * static_cast<std::int64_t>(bytes);
  return "receive buffer " + std::to_string(s.receive_buffer / 1024) + " KiB of kernel memory (" +
         std::to_string(bytes / 1024) + " KiB requested" +
         (granted ? std::string(forced ? " with SO_RCVBUFFORCE)" : ")")
                  : ", NOT granted: capped by net.core.rmem_max; run as root or raise it)");
}

}  // namespace hrik::rt
