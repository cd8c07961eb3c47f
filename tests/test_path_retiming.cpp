// The pace a planned path is played at (hrik/plan/path_retiming.h), over
// thousands of random joint paths with turns, stops, reversals and flagged
// steps: the schedule starts at the first row and ends at the last, never
// goes back, is never ahead of the path's clock nor further behind than its
// lag bound, never interpolates across a flagged step, and keeps the goals
// within the commands' velocity limits and, where the lag bound does not
// force the path's own pace, within their acceleration limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hrik/model/kinematics.h"
#include "hrik/plan/path_retiming.h"
#include "test_support.h"

namespace hrik {
namespace {

constexpr double kPeriod = 0.01;
constexpr double kAcceleration = 8.0;  // the commands' limit, every joint (the interpolator's default)

struct Limits {
  JointVector<double> velocity{}, acceleration{};
  explicit Limits(const Model& m) {
    for (int j = 0; j < m.num_joints; ++j) velocity[j] = m.joints[j].velocity, acceleration[j] = kAcceleration;
  }
};

// A random joint path of n rows from the middle of every range: each active
// joint at a random speed within `speed` rad/s (and 0.8 of its limit), changing now and then to
// another (a turn), to 0 (a stop) or to its opposite (a reversal), kept
// within the static limits by reversing there; with `jumps`, now and then a
// step of half a radian in one joint (beyond the step bound: flagged).
std::vector<double> randomPath(const Model& m, int n, double speed, bool jumps, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), p(0.0, 1.0);
  const int nj = m.num_joints;
  std::vector<double> rows(static_cast<std::size_t>(n) * nj);
  JointVector<double> q{}, v{};
  const auto speedOf = [&](int j) { return std::min(speed, 0.8 * m.joints[j].velocity); };
  for (int j = 0; j < nj; ++j) {
    q[j] = 0.5 * (m.joints[j].lower + m.joints[j].upper);
    v[j] = speedOf(j) * u(rng);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < nj; ++j) {
      if (m.joints[j].passive) continue;
      const double r = p(rng);
      if (r < 0.01) v[j] = speedOf(j) * u(rng);
      else if (r < 0.015) v[j] = 0.0;
      else if (r < 0.02) v[j] = -v[j];
      const double next = q[j] + v[j] * kPeriod;
      if (next < m.joints[j].lower + 0.1 || next > m.joints[j].upper - 0.1) v[j] = -v[j];
      q[j] += v[j] * kPeriod;
    }
    if (jumps && i > 0 && p(rng) < 0.005) {
      const int j = m.arms[0].joint[static_cast<int>(p(rng) * kArmJoints) % kArmJoints];
      q[j] += q[j] > 0.5 * (m.joints[j].lower + m.joints[j].upper) ? -0.5 : 0.5;
    }
    applyPassiveCouplings(m, q.data());
    std::copy(q.begin(), q.begin() + nj, rows.begin() + static_cast<std::size_t>(i) * nj);
  }
  return rows;
}

struct Played {
  std::vector<double> schedule;
  std::vector<JointVector<double>> goals;
};

Played play(const Model& m, PathRetiming& retiming, const std::vector<double>& rows, int clock_row = 0) {
  const int n = static_cast<int>(rows.size()) / m.num_joints;
  const Limits limits(m);
  Played p;
  p.schedule.assign(retiming.scheduleCapacity(n), NAN);
  const int steps = retiming.retime(m, Continuity(), rows.data(), n, kPeriod, limits.velocity.data(),
                                    limits.acceleration.data(), p.schedule.data(), static_cast<int>(p.schedule.size()),
                                    clock_row);
  EXPECT_GE(steps, 1);
  p.schedule.resize(std::max(steps, 0));
  for (const double s : p.schedule) {
    p.goals.emplace_back();
    rowAt(m, rows.data(), n, s, p.goals.back().data());
  }
  return p;
}

bool flaggedInto(const Model& m, const std::vector<double>& rows, int i) {
  const double* q = rows.data() + static_cast<std::size_t>(i) * m.num_joints;
  return i > 0 && !withinStepBound(largestStep(m, q, q - m.num_joints, Continuity()));
}

// How far behind the path's clock each entry is (periods): the clock starts
// at row 0 (at row 1 for a schedule that begins with the move there).
std::vector<double> behindTheClock(const Played& p) {
  std::vector<double> behind(p.schedule.size());
  for (std::size_t k = 0; k < p.schedule.size(); ++k) behind[k] = k + p.schedule.front() - p.schedule[k];
  return behind;
}

