#pragma once
// The one validity check that tests, tools and benchmarks share: every
// active arm's TCP within tolerance of its target, every passive joint equal
// to its coupling g(q), every joint (passive included) within its limits,
// variable limits evaluated for q.
#include "hrik/model/kinematics.h"

namespace hrik {

struct ValidityTolerances {
  double position = 1e-6;  // metres
  double rotation = 1e-6;  // radians
  double limits = 1e-12;   // radians a joint may sit beyond a limit (rounding)
  double coupling = 1e-12; // radians a passive joint may differ from g(q)
};

struct ValidityReport {
  bool valid = false;
  double position_error = 0;   // worst over the active arms, metres
  double rotation_error = 0;   // worst over the active arms, radians
  double limit_violation = 0;  // worst over all joints, radians (0 inside)
  double coupling_error = 0;   // worst |q_p - g(q)| over the passive joints, radians
  bool finite = false;         // every joint finite
};

// A target a solver may accept: finite, with an orthonormal right-handed
// rotation (to 1e-9).
bool isValidTarget(const Pose<double>& target);

// The input every solver accepts: finite q_init and q_previous (may be null)
// for all joints, and a valid target for every active arm (null: inactive).
bool isValidSolveInput(const Model& m, const Pose<double>* const* targets, const double* q_init,
                       const double* q_previous);

// targets[a]: the TCP target of arm a in the root frame, or nullptr when arm a
// is inactive (then only its limits are checked).
ValidityReport checkValidity(const Model& m, const double* q, const Pose<double>* const* targets,
                             const ValidityTolerances& tol = ValidityTolerances());
// The same into the caller's frames: a solver's preallocated ones (building
// kMaxLinks identity poses per call costs as much as three link frames).
ValidityReport checkValidity(const Model& m, const double* q, const Pose<double>* const* targets,
                             const ValidityTolerances& tol, LinkFrames<double>& frames);

}  // namespace hrik
