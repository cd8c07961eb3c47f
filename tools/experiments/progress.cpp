#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace hrik::experiment {

Progress::Progress(long total)
    : total_(std::max(1L, total)), tty_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}

void Progress::step(const std::string& what) {
  ++done_;
  const int percent = static_cast<int>(100 * done_ / total_);
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    // Redraw at most ten times a second: the bar must not cost the benchmark.
    if (now - last_draw_ > std::chrono::milliseconds(100) || done_ == total_) draw(what), last_draw_ = now;
  } else if (percent / 5 != last_percent_ / 5) {
    const double s = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "progress: %3d %% (%ld of %ld, %.0f s, %s)\n", percent, done_, total_, s, what.c_str());
  }
  last_percent_ = percent;
}

void Progress::draw(const std::string& what) {
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(kWidth * done_ / total_);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = done_ > 0 ? s * (total_ - done_) / done_ : 0.0;
  std::fprintf(stderr, "\r[%.*s%*s] %3ld %%  %.0f s, about %.0f s left  %-28.28s", filled,
               "########################################", kWidth - filled, "", 100 * done_ / total_, s, eta,
               what.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (tty_) {
    draw("done");
    std::fputc('\n', stderr);
  }
}

}  // namespace hrik::experiment
