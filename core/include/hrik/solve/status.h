#pragma once
// How a solve ended: the one vocabulary of every solver (ArmIkSolver,
// WholeBodySolver, NonlinearSolver, Solver). The real-time runtime maps it
// once to the LCM status constants (hrik_rt/messages.h: targetStatusOf).
// A new status is one enumerator here, one case in toString and one in that
// mapping (a new LCM constant if the robot program must tell it apart).
//
// Not to be confused with ArmStatus (srs/types.h): how one closed-form
// evaluation of one arm went (near-singular, fixed joint infeasible, ...),
// which the solvers read while they search.
#include <cstdint>

namespace hrik {

enum class SolveStatus : std::uint8_t {
  kSolved,           // valid: every active TCP within tolerance, every joint within its limits
  kReconfiguration,  // valid as kSolved, but tracking found none within the step bound of q_previous:
                     // some joint moves further than one IK period allows (a jump the program must see)
  kNoValidSolution,  // not valid; q is the solver's best attempt (finite)
  kOutOfReach,       // proved before any iteration: no arm angle reaches the target (single arm), or
                     // no torso pose within the limits brings some wrist within reach (whole body, a
                     // conservative bound: hrik/model/reach_bound.h); q is q_init, passive recoupled
  kInvalidInput,     // non-finite values, a non-orthonormal rotation, or a solver that is not valid()
};

inline const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSolved: return "solved";
    case SolveStatus::kReconfiguration: return "reconfiguration";
    case SolveStatus::kNoValidSolution: return "no-valid-solution";
    case SolveStatus::kOutOfReach: return "out-of-reach";
    case SolveStatus::kInvalidInput: return "invalid-input";
  }
  return "?";
}

// q reaches every active target within the limits (a reconfiguration too).
inline bool isValid(SolveStatus s) { return s == SolveStatus::kSolved || s == SolveStatus::kReconfiguration; }

}  // namespace hrik
