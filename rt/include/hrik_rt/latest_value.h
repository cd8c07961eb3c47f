#pragma once
// Hands the newest value from one writer thread to one reader thread without
// locks or waiting (a triple buffer): the writer fills its own slot and swaps
// it with the middle one; the reader swaps the middle one with its own when
// it is fresh. Neither side ever sees a half-written value, and the reader
// always gets the newest complete one (older ones are dropped).
#include <array>
#include <atomic>
#include <cstdint>

namespace hrik::rt {

template <class T>
class LatestValue {
 public:
  // Writer side.
  T& writeSlot() { return slots_[back_]; }
  void publish() {
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }

  // Reader side: true when a newer value than the last one read arrived.
  bool update() {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    return true;
  }
  const T& read() const { return slots_[front_]; }

  // Before either side runs: each slot once (e.g. to size its storage).
  template <class F>
  void forEachSlot(F f) {
    for (T& s : slots_) f(s);
  }

 private:
  static constexpr std::uint8_t kIndex = 3, kFresh = 4;
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free);
  std::array<T, 3> slots_{};
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t back_ = 0;   // writer's slot
  std::uint8_t front_ = 2;  // reader's slot
};

}  // namespace hrik::rt
