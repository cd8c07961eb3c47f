#pragma once
// Making the path of the joints that place the arms (a torso's) smooth
// across its gaps: where a path of whole configurations (a stream's
// solutions) holds, or jumps by more than the step bound in a placing
// joint, the placing joints are blended between two kept rows around the
// gap (anchors), a cubic Hermite curve that meets each anchor at its own
// motion, widened until every step of the curve lies within a share of the
// bound, every placing and passive joint stays within its limits, and every
// arm still reaches every target in between. The arms' joints of a blended
// row are left as they were: the arms are planned along the result
// afterwards (hrik/plan/whole_body_path_planner.h).
//
// Contract:
// - rows: n rows of num_joints (passive joints coupled on output); kept[t]
//   says whether row t is a configuration to keep (a valid solution), else
//   it is replaced (a blend) or repeats the row before it (no blend found).
// - start (or null): a row before row 0 that is kept and never changed.
// - continues(t, row, row_before): whether every arm reaches target t with
//   its base placed by row's placing joints, and can get there from the
//   placement of row_before (target t - 1) within its step bound, as far as
//   the placement decides that (an elbow, which the placement and the
//   target alone fix); asked for each step of a blend, the one into its
//   last anchor too.
// - No allocation; the work is bounded by the gaps and max_blend (each gap
//   tries windows widened by 2w targets, w = 0, 1, 2, 4, ... up to
//   max_blend: w on each side, then 2w before it, then 2w after).
#include <algorithm>
#include <cmath>

#include "hrik/model/kinematics.h"
#include "hrik/model/model.h"
#include "hrik/solve/continuity.h"

