// Paths known ahead through the runtime on the test's clock: PathPlanning
// plans a path submitted to it, the IK task plays the plan at its
// schedule's pace. The rows are answered in order, on the path, and then the
// command stops under control; a streamed target after the path takes over; a plan
// the stream has overtaken is not played; from elsewhere, the first row is
// a flagged move. Every command is checked against every limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "driven_runtime.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/path_planning.h"

namespace hrik::rt {
namespace {

using namespace test_driven;

constexpr std::int64_t kPathSeq = 1000;  // above every streamed seq of these tests

RuntimeOptions pathOptions(int capacity) {
  RuntimeOptions o = fakeClockOptions();
  o.path_capacity = capacity;
  return o;
}

workloads::JointPath tamePath(const Model& m, double seconds, std::uint64_t seed) {
  workloads::PathOptions po;
  po.kind = workloads::PathKind::kTame;
  po.duration_s = seconds;
  po.seed = seed;
  return workloads::JointPath(m, po);
}

// The path's targets as the LCM thread hands them on, arriving at arrival_ns.
PathFrame frameOf(const Model& m, const workloads::JointPath& path, std::int64_t seq, std::int64_t arrival_ns) {
  PathFrame f;
  f.seq = seq;
  f.arrival_ns = arrival_ns;
  f.n = path.numSamples();
  f.pose = workloads::pathTargets(m, path);
  return f;
}

std::int64_t counter(const Runtime& r, Counter c) { return r.stats().counters.get(c); }

// The rows the commands answered, in the order they first did.
std::vector<int> rowsAnswered(const std::vector<CommandFrame>& commands) {
  std::vector<int> rows;
  for (const CommandFrame& c : commands)
    if (c.path_row >= 0 && (rows.empty() || rows.back() != c.path_row)) rows.push_back(c.path_row);
  return rows;
}

// A runtime with its path planning, sized for a tame path of `seconds`
// (seed): the robot at the path's first configuration, or at the daemon's home.
struct PathRig {
  PathRig(const char* model_name, double seconds, std::uint64_t seed, bool at_home = false)
      : model(test::loadShipped(model_name)),
        m(*model),
        path(tamePath(m, seconds, seed)),
        d(m, at_home ? TrayDemo(m).home() : path.sample(0), pathOptions(path.numSamples())),
        planning(d.runtime) {}
  std::unique_ptr<Model> model;
  const Model& m;
  workloads::JointPath path;
  Driven d;
  PathPlanning planning;
};

// The rows the commands answered, in order from the first to the last; a
// row passed within one period while the schedule catches up is answered by
// none (hrik/plan/path_retiming.h), so consecutive answers are at most two rows apart.
void expectRowsAnsweredInOrder(const std::vector<CommandFrame>& commands, int n) {
  const std::vector<int> rows = rowsAnswered(commands);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front(), 0);
  EXPECT_EQ(rows.back(), n - 1);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_GT(rows[i], rows[i - 1]) << "answer " << i;
    ASSERT_LE(rows[i], rows[i - 1] + 2) << "answer " << i;
  }
}

