#pragma once
// Tracking: how far a joint may move in one solve. A solve given the
// previous command (q_previous) continues it: every joint within its step
// bound, min(max_step, velocity_share * velocity limit * period), or the
// result is a flagged reconfiguration (SolveStatus::kReconfiguration). The
// benchmarks' "jump" is a step beyond this same bound at the defaults (the
// whole velocity limit), so what the solvers promise and what the figures
// count are one definition.
#include <algorithm>
#include <cmath>

#include "hrik/math/scalar.h"
#include "hrik/model/model.h"
#include "hrik/solve/status.h"

namespace hrik {

struct Continuity {
  double period = 0.01;   // seconds between solves (the IK period)
  double max_step = 0.1;  // radians: no joint moves further in one solve, however fast it may go
  // The share of each joint's velocity limit the solves may ask for. Below 1,
  // the interpolator behind them has speed left to catch up with a goal whose
  // speed jumped (it accelerates within its limit, the goals need not): the
  // commands stay closer to the path, for more flagged reconfigurations
  // where the path needs that speed (docs/tracking.md).
  double velocity_share = 1.0;
};

// Joint j's step bound (radians): max_step, or less where the velocity limit's
// share over one period is less.
inline double stepBound(const Model& m, int j, const Continuity& c) {
  const double v = m.joints[j].velocity;
  return std::isfinite(v) && v > 0.0 ? std::min(c.max_step, c.velocity_share * v * c.period) : c.max_step;
}

// The largest |q_j - q_previous_j| / stepBound over the active joints
// (passive joints follow their couplings and are not counted); NaN if an
// active joint is NaN, so that withinStepBound rejects it.
inline double largestStep(const Model& m, const double* q, const double* q_previous, const Continuity& c) {
  double worst = 0.0;
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive) continue;
    const double d = std::abs(q[j] - q_previous[j]) / stepBound(m, j, c);
    if (d > worst || std::isnan(d)) worst = d;  // a NaN step stays
  }
  return worst;
}

// A step (as largestStep measures it) within the bound, up to rounding: a
// joint moved exactly to its bound (a clamp) must not count as a jump.
inline bool withinStepBound(double step) { return step <= 1.0 + 1e-9; }

// How a solve that ended with a result of that validity and step ends (step
// 0 without q_previous): the one rule by which a valid result beyond the
// bound is a flagged reconfiguration, never kSolved.
inline SolveStatus statusOf(bool valid, double step) {
  if (!valid) return SolveStatus::kNoValidSolution;
  return withinStepBound(step) ? SolveStatus::kSolved : SolveStatus::kReconfiguration;
}

// Where a solve that tracks moving targets starts (its q_init): the last
// solution moved on by its last step. At a singular crossing both
// continuations are about one step from the last solution; the motion
// continued tells the path's from the bounce back. An arm without a target
// (targets[a] null) stays where the last solution has it.
inline void continueMotion(const Model& m, const double* last, const double* last_step,
                           const Pose<double>* const* targets, double* q_init) {
  for (int j = 0; j < m.num_joints; ++j) q_init[j] = last[j] + last_step[j];
  for (int a = 0; a < m.num_arms; ++a)
    if (targets[a] == nullptr)
      for (int k = 0; k < kArmJoints; ++k) q_init[m.arms[a].joint[k]] = last[m.arms[a].joint[k]];
}

}  // namespace hrik
