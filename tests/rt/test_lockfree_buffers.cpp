// The hand-over buffers between threads: newest value wins, nothing torn,
// nothing lost in the ring until it is full.
#include <gtest/gtest.h>

#include <thread>

#include "hrik_rt/latest_value.h"
#include "hrik_rt/spsc_ring.h"

namespace hrik::rt {
namespace {

struct Big {
  long a[64];
};

TEST(LatestValue, ReaderSeesOnlyNewValuesAndTheNewest) {
  LatestValue<int> v;
  EXPECT_FALSE(v.update());
  v.writeSlot() = 1;
  v.publish();
  v.writeSlot() = 2;
  v.publish();
  ASSERT_TRUE(v.update());
  EXPECT_EQ(v.read(), 2);
  EXPECT_FALSE(v.update());
  EXPECT_EQ(v.read(), 2);
  v.writeSlot() = 3;
  v.publish();
  ASSERT_TRUE(v.update());
  EXPECT_EQ(v.read(), 3);
}

TEST(LatestValue, ConcurrentValuesAreNeverTornAndNeverGoBack) {
  LatestValue<Big> v;
  constexpr long kValues = 200000;
  std::thread writer([&] {
    for (long i = 1; i <= kValues; ++i) {
      Big& b = v.writeSlot();
      for (long& x : b.a) x = i;
      v.publish();
    }
  });
  long last = 0;
  while (last < kValues) {
    if (!v.update()) continue;
    const Big& b = v.read();
    for (long x : b.a) ASSERT_EQ(x, b.a[0]) << "torn value";
    ASSERT_GT(b.a[0], last) << "went back";
    last = b.a[0];
  }
  writer.join();
  EXPECT_FALSE(v.update()) << "a value after the newest";
}

TEST(SpscRing, FifoOrderAndFullRefusesInsteadOfBlocking) {
  SpscRing<int, 4> r;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.push(i));
  EXPECT_FALSE(r.push(99));
  int x = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(r.pop(x));
    EXPECT_EQ(x, i);
  }
  EXPECT_FALSE(r.pop(x));
}

TEST(SpscRing, ConcurrentProducerConsumerLoseNothingThatWasPushed) {
  SpscRing<long, 64> r;
  constexpr long kValues = 200000;
  std::thread producer([&] {
    for (long i = 0; i < kValues; ++i)
      while (!r.push(i)) {
      }
  });
  long expected = 0, x = 0;
  while (expected < kValues) {
    if (r.pop(x)) {
      ASSERT_EQ(x, expected++);
    }
  }
  producer.join();
  EXPECT_FALSE(r.pop(x)) << "a value nobody pushed";
}

}  // namespace
}  // namespace hrik::rt
