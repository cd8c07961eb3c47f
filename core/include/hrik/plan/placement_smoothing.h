#pragma once
// Smoothing the path of the joints that place the arms (a torso's): a
// stream's solutions keep every step within the bound, but each solve
// trades the criteria anew, so its torso's steps change from one period to
// the next (accelerations beyond what the interpolator follows, and the
// arms, planned along it, follow the same jitter). Passes over the path
// move each row's placing joints toward the midpoint of its neighbours
// (Gauss-Seidel), a move kept only where the row stays within the limits,
// both its steps within the bound, and every arm still reaches its target
// and continues from the row before and into the row after
// (hrik/plan/placement_blend.h's continues).
//
// Contract: rows as blendPlacement's (n rows of num_joints, passive joints
// coupled on output); start (or null) the row before row 0, never moved;
// the last row never moves. No allocation.
#include <algorithm>

#include "hrik/model/kinematics.h"
#include "hrik/plan/placement_blend.h"

namespace hrik {

// Returns the moves kept.
template <class Continues>
int smoothPlacement(const Model& m, const Continuity& c, int passes, const double* start, double* rows, int n,
                    Continues&& continues) {
  using namespace placement_detail;
  const int nj = m.num_joints;
  const auto row = [&](int t) -> double* { return rows + static_cast<std::size_t>(t) * nj; };
  JointVector<double> moved{};
  int kept = 0;
  for (int pass = 0; pass < passes; ++pass) {
    for (int t = 0; t + 1 < n; ++t) {
      const double* before = t == 0 ? start : row(t - 1);
      if (before == nullptr) continue;
      const double* after = row(t + 1);
      std::copy(row(t), row(t) + nj, moved.begin());
      bool changes = false;
      for (int j = 0; j < nj; ++j)
        if (isPlacing(m, j)) {
          const double mid = 0.5 * (before[j] + after[j]);
          changes = changes || mid != moved[j];
          moved[j] = mid;
        }
      if (!changes) continue;
      applyPassiveCouplings(m, moved.data());
      if (!withinStepBound(placingStep(m, c, before, moved.data())) ||
          !withinStepBound(placingStep(m, c, moved.data(), after)) || !placementWithinLimits(m, moved.data()))
        continue;
      const double* candidate = moved.data();
      if (!continues(t, candidate, before) || !continues(t + 1, after, candidate)) continue;
      std::copy(moved.begin(), moved.begin() + nj, row(t));
      ++kept;
    }
  }
  return kept;
}

}  // namespace hrik
