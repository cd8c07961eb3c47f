#pragma once
// Vocabulary of the S-R-S closed forms: which joint is held fixed (or the arm
// angle), which of the 8 solution branches, and how a solve went.
#include <array>
#include <cstdint>

#include "hrik/model/capacity.h"

namespace hrik {

// The redundancy parameter of a 7-DoF S-R-S arm: one joint held at a given
// value, or the arm angle (the angle of the
// shoulder-elbow-wrist plane about the shoulder-wrist line), which has no
// existence gaps over the self-motion.
enum class ArmAlgorithm : std::uint8_t { kFixedJoint1, kFixedJoint2, kFixedJoint3, kArmAngle };
constexpr int kNumArmAlgorithms = 4;
constexpr std::array<ArmAlgorithm, kNumArmAlgorithms> kAllArmAlgorithms = {
    ArmAlgorithm::kFixedJoint1, ArmAlgorithm::kFixedJoint2, ArmAlgorithm::kFixedJoint3,
    ArmAlgorithm::kArmAngle};

inline const char* toString(ArmAlgorithm a) {
  switch (a) {
    case ArmAlgorithm::kFixedJoint1: return "fixed-joint-1";
    case ArmAlgorithm::kFixedJoint2: return "fixed-joint-2";
    case ArmAlgorithm::kFixedJoint3: return "fixed-joint-3";
    case ArmAlgorithm::kArmAngle: return "arm-angle";
  }
  return "?";
}

// Index of the arm joint held fixed, or -1 for the arm angle.
inline int fixedJointIndex(ArmAlgorithm a) {
  return a == ArmAlgorithm::kArmAngle ? -1 : static_cast<int>(a);
}

// Signs choosing among the (up to) 8 closed-form solutions: shoulder and
// wrist pick the root of their two-axis subproblem, elbow the sign of the
// elbow angle relative to its phase.
struct ArmBranch {
  int shoulder = 1, elbow = 1, wrist = 1;
  int index() const { return (shoulder < 0 ? 4 : 0) + (elbow < 0 ? 2 : 0) + (wrist < 0 ? 1 : 0); }
  static ArmBranch fromIndex(int i) {
    return {(i & 4) ? -1 : 1, (i & 2) ? -1 : 1, (i & 1) ? -1 : 1};
  }
  bool operator==(const ArmBranch& o) const { return index() == o.index(); }
};
constexpr int kNumArmBranches = 8;

enum class ArmStatus : std::uint8_t {
  kSolved,                // all seven joints found, TCP exact
  kNearSingular,          // found and exact, but within the singular threshold
  kOutOfReach,            // shoulder-wrist distance outside the reachable shell
  kFixedJointInfeasible,  // no solution for this value of the redundancy parameter (the
                          // k < 0 case): a fixed joint's value, or an arm angle on a
                          // skewed (non-orthogonal) shoulder
  kWristInfeasible,       // orientation outside the wrist's range (skewed wrists only)
};

inline const char* toString(ArmStatus s) {
  switch (s) {
    case ArmStatus::kSolved: return "solved";
    case ArmStatus::kNearSingular: return "near-singular";
    case ArmStatus::kOutOfReach: return "out-of-reach";
    case ArmStatus::kFixedJointInfeasible: return "fixed-joint-infeasible";
    case ArmStatus::kWristInfeasible: return "wrist-infeasible";
  }
  return "?";
}

inline bool reachesTarget(ArmStatus s) {
  return s == ArmStatus::kSolved || s == ArmStatus::kNearSingular;
}

struct ArmSolveOptions {
  // Sine of the angle to a degeneracy below which a solution is flagged
  // near-singular: the TCP stays exact, but the joints along the degenerate
  // direction lose digits (error ~ 1e-16 / distance^2, 1e-10 rad here).
  double singular_threshold = 1e-3;
  double reach_tolerance = 1e-12;       // metres beyond the reachable shell
  double feasibility_tolerance = 1e-12; // normalised k below zero
};

template <class T>
struct ArmSolution {
  std::array<T, kArmJoints> q;
  std::array<T, kArmJoints> cos_q, sin_q;  // as the closed form computed them (no second sin/cos)
  ArmStatus status = ArmStatus::kSolved;
  T reach_excess;          // metres outside the reachable shell; <= 0 inside
  T feasibility;           // k of the shoulder subproblem: < 0 infeasible (sign only; unbounded below)
  T wrist_feasibility;     // the same for the wrist subproblem
  T singularity_distance;  // sine of the angle to the nearest degeneracy used
};

}  // namespace hrik