// From the path's own first configuration: every row answered in order,
// solved and unflagged; the commanded TCPs stay on the path (lag excluded)
// from its first row to its last, where the command comes to rest (the
// schedule starts and ends the path at rest), never more than the
// schedule's lag behind the path's own clock.
void playsEveryRowOnThePath(const char* model_name, double seconds, double on_path_m) {
  PathRig r(model_name, seconds, 1);
  const int n = r.path.numSamples();
  while (r.d.tick % 10 != 5) r.d.step();
  r.planning.submit(frameOf(r.m, r.path, kPathSeq, r.d.now()));
  ASSERT_TRUE(r.planning.planPending());
  EXPECT_FALSE(r.planning.planPending()) << "one path, planned once";
  EXPECT_EQ(r.planning.lastResult().flagged, 0);
  EXPECT_EQ(r.planning.lastResult().held, 0);
  for (int i = 0; i < 10 * PathRetiming::scheduleCapacity(n + 1, PathRetimingOptions()) + 500; ++i) r.d.step();

  expectRowsAnsweredInOrder(r.d.commands, n);
  // The path's clock starts at its first row (the schedule's lead-in, from
  // where the robot stands onto that row, before it): a period before the
  // second row is first answered.
  std::int64_t first_tick = -1;
  for (const CommandFrame& c : r.d.commands)
    if (c.path_row == 1) {
      first_tick = c.tick - 10;
      break;
    }
  const int max_lag_ticks = static_cast<int>(10 * PathRetiming::mostBehind(PathRetimingOptions())) + 10;
  double worst = 0;
  int worst_row = -1;
  for (const CommandFrame& c : r.d.commands) {
    if (c.path_row < 0) continue;
    ASSERT_EQ(c.target_seq, kPathSeq);
    ASSERT_EQ(c.status, TargetStatus::kSolved) << "row " << c.path_row;
    ASSERT_FALSE(c.reconfiguring) << "row " << c.path_row;
    const std::int64_t since = std::max<std::int64_t>(c.tick - first_tick, 0);
    if (c.path_row < n - 1) ASSERT_LE(since, 10 * c.path_row + max_lag_ticks) << "row " << c.path_row << " late";
    // After its last row the path's end is where the robot stands.
    const double e = distanceFromPath(r.m, r.path, c.q, std::min(since * 1e-3, r.path.duration()), 0.5);
    if (e > worst) worst = e, worst_row = c.path_row;
  }
  std::printf("%s: %d rows, commanded TCPs within %.3f mm of the path (the worst at row %d)\n", model_name, n,
              worst * 1e3, worst_row);
  EXPECT_LT(worst, on_path_m);
  const CommandFrame& last = r.d.commands.back();
  EXPECT_TRUE(last.holding) << "the targets stopped with the path";
  for (int j = 0; j < r.m.num_joints; ++j) EXPECT_EQ(last.v[j], 0.0) << "joint " << j;
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathsPlanned), 1);
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathsPlayed), 1);
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathRowsFlagged), 0);
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathRowsHeld), 0);
  EXPECT_EQ(counter(r.d.runtime, Counter::kWatchdogTrips), 1);
}

TEST(PathPlaying, OneArmPlaysEveryRowInOrderOnThePathThenStops) { playsEveryRowOnThePath("lwr", 4.0, 1e-3); }

TEST(PathPlaying, TheWholeBodyPlaysEveryRowInOrderOnThePathThenStops) {
  playsEveryRowOnThePath("justin", 2.0, 1e-3);
}

TEST(PathPlaying, AStreamedTargetAfterThePathTakesOver) {
  PathRig r("lwr", 2.0, 2);
  while (r.d.tick % 10 != 5) r.d.step();
  r.planning.submit(frameOf(r.m, r.path, kPathSeq, r.d.now()));
  ASSERT_TRUE(r.planning.planPending());
  for (int i = 0; i < 500; ++i) r.d.step();  // 50 rows
  const std::size_t before = r.d.commands.size();
  r.d.stream(posesAt(r.m, r.path.sample(52)), 300);
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathsPreempted), 1);
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathsPlayed), 0);
  // From the first answer to the stream on, no row is played.
  std::size_t i = before;
  while (i < r.d.commands.size() && r.d.commands[i].path_row >= 0) ++i;
  ASSERT_LT(i, r.d.commands.size()) << "the stream was never answered";
  EXPECT_LE(i - before, 20u) << "rows played on after the streamed target";
  for (; i < r.d.commands.size(); ++i) {
    ASSERT_EQ(r.d.commands[i].path_row, -1);
    ASSERT_GT(r.d.commands[i].target_seq, 0);
    ASSERT_NE(r.d.commands[i].target_seq, kPathSeq);
  }
  EXPECT_EQ(r.d.commands.back().status, TargetStatus::kSolved) << toString(r.d.commands.back().status);
  EXPECT_LT(r.d.tcpError(r.d.commands.back(), posesAt(r.m, r.path.sample(52))), 1e-6);
}