// Whether the lag bound may have forced the path's own pace onto entry k.
bool forcedPace(const std::vector<double>& behind, std::size_t k, const PathRetimingOptions& o) {
  return k >= 1 && behind[k - 1] >= o.max_lag - 1e-9;
}

// Every invariant of the header's contract, on one played path.
void expectContract(const Model& m, const std::vector<double>& rows, const Played& p, const PathRetimingOptions& o,
                    const char* what) {
  const int n = static_cast<int>(rows.size()) / m.num_joints;
  const Limits limits(m);
  ASSERT_FALSE(p.schedule.empty()) << what;
  ASSERT_LE(static_cast<int>(p.schedule.size()), PathRetiming::scheduleCapacity(n, o)) << what;
  EXPECT_EQ(p.schedule.front(), n > 1 && flaggedInto(m, rows, 1) ? 1.0 : 0.0) << what << ": not at the start";
  EXPECT_EQ(p.schedule.back(), n - 1.0) << what;
  const std::vector<double> behind = behindTheClock(p);
  for (std::size_t k = 0; k < p.schedule.size(); ++k) {
    const double s = p.schedule[k];
    ASSERT_TRUE(std::isfinite(s)) << what << " entry " << k;
    ASSERT_GE(behind[k], -1e-9) << what << " entry " << k << ": ahead of the path's clock";
    ASSERT_LE(behind[k], PathRetiming::mostBehind(o)) << what << " entry " << k << ": further behind than the lag bound";
    if (k > 0) ASSERT_GE(s, p.schedule[k - 1]) << what << " entry " << k << ": back";
    const int toward = rowAnswered(s);
    if (flaggedInto(m, rows, toward)) ASSERT_EQ(s, toward) << what << " entry " << k << ": into a flagged step";
    if (k > 0)
      for (int i = rowAnswered(p.schedule[k - 1]) + 1; i < toward; ++i)
        ASSERT_FALSE(flaggedInto(m, rows, i)) << what << " entry " << k << ": across the flagged step into row " << i;
  }
  for (std::size_t k = 1; k < p.goals.size(); ++k) {
    if (flaggedInto(m, rows, rowAnswered(p.schedule[k])) && p.schedule[k] != p.schedule[k - 1]) continue;  // the move
    if (forcedPace(behind, k, o)) continue;
    for (int j = 0; j < m.num_joints; ++j) {
      if (m.joints[j].passive) continue;
      const double v = std::abs(p.goals[k][j] - p.goals[k - 1][j]) / kPeriod;
      ASSERT_LE(v, o.velocity_share * limits.velocity[j] * (1 + 1e-9)) << what << " entry " << k << " joint " << j;
    }
  }
}

// The goals' largest second difference (rad/s^2, the largest joint's) where
// no flagged step is in the triple and the lag bound does not force the pace.
double largestAcceleration(const Model& m, const std::vector<double>& rows, const Played& p, const PathRetimingOptions& o) {
  const std::vector<double> behind = behindTheClock(p);
  double worst = 0.0;
  for (std::size_t k = 2; k < p.goals.size(); ++k) {
    bool skip = false;
    for (std::size_t i = k - 2; i <= k; ++i) skip = skip || flaggedInto(m, rows, rowAnswered(p.schedule[i])) || forcedPace(behind, i, o);
    if (skip) continue;
    for (int j = 0; j < m.num_joints; ++j)
      if (!m.joints[j].passive) {
        const double a = std::abs(p.goals[k][j] - 2 * p.goals[k - 1][j] + p.goals[k - 2][j]) / (kPeriod * kPeriod);
        worst = std::max(worst, a);
      }
  }
  return worst;
}

TEST(PathRetiming, RandomPathsKeepTheContractAndTheCommandsAcceleration) {
  for (const char* name : {"lwr", "justin"}) {
    auto model = test::loadShipped(name);
    const Model& m = *model;
    PathRetiming retiming(400);
    std::mt19937_64 rng(7);
    double worst = 0.0;
    int cases = 0;
    for (int c = 0; c < 1500; ++c) {
      const int n = 2 + static_cast<int>(rng() % 399);
      const double speed = c % 3 == 0 ? 0.5 : 1.2;
      const std::vector<double> rows = randomPath(m, n, speed, c % 4 == 0, rng);
      const Played p = play(m, retiming, rows);
      const std::string what = std::string(name) + " case " + std::to_string(c);
      expectContract(m, rows, p, retiming.options(), what.c_str());
      if (::testing::Test::HasFatalFailure()) return;
      worst = std::max(worst, largestAcceleration(m, rows, p, retiming.options()));
      ++cases;
    }
    std::printf("%s: %d random paths, the goals' largest acceleration %.2f rad/s^2 (the commands' limit %.0f)\n", name,
                cases, worst, kAcceleration);
    EXPECT_LE(worst, kAcceleration * (1 + 1e-9)) << name;  // (up to rounding)
  }
}

