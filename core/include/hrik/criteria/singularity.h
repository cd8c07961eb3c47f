#pragma once
// c5, singularity avoidance: linear below singular_margin of a singularity
// distance (a sine: the closed forms' own measure in the whole body and the
// single arm, the elbow and wrist angles in the nonlinear baseline). Slope
// over the distance.
#include "hrik/criteria/criteria.h"
#include "hrik/criteria/penalty.h"

namespace hrik {

template <class T>
HRIK_INLINE Penalty<T> singularityPenalty(const T& distance, const Criteria& c) {
  Penalty<T> p = belowMargin(distance, c.singular_margin, c.weight_singular);
  p.active = p.active && c.weight_singular > 0.0;
  return p;
}

}  // namespace hrik
