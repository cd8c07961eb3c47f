#pragma once
// An arm's joint limits at a configuration, and how much room a
// configuration leaves its arms to them. The room is the
// least share of any arm joint's range to its nearer limit, over the arms
// with a target (armLimitRoom, hrik/srs/arm_acquisition.h, with each joint's
// limits at q, a variable limit included). Where tracking starts or a hold
// ends, a solution with more room runs into a limit later.
#include "hrik/math/pose.h"
#include "hrik/model/model.h"
#include "hrik/srs/arm_search.h"

namespace hrik {

// The limits of arm's joints at q (a variable limit read from q).
ArmLimits armLimitsAt(const Model& m, const Arm& arm, const double* q);

// targets[a] null: arm a does not count. +infinity if no arm counts.
double limitRoom(const Model& m, const double* q, const Pose<double>* const* targets);

}  // namespace hrik