TEST(PathPlaying, APlanOfAPathOlderThanTheNewestStreamedTargetIsNotPlayed) {
  PathRig r("lwr", 1.0, 3);
  r.planning.submit(frameOf(r.m, r.path, kPathSeq, r.d.now()));
  r.d.stream(posesAt(r.m, r.path.sample(0)), 100);  // while the path is planned
  ASSERT_TRUE(r.planning.planPending());
  r.d.stream(posesAt(r.m, r.path.sample(0)), 300);
  for (const CommandFrame& c : r.d.commands) ASSERT_EQ(c.path_row, -1) << "tick " << c.tick;
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathsPlanned), 1);
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathsPreempted), 1);
}

TEST(PathPlaying, ANewerPathSubmittedBeforePlanningReplacesTheOlder) {
  const auto model = test::loadShipped("lwr");
  const Model& m = *model;
  const workloads::JointPath older = tamePath(m, 1.0, 4), newer = tamePath(m, 0.5, 5);
  Driven d(m, older.sample(0), pathOptions(older.numSamples()));
  PathPlanning planning(d.runtime);
  planning.submit(frameOf(m, older, kPathSeq, d.now()));
  planning.submit(frameOf(m, newer, kPathSeq + 1, d.now()));
  ASSERT_TRUE(planning.planPending());
  EXPECT_FALSE(planning.planPending());
  EXPECT_EQ(counter(d.runtime, Counter::kPathsSuperseded), 1);
  for (int i = 0; i < 10 * newer.numSamples() + 3000; ++i) d.step();  // (the move to its start first)
  expectRowsAnsweredInOrder(d.commands, newer.numSamples());
  for (const CommandFrame& c : d.commands)
    if (c.path_row >= 0) {
      ASSERT_EQ(c.target_seq, kPathSeq + 1);
    }
}

// A plan that arrives while another plays replaces it from its first row on.
TEST(PathPlaying, APlanArrivingWhileAnotherPlaysReplacesIt) {
  PathRig r("lwr", 1.0, 8);
  r.planning.submit(frameOf(r.m, r.path, kPathSeq, r.d.now()));
  ASSERT_TRUE(r.planning.planPending());
  for (int i = 0; i < 300; ++i) r.d.step();
  r.planning.submit(frameOf(r.m, r.path, kPathSeq + 1, r.d.now()));
  ASSERT_TRUE(r.planning.planPending());
  for (int i = 0; i < 10 * r.path.numSamples() + 3000; ++i) r.d.step();  // (back to its start first)
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathsSuperseded), 1);
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathsPlayed), 1);
  int first_rows_of_second = 0;
  for (const CommandFrame& c : r.d.commands) first_rows_of_second += c.target_seq == kPathSeq + 1 && c.path_row == 0;
  EXPECT_GT(first_rows_of_second, 0) << "the second path did not start at its first row";
}

// After the watchdog stopped a stream short of its goal, a path is planned
// from where the command came to rest, not from that goal: a path that
// holds the TCPs where they rest is planned without a flagged step, and
// played without moving the command.
TEST(PathPlaying, AfterAWatchdogStopThePathIsPlannedFromWhereTheCommandRests) {
  PathRig r("lwr", 1.0, 9, true);
  // The stream's one target is moved to (an acquisition), and cut off
  // before it is reached: the watchdog brakes the command short of it.
  r.d.stream(posesAt(r.m, r.path.sample(0)), 60);
  for (int i = 0; i < 600; ++i) r.d.step();
  ASSERT_TRUE(r.d.commands.back().holding);
  const JointVector<double> rest = r.d.commands.back().q;
  std::size_t stop = 0;
  while (!r.d.commands[stop].holding) ++stop;
  ASSERT_GT(largestStep(r.m, rest.data(), r.d.goals[stop - 1].data(), r.d.runtime.continuity()), 1.0)
      << "the command reached its goal before the stop: nothing to tell apart";
  PathFrame f = frameOf(r.m, r.path, kPathSeq, r.d.now());
  const auto at_rest = posesAt(r.m, rest);
  for (int t = 0; t < f.n; ++t)
    for (int a = 0; a < r.m.num_arms; ++a) f.pose[static_cast<std::size_t>(t) * r.m.num_arms + a] = at_rest[a];
  r.planning.submit(f);
  ASSERT_TRUE(r.planning.planPending());
  EXPECT_EQ(r.planning.lastResult().flagged, 0) << "planned from the goal before the stop, not from the rest";
  const std::size_t before = r.d.commands.size();
  for (int i = 0; i < 10 * f.n + 100; ++i) r.d.step();
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathRowsFlagged), 0);
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathsPlayed), 1);
  for (std::size_t i = before; i < r.d.commands.size(); ++i) {
    ASSERT_NE(r.d.commands[i].status, TargetStatus::kReconfiguration) << "tick " << r.d.commands[i].tick;
    // (The plan's rows reach the rest's TCPs on an arm angle of its own grid: the arm turns about its
    // elbow by a little, the TCPs stay.)
    ASSERT_LT(r.d.tcpError(r.d.commands[i], at_rest), 1e-4) << "the command moved, tick " << r.d.commands[i].tick;
  }
}

