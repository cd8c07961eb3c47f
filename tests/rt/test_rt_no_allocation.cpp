// The real-time threads allocate nothing after start-up: counts every
// operator new made on the loop and IK threads over thousands of cycles
// (targets solved, an unreachable one, the watchdog tripping).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../counting_new.h"
#include "../test_support.h"
#include "hrik_rt/clock.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/runtime.h"

namespace {
thread_local bool t_counting = false;  // on the loop and IK threads
}  // namespace
bool countAllocationHere() { return t_counting; }

namespace hrik::rt {
namespace {

TEST(RealTimeThreads, AllocateNothingOverThousandsOfCycles) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  RuntimeOptions o;
  o.loop_thread.priority = 0;
  o.ik_thread.priority = 0;
  o.lock_memory = false;
  o.watchdog_ns = 50000000;
  o.on_rt_thread_start = [](const char*) { t_counting = true; };
  Runtime runtime(*model, SolverSettings(), o, demo.home().data());
  runtime.start(nullptr);
  Pose<double> poses[kMaxArms];
  long commands = 0;
  CommandFrame c;
  for (int seq = 1; seq <= 300; ++seq) {
    demo.targetsAt(seq * 0.01, poses);
    if (seq == 150) poses[0].p.x() += 3.0;  // one unreachable target
    TargetFrame& f = runtime.targetInput().writeSlot();
    f.seq = seq;
    f.arrival_ns = monotonicNs();
    for (int a = 0; a < model->num_arms; ++a) f.active[a] = true, f.pose[a] = poses[a];
    runtime.targetInput().publish();
    sleepUntil(monotonicNs() + 10000000);
    while (runtime.popCommand(c)) ++commands;
  }
  sleepUntil(monotonicNs() + 200000000);  // the watchdog trips
  while (runtime.popCommand(c)) ++commands;
  runtime.stop();
  EXPECT_GT(commands, 2500);
  EXPECT_GT(runtime.stats().counters.get(Counter::kSolved), 250);
  EXPECT_EQ(runtime.stats().counters.get(Counter::kWatchdogTrips), 1);
  EXPECT_EQ(g_counted_allocations.load(), 0);
}

}  // namespace
}  // namespace hrik::rt