// A joint that reverses at speed within one row (an elbow bouncing off
// stretched, as a plan can): at the path's own pace its goals ask for
// about 2 v / T, far beyond the commands' limit; the schedule slows there,
// stays within the limit, and is back on the path's clock after the
// smooth stretch that follows.
TEST(PathRetiming, AReversalAtSpeedIsPassedSlowlyAndTheClockCaughtUp) {
  auto model = test::loadShipped("lwr");
  const Model& m = *model;
  const int nj = m.num_joints, n = 300, elbow = m.arms[0].joint[3];
  std::vector<double> rows(static_cast<std::size_t>(n) * nj, 0.0);
  for (int i = 0; i < n; ++i) rows[static_cast<std::size_t>(i) * nj + elbow] = 0.5 * kPeriod * (i < 100 ? i : 200 - i);
  PathRetiming retiming(n);
  const Played p = play(m, retiming, rows);
  expectContract(m, rows, p, retiming.options(), "reversal");
  const double own = std::abs(rows[101 * nj + elbow] - 2 * rows[100 * nj + elbow] + rows[99 * nj + elbow]) / (kPeriod * kPeriod);
  EXPECT_GT(own, 10 * kAcceleration);
  EXPECT_LE(largestAcceleration(m, rows, p, retiming.options()), kAcceleration * (1 + 1e-9));
  double most_lag = 0.0;
  for (std::size_t k = 0; k < p.schedule.size(); ++k) most_lag = std::max(most_lag, k - p.schedule[k]);
  EXPECT_GT(most_lag, 5.0) << "the reversal is passed slower than the path's own pace";
  // Caught up before the path's end (where it slows to stop): some entry
  // near row 250 is on the path's clock again.
  bool caught_up = false;
  for (std::size_t k = 0; k < p.schedule.size(); ++k)
    caught_up = caught_up || (p.schedule[k] > 200 && p.schedule[k] < 280 && k - p.schedule[k] < 1e-9);
  EXPECT_TRUE(caught_up);
}

// A lead-in: the first row is where the robot stands, off the second (the
// path's first target) by a step within the bound. The clock starts at the
// second row: before it the schedule moves at the pace it allows, after it
// it is never ahead of that clock.
TEST(PathRetiming, TheClockStartsAtItsRowAfterTheLeadIn) {
  auto model = test::loadShipped("lwr");
  const Model& m = *model;
  std::mt19937_64 rng(3);
  std::vector<double> rows = randomPath(m, 200, 0.5, false, rng);
  for (int j = 0; j < m.num_joints; ++j) rows[j] = rows[m.num_joints + j] + 0.015;  // the start, off the first target
  PathRetiming retiming(200);
  const Played p = play(m, retiming, rows, 1);
  int reached = -1;
  for (std::size_t k = 0; k < p.schedule.size() && reached < 0; ++k)
    if (p.schedule[k] >= 1.0) reached = static_cast<int>(k);
  ASSERT_GT(reached, 1) << "the lead-in starts at rest";
  for (std::size_t k = reached; k < p.schedule.size(); ++k)
    ASSERT_LE(p.schedule[k] - 1.0, (k - reached) + p.schedule[reached] - 1.0 + 1e-9) << "entry " << k;
  EXPECT_EQ(p.schedule.back(), 199.0);
}

// A start away from the path (beyond the step bound of its first row): the
// schedule begins with the move to that row, then goes on from rest.
TEST(PathRetiming, AStartAwayFromThePathBeginsWithTheMove) {
  auto model = test::loadShipped("lwr");
  const Model& m = *model;
  std::mt19937_64 rng(9);
  std::vector<double> rows = randomPath(m, 100, 0.5, false, rng);
  for (int j = 0; j < m.num_joints; ++j) rows[j] = rows[m.num_joints + j] + 0.5;  // the start, far off
  ASSERT_TRUE(flaggedInto(m, rows, 1));
  PathRetiming retiming(100);
  const Played p = play(m, retiming, rows, 1);
  expectContract(m, rows, p, retiming.options(), "from afar");
  ASSERT_GE(p.schedule.size(), 3u);
  EXPECT_EQ(p.schedule[0], 1.0);
  EXPECT_LT(p.schedule[1] - p.schedule[0], 0.5) << "on from rest";
}