// A target no arm reaches, in the middle of a path: the plan holds the arm
// there, the rows say so (unreachable, counted), and every command stays
// within the limits on either side of it.
TEST(PathPlaying, ARowThePlanHoldsIsPlayedAsUnreachable) {
  PathRig r("lwr", 1.0, 10);
  PathFrame f = frameOf(r.m, r.path, kPathSeq, r.d.now());
  for (int t = 40; t < 45; ++t) f.pose[static_cast<std::size_t>(t) * r.m.num_arms].p.x() += 3.0;
  r.planning.submit(f);
  ASSERT_TRUE(r.planning.planPending());
  EXPECT_EQ(r.planning.lastResult().held, 5);
  for (int i = 0; i < 10 * PathRetiming::scheduleCapacity(f.n + 1, PathRetimingOptions()) + 100; ++i) r.d.step();
  int unreachable_rows = 0;
  for (const CommandFrame& c : r.d.commands) unreachable_rows += c.path_row >= 40 && c.path_row < 45 && c.status == TargetStatus::kUnreachable;
  EXPECT_GT(unreachable_rows, 0);
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathRowsHeld), 5);
  EXPECT_EQ(counter(r.d.runtime, Counter::kPathsPlayed), 1);
}

// From the start configuration of the daemon, not the path's: the plan
// begins with a step beyond the bound, moved to flagged (its status
// reconfiguration), and the path is played from its first row once the
// command is there, none of its rows flagged.
TEST(PathPlaying, FromElsewhereTheFirstRowIsAFlaggedMoveThenTheRowsAreFollowed) {
  PathRig r("lwr", 4.0, 6, true);
  while (r.d.tick % 10 != 5) r.d.step();
  r.planning.submit(frameOf(r.m, r.path, kPathSeq, r.d.now()));
  ASSERT_TRUE(r.planning.planPending());
  EXPECT_GE(r.planning.lastResult().flagged, 1);
  for (int i = 0; i < 10 * r.path.numSamples() + 3000; ++i) r.d.step();
  // The first command of the path is the move (none claims the first row standing at home).
  const CommandFrame* first = nullptr;
  for (const CommandFrame& c : r.d.commands)
    if (c.path_row == 0) {
      first = &c;
      break;
    }
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->status, TargetStatus::kReconfiguration);
  EXPECT_TRUE(first->reconfiguring);
  EXPECT_GE(counter(r.d.runtime, Counter::kPathRowsFlagged), 1);
  // The first row stays the goal until the command is there; then every
  // row is played, in order, none of them flagged.
  expectRowsAnsweredInOrder(r.d.commands, r.path.numSamples());
  bool arrived = false;
  for (const CommandFrame& c : r.d.commands) {
    if (c.path_row == 0 && !c.reconfiguring) arrived = true;
    if (c.path_row < 1) continue;
    ASSERT_TRUE(arrived) << "row " << c.path_row << " played before the command reached the first";
    ASSERT_FALSE(c.reconfiguring) << "row " << c.path_row;
    ASSERT_EQ(c.status, TargetStatus::kSolved) << "row " << c.path_row;
  }
}

}  // namespace
}  // namespace hrik::rt