namespace hrik {

struct PlacementBlendOptions {
  double share = 0.5;   // of each placing joint's step bound, a blend's steps at most
  int max_blend = 256;  // half the targets a window may widen by around its gap
};

struct PlacementBlendResult {
  int gaps = 0;     // holds and jumps of the placing joints found
  int blended = 0;  // of those, bridged by a blend
};

namespace placement_detail {

// Whether joint j places the arms: active and in no arm.
inline bool isPlacing(const Model& m, int j) {
  if (m.joints[j].passive) return false;
  for (int a = 0; a < m.num_arms; ++a)
    for (int k = 0; k < kArmJoints; ++k)
      if (m.arms[a].joint[k] == j) return false;
  return true;
}

inline bool inArm(const Model& m, int j) { return !m.joints[j].passive && !isPlacing(m, j); }

// The placing joints' largest step between two rows, over each one's bound.
inline double placingStep(const Model& m, const Continuity& c, const double* a, const double* b) {
  double worst = 0.0;
  for (int j = 0; j < m.num_joints; ++j)
    if (isPlacing(m, j)) {
      const double d = std::abs(a[j] - b[j]) / stepBound(m, j, c);
      if (d > worst || std::isnan(d)) worst = d;  // a NaN step stays, as in largestStep
    }
  return worst;
}

// Every joint that is not an arm's within its limits (variable ones too).
inline bool placementWithinLimits(const Model& m, const double* row) {
  for (int j = 0; j < m.num_joints; ++j) {
    if (inArm(m, j)) continue;
    const JointRange r = jointLimits(m, j, row);
    if (!(row[j] >= r.lower && row[j] <= r.upper)) return false;
  }
  return true;
}

}  // namespace placement_detail

template <class Continues>
PlacementBlendResult blendPlacement(const Model& m, const Continuity& c, const PlacementBlendOptions& o,
                                    const double* start, double* rows, const char* kept, int n, Continues&& continues) {
  using namespace placement_detail;
  PlacementBlendResult result;
  const int nj = m.num_joints;
  // Options taken within range: a share in (0, 1] of the bound, windows of
  // at most 2^20 targets a side.
  const double share = o.share > 0.0 ? std::min(o.share, 1.0) : PlacementBlendOptions().share;
  const int max_blend = std::clamp(o.max_blend, 0, 1 << 20);
  const auto row = [&](int t) -> double* { return rows + static_cast<std::size_t>(t) * nj; };
  // Row t, t = -1 the start.
  const auto at = [&](int t) -> const double* { return t < 0 ? start : row(t); };
  const auto isKept = [&](int t) { return t < 0 ? start != nullptr : t < n && kept[t] != 0; };
  const auto followsOn = [&](int t) {  // row t is kept and a step within the bound from the row before
    return isKept(t) && (t == 0 && start == nullptr ? true : isKept(t - 1) && withinStepBound(placingStep(m, c, at(t - 1), at(t))));
  };
  const int lowest = start ? -1 : 0;
  // A placing joint's motion per target at anchor t along the path (from
  // t - 1 for dir -1, to t + 1 for dir 1), within the blend's share of its
  // bound; zero where that neighbour is not a step of the path.
  const auto motion = [&](int t, int dir, int j) {
    const int u = t + dir;
    if (u < lowest || u >= n || !isKept(u) || !withinStepBound(placingStep(m, c, at(std::min(t, u)), at(std::max(t, u)))))
      return 0.0;
    const double cap = share * stepBound(m, j, c);
    return std::clamp((at(u)[j] - at(t)[j]) * dir, -cap, cap);
  };
  JointVector<double> prev{}, here{};
  // The curve's row a + i (0 < i < N) into here.
  const auto curve = [&](int a, int b, int i, double* out) {
    const int N = b - a;
    const double s = static_cast<double>(i) / N, s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    if (out != row(a + i)) std::copy(row(a + i), row(a + i) + nj, out);
    for (int j = 0; j < nj; ++j)
      if (isPlacing(m, j))
        out[j] = h00 * at(a)[j] + h10 * N * motion(a, -1, j) + h01 * at(b)[j] + h11 * N * motion(b, 1, j);
    applyPassiveCouplings(m, out);
  };
  // Each step of the blend between anchors a and b, into anchor b too:
  // visit(i, row a + i, the row before it); false at the first that fails.
  const auto everyStep = [&](int a, int b, const auto& visit) {
    std::copy(at(a), at(a) + nj, prev.begin());
    for (int i = 1; i <= b - a; ++i) {
      if (i < b - a)
        curve(a, b, i, here.data());
      else
        std::copy(at(b), at(b) + nj, here.begin());
      if (!visit(i, static_cast<const double*>(here.data()), static_cast<const double*>(prev.data()))) return false;
      prev = here;
    }
    return true;
  };
  // Whether the blend between anchors a and b passes every test (the cheap
  // ones over every step first).
  const auto fits = [&](int a, int b) {
    return everyStep(a, b, [&](int i, const double* r, const double* before) {
             return placingStep(m, c, before, r) <= share + 1e-9 && (i == b - a || placementWithinLimits(m, r));
           }) &&
           everyStep(a, b, [&](int i, const double* r, const double* before) { return continues(a + i, r, before); });
  };

  int floor_anchor = lowest;  // no blend reaches back before the last one's end
  for (int t = 0; t < n;) {
    if (followsOn(t)) {
      ++t;
      continue;
    }
    ++result.gaps;
    int b0 = t;  // the first kept row at or after the gap
    while (b0 < n && !isKept(b0)) ++b0;
    const int a0 = t - 1;  // the last row before it (kept, or none)
    bool done = false;
    if (a0 >= lowest && b0 < n) {
      // Each width three ways: around the gap, then all of it before the
      // gap or all after (a target next to it the arms reach only where
      // the path was is left out).
      for (int w = 0; !done && w <= max_blend; w = w == 0 ? 1 : 2 * w) {
        for (int side = 0; side < 3 && !done; ++side) {
          if (w == 0 && side > 0) break;
          const int before = side == 0 ? w : side == 1 ? 2 * w : 0, after = 2 * w - before;
          const int a = std::max(floor_anchor, a0 - before);
          int b = std::min(n - 1, b0 + after);
          while (b < n && !isKept(b)) ++b;
          if (b >= n || !fits(a, b)) continue;
          for (int i = 1; i < b - a; ++i) curve(a, b, i, row(a + i));
          floor_anchor = b;
          t = b + 1;
          done = true;
        }
      }
    }
    if (done) {
      ++result.blended;
      continue;
    }
    // No blend: a hold repeats the row before it (the start's placement, or
    // the first kept row's before any; with neither, the rows stay as they
    // are), a jump stays.
    if (a0 < lowest) {
      if (b0 < n)
        for (int u = 0; u < b0; ++u) std::copy(row(b0), row(b0) + nj, row(u));
    } else {
      for (int u = t; u < b0; ++u) std::copy(at(u - 1), at(u - 1) + nj, row(u));
    }
    floor_anchor = std::max(floor_anchor, std::min(b0, n - 1));
    t = b0 + 1;
  }
  return result;
}

}  // namespace hrik
