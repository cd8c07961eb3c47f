#pragma once
// The whole body's residual vector, defined once: its blocks, its size, and
// the sizes TinySolver is instantiated at.
//
//   reach per arm | c2 per joint | c3/c4 per joint | c5 per arm | c1 (3) per arm
//
// A new criterion is a new block here (and its rows in evaluation.cpp and
// the Jacobians); every size below follows.
#include "hrik/criteria/criteria.h"
#include "hrik/model/capacity.h"

namespace hrik {

struct WholeBodyLayout {
  int arms, joints;
  constexpr int reach(int a) const { return a; }
  constexpr int limit(int j) const { return arms + j; }
  constexpr int motion(int j) const { return arms + joints + j; }
  constexpr int singular(int a) const { return arms + 2 * joints + a; }
  constexpr int elbow(int a) const { return 2 * arms + 2 * joints + 3 * a; }
  constexpr int size() const { return elbow(arms); }

  // Each criterion's sum of squared residuals.
  CriteriaValues criteriaOf(const double* r) const {
    CriteriaValues v;
    for (int a = 0; a < arms; ++a) {
      v.reach += r[reach(a)] * r[reach(a)];
      v.singular += r[singular(a)] * r[singular(a)];
      for (int i = 0; i < 3; ++i) v.elbow += r[elbow(a) + i] * r[elbow(a) + i];
    }
    for (int j = 0; j < joints; ++j) v.limits += r[limit(j)] * r[limit(j)], v.motion += r[motion(j)] * r[motion(j)];
    return v;
  }
};

// Optimisation variables: the active joints outside every arm, then one arm
// angle per arm.
constexpr int kMaxBodyParameters = 8;
constexpr int kMaxBodyResiduals = WholeBodyLayout{kMaxArms, kMaxJoints}.size();

// TinySolver's sizes: forming J^T J is residuals x parameters^2, so a model
// that fits runs at the small size. Small: two arms on a torso of up to
// three active and two passive joints (Justin: 3 + 1 and 14 arm joints,
// 5 variables, 46 of the 48 rows).
constexpr int kSmallBodyParameters = 5;
constexpr int kSmallBodyResiduals = WholeBodyLayout{2, 2 * kArmJoints + 5}.size();

}  // namespace hrik
