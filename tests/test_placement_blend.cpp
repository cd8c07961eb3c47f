// The placing joints' path made smooth across its gaps
// (hrik/plan/placement_blend.h), on Justin's torso: a jump or a hold is
// bridged by a blend whose every step lies within the share of the bound,
// within the limits, and only where every arm reaches its targets; rows
// outside the blend stay as they were; no blend, no change but the hold.
// And its jitter smoothed (hrik/plan/placement_smoothing.h) only where the
// arms still follow.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hrik/model/kinematics.h"
#include "hrik/plan/placement_blend.h"
#include "hrik/plan/placement_smoothing.h"
#include "hrik/workloads/tracking_paths.h"
#include "test_support.h"

namespace hrik {
namespace {

constexpr int kRows = 120;

struct BlendCase {
  std::unique_ptr<Model> m;
  Continuity c;
  PlacementBlendOptions o;
  JointVector<double> q0;  // a valid configuration, the middle of the torso's range
  int torso = -1;          // the first placing joint
  std::vector<double> rows;
  std::vector<char> kept;
  double* row(int t) { return &rows[static_cast<std::size_t>(t) * m->num_joints]; }
};

BlendCase makeBlendCase() {
  BlendCase s;
  s.m = test::loadShipped("justin");
  workloads::PathOptions po;
  po.duration_s = 1.0;
  s.q0 = workloads::JointPath(*s.m, po).sample(0);
  for (int j = 0; j < s.m->num_joints && s.torso < 0; ++j)
    if (placement_detail::isPlacing(*s.m, j)) s.torso = j;
  s.rows.resize(static_cast<std::size_t>(kRows) * s.m->num_joints);
  s.kept.assign(kRows, 1);
  for (int t = 0; t < kRows; ++t) std::copy(s.q0.begin(), s.q0.begin() + s.m->num_joints, s.row(t));
  return s;
}

// The torso's first joint moves by `by` (radians) from row `at` on: a jump.
void addJump(BlendCase& s, int at, double by) {
  for (int t = at; t < kRows; ++t) {
    s.row(t)[s.torso] += by;
    applyPassiveCouplings(*s.m, s.row(t));
  }
}

void expectSmooth(BlendCase& s, const double* start) {
  for (int t = 0; t < kRows; ++t) {
    const double* before = t == 0 ? start : s.row(t - 1);
    if (before == nullptr) continue;
    EXPECT_LE(placement_detail::placingStep(*s.m, s.c, before, s.row(t)), s.o.share + 1e-9) << "row " << t;
    EXPECT_TRUE(placement_detail::placementWithinLimits(*s.m, s.row(t))) << "row " << t;
    JointVector<double> coupled{};
    std::copy(s.row(t), s.row(t) + s.m->num_joints, coupled.begin());
    applyPassiveCouplings(*s.m, coupled.data());
    for (int j = 0; j < s.m->num_joints; ++j) EXPECT_EQ(coupled[j], s.row(t)[j]) << "row " << t << " joint " << j;
  }
}

TEST(PlacementBlend, BridgesAJumpWithinTheShareOfTheBound) {
  BlendCase s = makeBlendCase();
  const double jump = 3.0 * stepBound(*s.m, s.torso, s.c);
  addJump(s, 60, jump);
  const std::vector<double> before = s.rows;
  int asked = 0;
  const PlacementBlendResult r = blendPlacement(*s.m, s.c, s.o, nullptr, s.rows.data(), s.kept.data(), kRows,
                                                [&](int, const double*, const double*) { return ++asked, true; });
  EXPECT_EQ(r.gaps, 1);
  EXPECT_EQ(r.blended, 1);
  EXPECT_GT(asked, 0);
  expectSmooth(s, nullptr);
  // Only a window around the jump changed, and only in the placing joints.
  int changed = 0;
  for (int t = 0; t < kRows; ++t)
    for (int j = 0; j < s.m->num_joints; ++j) {
      const bool differs = s.row(t)[j] != before[static_cast<std::size_t>(t) * s.m->num_joints + j];
      if (!differs) continue;
      EXPECT_TRUE(placement_detail::isPlacing(*s.m, j) || s.m->joints[j].passive) << "row " << t << " joint " << j;
      EXPECT_GT(t, 30) << "row " << t;
      EXPECT_LT(t, 90) << "row " << t;
      changed += j == s.torso;
    }
  EXPECT_GE(changed, 6);  // a jump of three bounds at half a bound a step: at least 6 steps
  EXPECT_EQ(s.row(0)[s.torso], s.q0[s.torso]);
  EXPECT_EQ(s.row(kRows - 1)[s.torso], s.q0[s.torso] + jump);
}

TEST(PlacementBlend, NoBlendWhereTheArmsReachOnlyThePathsOwnPlacement) {
  BlendCase s = makeBlendCase();
  const double bound = stepBound(*s.m, s.torso, s.c);
  addJump(s, 60, 3.0 * bound);
  // Around the jump the arms reach their targets only with the torso at one
  // of its two ends: every blend passes between them there.
  const double lo = s.q0[s.torso], hi = lo + 3.0 * bound;
  int asked = 0;
  const auto reaches = [&](int t, const double* row, const double*) {
    ++asked;
    const double x = row[s.torso];
    return std::abs(x - lo) < 1e-12 || std::abs(x - hi) < 1e-12 || t < 50 || t > 70;
  };
  const PlacementBlendResult r = blendPlacement(*s.m, s.c, s.o, nullptr, s.rows.data(), s.kept.data(), kRows, reaches);
  EXPECT_EQ(r.gaps, 1);
  EXPECT_EQ(r.blended, 0);
  EXPECT_GT(asked, 0);
  for (int t = 0; t < kRows; ++t) EXPECT_EQ(s.row(t)[s.torso], t < 60 ? lo : hi) << "row " << t;
}

TEST(PlacementBlend, LeavesOutATargetNextToTheGapThatOnlyThePathReaches) {
  BlendCase s = makeBlendCase();
  const double bound = stepBound(*s.m, s.torso, s.c);
  addJump(s, 60, 3.0 * bound);
  // Target 57 is reached only with the torso where the path had it: every
  // window around the jump that fits the share holds it, one after does not.
  const double lo = s.q0[s.torso];
  const auto reaches = [&](int t, const double* row, const double*) { return t != 57 || std::abs(row[s.torso] - lo) < 1e-12; };
  const PlacementBlendResult r = blendPlacement(*s.m, s.c, s.o, nullptr, s.rows.data(), s.kept.data(), kRows, reaches);
  EXPECT_EQ(r.blended, 1);
  expectSmooth(s, nullptr);
  for (int t = 0; t <= 59; ++t) EXPECT_EQ(s.row(t)[s.torso], lo) << "row " << t;
}

TEST(PlacementBlend, BridgesAHoldAndKeepsTheStart) {
  BlendCase s = makeBlendCase();
  const double bound = stepBound(*s.m, s.torso, s.c);
  JointVector<double> start = s.q0;
  start[s.torso] -= 2.0 * bound;  // the first row is a jump from the start
  applyPassiveCouplings(*s.m, start.data());
  addJump(s, 80, 2.0 * bound);
  for (int t = 70; t < 80; ++t) s.kept[t] = 0;  // held: these rows are the stream's last kept one
  for (int t = 70; t < 80; ++t) std::copy(s.row(69), s.row(69) + s.m->num_joints, s.row(t));
  const PlacementBlendResult r = blendPlacement(*s.m, s.c, s.o, start.data(), s.rows.data(), s.kept.data(), kRows,
                                                [](int, const double*, const double*) { return true; });
  EXPECT_EQ(r.gaps, 2);
  EXPECT_EQ(r.blended, 2);
  expectSmooth(s, start.data());
}

TEST(PlacementBlend, WithoutABlendAHoldRepeatsAndAJumpStays) {
  BlendCase s = makeBlendCase();
  const double bound = stepBound(*s.m, s.torso, s.c);
  addJump(s, 60, 3.0 * bound);
  for (int t = 0; t < 10; ++t) s.kept[t] = 0;            // held at the start: no row before them
  for (int t = kRows - 10; t < kRows; ++t) s.kept[t] = 0;  // and at the end: no row after
  for (int t = 0; t < 10; ++t) s.row(t)[s.torso] = 1e3;   // whatever a held row says is not kept
  const PlacementBlendResult r = blendPlacement(*s.m, s.c, s.o, nullptr, s.rows.data(), s.kept.data(), kRows,
                                                [](int, const double*, const double*) { return false; });
  EXPECT_EQ(r.gaps, 3);
  EXPECT_EQ(r.blended, 0);
  for (int t = 0; t < kRows; ++t) {
    const double expected = t < 60 ? s.q0[s.torso] : s.q0[s.torso] + 3.0 * bound;
    EXPECT_EQ(s.row(t)[s.torso], expected) << "row " << t;
  }
}

// No start and no kept row (a stream that never solved a target): nothing
// to blend from or to, and the rows stay as the stream wrote them.
TEST(PlacementBlend, WithoutAStartOrAKeptRowTheRowsStay) {
  BlendCase s = makeBlendCase();
  s.kept.assign(kRows, 0);
  const std::vector<double> before = s.rows;
  int asked = 0;
  const PlacementBlendResult r = blendPlacement(*s.m, s.c, s.o, nullptr, s.rows.data(), s.kept.data(), kRows,
                                                [&](int, const double*, const double*) { return ++asked, true; });
  EXPECT_EQ(r.gaps, 1);
  EXPECT_EQ(r.blended, 0);
  EXPECT_EQ(asked, 0);
  EXPECT_EQ(s.rows, before);
}

// A torso joint that zigzags by half a bound from row to row (a stream's
// per-solve trade): smoothed where the arms follow, left where they do not.
TEST(PlacementSmoothing, TakesOutTheJitterOnlyWhereTheArmsFollow) {
  BlendCase s = makeBlendCase();
  const double bound = stepBound(*s.m, s.torso, s.c);
  for (int t = 0; t < kRows; ++t) {
    s.row(t)[s.torso] += (t % 2 ? 0.25 : -0.25) * bound;
    applyPassiveCouplings(*s.m, s.row(t));
  }
  const std::vector<double> before = s.rows;
  const auto jitter = [&](int from, int to) {  // the largest second difference of the torso joint, over its bound
    double worst = 0;
    for (int t = std::max(from, 1); t + 1 < to; ++t)
      worst = std::max(worst, std::abs(s.row(t + 1)[s.torso] - 2 * s.row(t)[s.torso] + s.row(t - 1)[s.torso]) / bound);
    return worst;
  };
  EXPECT_NEAR(jitter(0, kRows), 1.0, 1e-9);
  // The arms do not follow at rows 60-80 unless the torso stays where it was.
  const auto follows = [&](int t, const double* row, const double*) {
    return t < 60 || t > 80 || row[s.torso] == before[static_cast<std::size_t>(t) * s.m->num_joints + s.torso];
  };
  const int kept = smoothPlacement(*s.m, s.c, 20, nullptr, s.rows.data(), kRows, follows);
  EXPECT_GT(kept, 0);
  EXPECT_LT(jitter(2, 55), 0.1);
  for (int t = 60; t <= 80; ++t)
    EXPECT_EQ(s.row(t)[s.torso], before[static_cast<std::size_t>(t) * s.m->num_joints + s.torso]) << "row " << t;
  EXPECT_EQ(s.row(0)[s.torso], before[s.torso]);  // no start: the first row stays
  EXPECT_EQ(s.row(kRows - 1)[s.torso], before[static_cast<std::size_t>(kRows - 1) * s.m->num_joints + s.torso]);
  expectSmooth(s, nullptr);
}

}  // namespace
}  // namespace hrik
