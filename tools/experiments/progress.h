#pragma once
// Progress on stderr: a redrawn bar when stderr is a terminal, otherwise one
// plain percentage line every 5 % (logs and CTest stay readable).
#include <chrono>
#include <string>

namespace hrik::experiment {

class Progress {
 public:
  explicit Progress(long total);
  void step(const std::string& what);  // one unit of work done; what: the current phase
  void finish();

 private:
  void draw(const std::string& what);
  long total_, done_ = 0;
  bool tty_;
  int last_percent_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace hrik::experiment
