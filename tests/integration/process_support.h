#pragma once
// Child processes of the multi-process tests (run inside a private network
// namespace): started with their output to a file, dying with the test.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "hrik_rt/clock.h"

namespace hrik::test {

// Starts args[0] with args; stdout to out_file (if any).
inline pid_t spawn(const std::vector<std::string>& args, const std::string& out_file) {
  const pid_t pid = fork();
  if (pid == 0) {
    // Dies with the test: a failing test never leaves a daemon holding CTest's pipes.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (!out_file.empty()) {
      FILE* f = std::fopen(out_file.c_str(), "w");
      if (f) dup2(fileno(f), 1);
    }
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// The exit code (128 + signal when killed), or -1 (and SIGKILL) after timeout_s.
inline int waitExit(pid_t pid, double timeout_s) {
  const std::int64_t end = rt::monotonicNs() + static_cast<std::int64_t>(timeout_s * 1e9);
  int status = 0;
  while (rt::monotonicNs() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    usleep(10000);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

inline void killAndReap(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

}  // namespace hrik::test
