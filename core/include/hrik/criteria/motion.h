#pragma once
// c3/c4, joint motion: the chord 2 sin(d/2) of a joint's motion d from the
// reference (the previous command), times the motion weight. The chord is
// the angle for small d, smooth and periodic everywhere (a wrapped angle
// jumps at +-pi and stalls LM). c4 raises the weight while the TCP targets
// stand still, so the null space does not drift when nothing asks it to.
#include <algorithm>

#include "hrik/criteria/criteria.h"
#include "hrik/criteria/penalty.h"
#include "hrik/math/fast_sincos.h"
#include "hrik/math/pose.h"

namespace hrik {

// Slope over the joint: weight * cos(d/2).
template <class T>
HRIK_INLINE Penalty<T> motionPenalty(const T& q, double reference, double weight) {
  T sin_half, cos_half;
  sinCos(T(0.5 * (q - reference)), sin_half, cos_half);
  return {(2.0 * weight) * sin_half, weight * cos_half, true};
}

// How far the active targets moved since the previous ones: the largest of
// position plus rotation over the arms; negative if unknown (no previous
// targets, or none for an active arm).
inline double targetMotion(const Pose<double>* const* targets, const Pose<double>* const* previous_targets,
                           int num_arms) {
  if (previous_targets == nullptr) return -1.0;
  double tcp_motion = 0.0;
  for (int a = 0; a < num_arms; ++a) {
    if (targets[a] == nullptr) continue;
    if (previous_targets[a] == nullptr) return -1.0;
    tcp_motion = std::max(tcp_motion, (targets[a]->p - previous_targets[a]->p).norm() +
                                          rotationDistance(targets[a]->R, previous_targets[a]->R));
  }
  return tcp_motion;
}

// c3 + c4 for one solve: weight_motion, plus weight_motion_still scaled down
// by the targets' motion (targetMotion). Only c3 where that is unknown (no
// previous targets, or none for an active arm).
inline double motionWeight(const Criteria& c, double tcp_motion) {
  return c.weight_motion + (tcp_motion >= 0.0 ? c.weight_motion_still / (1.0 + tcp_motion / c.still_scale) : 0.0);
}
inline double motionWeight(const Criteria& c, const Pose<double>* const* targets,
                           const Pose<double>* const* previous_targets, int num_arms) {
  return motionWeight(c, targetMotion(targets, previous_targets, num_arms));
}

}  // namespace hrik
