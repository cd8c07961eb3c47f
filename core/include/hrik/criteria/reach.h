#pragma once
// The whole body's reach measure, per arm: weight_reach * max(0, excess +
// reach_margin), with excess the metres by which the wrist centre lies
// outside the arm's reachable shell. Steep and aimed a margin inside, so LM
// walks back from torso poses where a wrist cannot be reached and no other
// criterion's pull can hold an iterate just outside. Slope over the excess.
#include <algorithm>

#include "hrik/criteria/criteria.h"
#include "hrik/criteria/penalty.h"

namespace hrik {

HRIK_INLINE Penalty<double> reachPenalty(double excess, const Criteria& c) {
  const double x = excess + c.reach_margin;
  return {c.weight_reach * std::max(0.0, x), x > 0.0 ? c.weight_reach : 0.0, c.weight_reach > 0.0 && x > 0.0};
}

}  // namespace hrik
