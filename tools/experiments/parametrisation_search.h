#pragma once
// The three parametrisations of an S-R-S arm's redundancy side by side (joint 1 held fixed, joint 3 held fixed, the arm angle), each
// as a complete search over its own feasible set, coarse to fine from the
// initial configuration's value of the parameter. For a fixed joint the set
// searched is its closed-form feasible set (feasibleSet(): where the
// shoulder subproblem has a solution) intersected with that joint's limits;
// the arm angle has no gaps on an orthogonal shoulder, so its whole circle
// is searched and its limits are only known after each solve. The same
// steps as searchArmAngle (hrik/srs/arm_search.h: elbow limits, then
// shoulder limits, then wrist) keep the comparison about the parametrisation
// alone.
#include "hrik/srs/analysis.h"
#include "hrik/srs/arm_search.h"

namespace hrik::experiment {

struct ParametrisationSearch {
  bool found = false;
  int samples = 0;  // parameter values tried
  ArmSolution<double> solution;
};

// q_init: the arm's seven joints (start value and preferred branch);
// 2^levels samples at most.
ParametrisationSearch searchParametrisation(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                                            const ArmLimits& limits, ArmAlgorithm algorithm, const double* q_init,
                                            int levels);

}  // namespace hrik::experiment
