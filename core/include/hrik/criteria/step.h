#pragma once
// The tracking criteria: what keeps a solve that continues the previous
// command (q_previous) within every joint's step bound (continuity.h).
//
//   c3 while tracking  the motion weight of joint k grows by
//                      weight_tracking_motion per step bound, so a joint
//                      with a small bound (a slow joint) is moved least;
//   c6 step            linear in the step beyond a margin of the bound
//                      (step_margin, step_margin_body in the whole body):
//                      LM pulls a step back before it leaves the bound;
//   c5 while tracking  the arm's shoulder and wrist tilts (tilt.h).
// The step is measured as the chord 2 sin(d/2) of the motion d, like c3, so
// it is smooth and periodic.
#include "hrik/criteria/criteria.h"
#include "hrik/criteria/motion.h"
#include "hrik/criteria/penalty.h"
#include "hrik/math/fast_sincos.h"

namespace hrik {

// c3's weight while tracking, for a joint whose step bound is 1 / inv_step_bound:
// the solve's motion weight (c3, with c4 where it applies) plus the tracking term.
inline double trackingMotionWeight(const Criteria& c, double motion_weight, double inv_step_bound) {
  return motion_weight + c.weight_tracking_motion * inv_step_bound;
}

// c6 of one joint: weight_step * (|chord| / bound - margin) beyond the
// margin (step_margin or step_margin_body); slope over the joint.
template <class T>
HRIK_INLINE Penalty<T> stepPenalty(const T& q, double reference, double inv_step_bound, double margin,
                                   const Criteria& c) {
  T sin_half, cos_half;
  sinCos(T(0.5 * (q - reference)), sin_half, cos_half);
  const bool negative = sin_half < 0.0;
  const T x = T(2.0 * inv_step_bound) * (negative ? T(-sin_half) : sin_half);
  if (!(x > margin) || c.weight_step <= 0.0) return {};
  const T slope = T(c.weight_step * inv_step_bound) * (negative ? T(-cos_half) : cos_half);
  return {T(c.weight_step) * (x - margin), slope, true};
}

// c3 and c6 of one joint in one residual (the whole body's motion row while
// tracking): c3 with its tracking weight, plus c6 signed like the motion, so
// the two add up and the row's square is at least the sum of theirs.
template <class T>
HRIK_INLINE Penalty<T> trackingMotionPenalty(const T& q, double reference, double motion_weight, double inv_step_bound,
                                             const Criteria& c) {
  Penalty<T> p = motionPenalty(q, reference, trackingMotionWeight(c, motion_weight, inv_step_bound));
  const Penalty<T> step = stepPenalty(q, reference, inv_step_bound, c.step_margin_body, c);
  if (step.active) {
    // stepPenalty's value is |.|, its slope signed: flip both where q < reference.
    const bool negative = q < reference;
    p.value += negative ? T(-step.value) : step.value;
    p.slope += negative ? T(-step.slope) : step.slope;
  }
  return p;
}

}  // namespace hrik
