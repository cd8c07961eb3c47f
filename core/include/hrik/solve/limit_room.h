#pragma once
// How much room a configuration leaves its arms to their joint limits: the
// least share of any arm joint's range to its nearer limit, over the arms
// with a target (armLimitRoom, hrik/srs/arm_acquisition.h, with each joint's
// limits at q, a variable limit included). Where tracking starts or a hold
// ends, a solution with more room runs into a limit later.
#include "hrik/math/pose.h"
#include "hrik/model/model.h"

namespace hrik {

// targets[a] null: arm a does not count. +infinity if no arm counts.
double limitRoom(const Model& m, const double* q, const Pose<double>* const* targets);

}  // namespace hrik
