#pragma once
// c2, joint limits: a joint `gap` radians from its nearer limit (negative
// beyond it) costs weight_limits (while tracking in the whole body
// weight_tracking_limits_body) * (margin - gap) / margin within the margin
// and, for the solvers whose LM must walk back from beyond a limit, another
// weight_beyond_limit per radian beyond it. Variable limits are evaluated at
// the configuration at hand, so the gap also moves with the joint a limit
// table reads.
#include "hrik/criteria/criteria.h"
#include "hrik/criteria/penalty.h"
#include "hrik/model/kinematics.h"

namespace hrik {

// kSteep: the whole body and the nonlinear baseline. kFlat: the single-arm
// solver, whose complete search (not its LM) keeps results within the limits.
enum class BeyondLimit : bool { kFlat, kSteep };

// weight: c2's within the margin (weight_limits, or the whole body's while
// tracking: limitWeight).
template <class T>
HRIK_INLINE Penalty<T> limitPenalty(const T& gap, const Criteria& c, BeyondLimit beyond, double weight) {
  Penalty<T> p = belowMargin(gap, c.limit_margin, weight);
  if (beyond == BeyondLimit::kSteep && gap < 0.0) {
    p.value += -c.weight_beyond_limit * gap;
    p.slope = T(-(weight / c.limit_margin + c.weight_beyond_limit));
  }
  return p;
}
template <class T>
HRIK_INLINE Penalty<T> limitPenalty(const T& gap, const Criteria& c, BeyondLimit beyond = BeyondLimit::kSteep) {
  return limitPenalty(gap, c, beyond, c.weight_limits);
}

// c2's weight in the whole body: stronger while tracking, where the torso's
// freedom lets an arm joint drift onto its limit and the path then needs a
// self-motion faster than the step bound.
inline double limitWeight(const Criteria& c, bool tracking) {
  return tracking ? c.weight_tracking_limits_body : c.weight_limits;
}

// Radians: where a solver that puts a joint back inside its limit puts it.
constexpr double kLimitInside = 1e-4;

// The gap of q to the nearer of fixed limits.
template <class T>
HRIK_INLINE T limitGap(const T& q, double lower, double upper) {
  const T below = q - lower, above = upper - q;
  return below < above ? below : above;
}

// The gap of joint j at q (variable limits included) and its gradient: `own`
// (+1 at the lower limit, -1 at the upper) over q_j, and `source_slope` over
// q_source, the joint a limit table reads (-1: a static limit).
struct LimitGap {
  double gap;
  double own;
  int source;
  double source_slope;
};
HRIK_INLINE LimitGap limitGapOf(const Model& m, int j, const double* q) {
  const JointRangeSlopes lim = jointLimitSlopes(m, j, q);
  const double below = q[j] - lim.range.lower, above = lim.range.upper - q[j];
  if (below <= above) return {below, 1.0, lim.lower_source, -lim.lower_slope};
  return {above, -1.0, lim.upper_source, lim.upper_slope};
}

}  // namespace hrik
