#pragma once
// An arm's joint limits at a configuration, and how much room a
// configuration leaves to them: the least share of any arm joint's range to
// its nearer limit, over the arms with a target (armLimitRoom,
// hrik/srs/arm_acquisition.h, with each joint's limits at q, a variable limit
// included). Where tracking starts or a hold ends, a solution with more room
// runs into a limit later.
#include "hrik/math/pose.h"
#include "hrik/model/model.h"
#include "hrik/srs/arm_search.h"

namespace hrik {

// The limits of arm's joints at q (a variable limit read from q).
ArmLimits armLimitsAt(const Model& m, const Arm& arm, const double* q);

// targets[a] null: arm a does not count. +infinity if no arm counts.
double limitRoom(const Model& m, const double* q, const Pose<double>* const* targets);

// An elbow's bend counts as room at this share of its sine (the sine of the
// elbow's angle from straight): bent by 30 deg, as much as a joint a quarter
// of its range from its limits. Straight, the elbow turns fast for any target
// motion away from the shoulder.
constexpr double kElbowBendShare = 0.5;

// The room the whole body's start leaves (an acquisition's measure): the
// least of limitRoom, the same share for every active joint outside the arms
// (the torso's), and kElbowBendShare times each arm with a target's elbow
// bend at q's torso (0 where the target is out of its reach).
double startRoom(const Model& m, const double* q, const Pose<double>* const* targets);
// The part of startRoom that the arms' joints do not change: the torso's
// joints and the elbows, which the torso and the targets fix.
double torsoAndElbowRoom(const Model& m, const double* q, const Pose<double>* const* targets);

}  // namespace hrik