// A plan that holds its first targets where the robot stands, then moves
// (a flagged step, as a whole-body plan from the daemon's home does): the
// schedule reaches the move at once rather than waiting at the rows before
// it (a goal between would be on the jump), and plays on from rest.
TEST(PathRetiming, HeldRowsBeforeAMoveAreNotWaitedAt) {
  auto model = test::loadShipped("lwr");
  const Model& m = *model;
  std::mt19937_64 rng(13);
  std::vector<double> rows = randomPath(m, 100, 0.5, false, rng);
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < m.num_joints; ++j) rows[r * m.num_joints + j] = rows[3 * m.num_joints + j] + 0.5;
  ASSERT_TRUE(flaggedInto(m, rows, 3));
  PathRetiming retiming(100);
  const Played p = play(m, retiming, rows, 1);
  expectContract(m, rows, p, retiming.options(), "held, then moved");
  int move = -1;
  for (std::size_t k = 0; k < p.schedule.size() && move < 0; ++k)
    if (p.schedule[k] == 3.0) move = static_cast<int>(k);
  ASSERT_GE(move, 0);
  EXPECT_LE(move, 4) << "waited at the held rows";
  ASSERT_LT(static_cast<std::size_t>(move + 1), p.schedule.size());
  EXPECT_LT(p.schedule[move + 1] - 3.0, 0.5) << "on from rest";
}

TEST(PathRetiming, WhatCannotBeScheduledWritesNothing) {
  auto model = test::loadShipped("lwr");
  const Model& m = *model;
  const Limits limits(m);
  std::mt19937_64 rng(5);
  const std::vector<double> rows = randomPath(m, 50, 0.5, false, rng);
  PathRetiming retiming(50);
  std::vector<double> schedule(retiming.scheduleCapacity(50), -1.0);
  const auto retime = [&](int n, double period, int capacity) {
    return retiming.retime(m, Continuity(), rows.data(), n, period, limits.velocity.data(), limits.acceleration.data(),
                           schedule.data(), capacity);
  };
  EXPECT_EQ(retime(0, kPeriod, static_cast<int>(schedule.size())), 0);
  EXPECT_EQ(retime(51, kPeriod, static_cast<int>(schedule.size())), 0) << "more rows than its storage";
  EXPECT_EQ(retime(50, 0.0, static_cast<int>(schedule.size())), 0);
  EXPECT_EQ(retime(50, kPeriod, retiming.scheduleCapacity(50) - 1), 0);
  for (const double s : schedule) EXPECT_EQ(s, -1.0);
  EXPECT_EQ(retime(1, kPeriod, static_cast<int>(schedule.size())), 1) << "one row: played once";
  EXPECT_EQ(schedule[0], 0.0);
}

// Between rows the goal is their linear interpolation, passive joints coupled.
TEST(PathRetiming, RowsBetweenAreInterpolatedWithPassiveJointsCoupled) {
  auto model = test::loadShipped("justin");
  const Model& m = *model;
  std::mt19937_64 rng(11);
  const std::vector<double> rows = randomPath(m, 3, 1.0, false, rng);
  JointVector<double> q{}, expected{};
  rowAt(m, rows.data(), 3, 1.25, q.data());
  for (int j = 0; j < m.num_joints; ++j) expected[j] = 0.75 * rows[m.num_joints + j] + 0.25 * rows[2 * m.num_joints + j];
  applyPassiveCouplings(m, expected.data());
  for (int j = 0; j < m.num_joints; ++j) EXPECT_NEAR(q[j], expected[j], 1e-12) << "joint " << j;
  rowAt(m, rows.data(), 3, 7.0, q.data());  // beyond the last: the last
  for (int j = 0; j < m.num_joints; ++j) EXPECT_EQ(q[j], rows[2 * m.num_joints + j]);
  EXPECT_EQ(rowAnswered(1.0), 1);
  EXPECT_EQ(rowAnswered(1.25), 2);
}

}  // namespace
}  // namespace hrik
