// The real-time threads allocate nothing after start-up: counts every
// operator new made on the loop and IK threads over thousands of cycles
// (acquisitions, tracking, an unreachable target, a reconfiguration under
// either policy, a hold that runs out and acquires, the watchdog tripping;
// paths known ahead played, to their end and cut short by a stream).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../counting_new.h"
#include "../test_support.h"
#include "hrik_rt/clock.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/path_planning.h"
#include "hrik_rt/runtime.h"
#include "hrik/workloads/tracking_paths.h"

namespace {
thread_local bool t_counting = false;  // on the loop and IK threads
}  // namespace
bool countAllocationHere() { return t_counting; }

namespace hrik::rt {
namespace {

// Both real-time threads at normal scheduling, counting their allocations
// from their first cycle on; the watchdog at 50 ms.
RuntimeOptions countingOptions() {
  RuntimeOptions o;
  o.loop_thread.priority = 0;
  o.ik_thread.priority = 0;
  o.lock_memory = false;
  o.watchdog_ns = 50000000;
  o.on_rt_thread_start = [](const char*) { t_counting = true; };
  return o;
}

// Targets solved (the first one an acquisition: a cold solve with restarts
// under the IK deadline), followed in step, an unreachable one and the
// acquisition after it, a jump (a reconfiguration, held or moved to by the
// policy; held longer than the hold time, so a hold ends in an acquisition),
// the watchdog tripping and the acquisition after it.
void runWithoutAllocating(ReconfigurationPolicy policy) {
  const auto model = test::loadShipped("justin");
  const TrayDemo demo(*model);
  RuntimeOptions o = countingOptions();
  o.on_reconfiguration = policy;
  o.hold_ns = 50000000;  // the jump lasts at least 190 ms of the sender's sleeps
  Runtime runtime(*model, SolverSettings(), o, demo.home().data());
  g_counted_allocations = 0;
  runtime.start(nullptr);
  // A configuration far from the tray's: its TCPs are a jump from there.
  JointVector<double> far = demo.home();
  for (int a = 0; a < model->num_arms; ++a)
    for (int k = 0; k < kArmJoints; ++k) far[model->arms[a].joint[k]] += k % 2 ? 0.5 : -0.5;
  const auto jump = workloads::tcpPoses(*model, far);
  long commands = 0;
  CommandFrame c;
  bool flagged = false;
  auto send = [&](int seq, double pause_ms) {
    Pose<double> poses[kMaxArms];
    demo.targetsAt(seq * 0.01, poses);
    if (seq >= 150 && seq < 155) poses[0].p.x() += 3.0;  // unreachable for 50 ms (an IK cycle may stall)
    if (seq >= 220 && seq < 240) std::copy(jump.begin(), jump.begin() + model->num_arms, poses);  // a jump
    TargetFrame& f = runtime.targetInput().writeSlot();
    f.seq = seq;
    f.arrival_ns = monotonicNs();
    for (int a = 0; a < model->num_arms; ++a) f.active[a] = true, f.pose[a] = poses[a];
    runtime.targetInput().publish();
    sleepUntil(monotonicNs() + static_cast<std::int64_t>(pause_ms * 1e6));
    while (runtime.popCommand(c)) ++commands, flagged = flagged || c.reconfiguring;
  };
  for (int seq = 1; seq <= 300; ++seq) send(seq, 10);
  sleepUntil(monotonicNs() + 200000000);  // the watchdog trips
  for (int seq = 301; seq <= 350; ++seq) send(seq, 10);  // and the next target is acquired
  // Thousands of cycles, however slowly a loaded machine ran the loop: go on
  // tracking until they are done (bounded by a count of targets, not a time).
  for (int seq = 351; commands < 3000 && seq <= 3000; ++seq) send(seq, 10);
  runtime.stop();
  while (runtime.popCommand(c)) ++commands, flagged = flagged || c.reconfiguring;
  EXPECT_GE(commands, 3000);
  EXPECT_GT(runtime.stats().counters.get(Counter::kSolved), 250);
  EXPECT_GE(runtime.stats().counters.get(Counter::kUnreachable), 1);
  // At least the stop in the silence (a loaded machine may stall the sender past 50 ms elsewhere too).
  EXPECT_GE(runtime.stats().counters.get(Counter::kWatchdogTrips), 1);
  EXPECT_GE(runtime.stats().counters.get(Counter::kReconfigurations), 1);
  EXPECT_TRUE(flagged);
  // The hold's reacquisition runs on real threads only if no watchdog trip
  // (a stalled sender on a loaded machine) ends the hold first: say so when
  // it did not run; its behaviour is checked on the fake clock
  // (test_tracking_runtime.cpp).
  if (policy == ReconfigurationPolicy::kHold && runtime.stats().counters.get(Counter::kHoldReacquisitions) == 0)
    std::printf("note: no hold reacquisition in this run (watchdog trips: %lld)\n",
                static_cast<long long>(runtime.stats().counters.get(Counter::kWatchdogTrips)));
  EXPECT_EQ(g_counted_allocations.load(), 0);
}

TEST(RealTimeThreads, AllocateNothingOverThousandsOfCyclesHoldingReconfigurations) {
  runWithoutAllocating(ReconfigurationPolicy::kHold);
}

TEST(RealTimeThreads, AllocateNothingOverThousandsOfCyclesMovingToReconfigurations) {
  runWithoutAllocating(ReconfigurationPolicy::kMove);
}

// Two planned paths played (planned in this thread, which does not count): the
// first cut short by a streamed target, the second to its end and the
// watchdog's stop after it.
TEST(RealTimeThreads, AllocateNothingPlayingPaths) {
  const auto model = test::loadShipped("lwr");
  const Model& m = *model;
  workloads::PathOptions po;
  po.kind = workloads::PathKind::kTame;
  po.duration_s = 1.0;
  const workloads::JointPath path(m, po);
  const int n = path.numSamples();
  RuntimeOptions o = countingOptions();
  o.path_capacity = n;
  Runtime runtime(m, SolverSettings(), o, path.sample(0).data());
  PathPlanning planning(runtime);
  PathFrame frame;
  frame.n = n;
  frame.pose = workloads::pathTargets(m, path);
  g_counted_allocations = 0;
  runtime.start(nullptr);
  long commands = 0;
  std::vector<bool> second_rows(n, false);  // the rows of the second path answered
  CommandFrame c;
  const auto drain = [&] {
    while (runtime.popCommand(c)) {
      ++commands;
      if (c.target_seq == 2 && c.path_row >= 0 && c.path_row < n) second_rows[c.path_row] = true;
    }
  };
  const auto playPath = [&](std::int64_t seq) {
    frame.seq = seq;
    frame.arrival_ns = monotonicNs();
    planning.submit(frame);
    ASSERT_TRUE(planning.planPending());
  };
  playPath(1);
  sleepUntil(monotonicNs() + 500000000);
  drain();
  TargetFrame& f = runtime.targetInput().writeSlot();
  f.seq = 1;
  f.arrival_ns = monotonicNs();
  const auto poses = workloads::tcpPoses(m, path.sample(n / 2));
  f.active[0] = true, f.pose[0] = poses[0];
  runtime.targetInput().publish();
  sleepUntil(monotonicNs() + 300000000);
  drain();
  playPath(2);
  // Until the second path has played out (bounded by a count, not a time).
  for (int k = 0; k < 1000 && runtime.stats().counters.get(Counter::kPathsPlayed) == 0; ++k) {
    sleepUntil(monotonicNs() + 10000000);
    drain();
  }
  sleepUntil(monotonicNs() + 200000000);  // and the watchdog's stop after it
  runtime.stop();
  drain();
  // Played from the first row to the last; a row passed within one period
  // while the schedule catches up is answered by no command of its own.
  EXPECT_TRUE(second_rows.front() && second_rows.back()) << "the second path not played through";
  for (int r = 2; r < n; ++r) EXPECT_TRUE(second_rows[r] || second_rows[r - 1]) << "rows " << r - 1 << " and " << r << " passed unanswered";
  EXPECT_EQ(runtime.stats().counters.get(Counter::kPathsPlanned), 2);
  EXPECT_EQ(runtime.stats().counters.get(Counter::kPathsPreempted), 1);
  EXPECT_EQ(runtime.stats().counters.get(Counter::kPathsPlayed), 1);
  EXPECT_GE(runtime.stats().counters.get(Counter::kWatchdogTrips), 1);
  EXPECT_EQ(g_counted_allocations.load(), 0);
}

}  // namespace
}  // namespace hrik::rt
