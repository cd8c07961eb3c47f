#pragma once
// What every solver returns (ArmIkSolver adds its arm's details).
#include <chrono>

#include "hrik/criteria/criteria.h"
#include "hrik/model/validity.h"
#include "hrik/solve/status.h"

namespace hrik {

struct SolveResult {
  JointVector<double> q{};  // all joints, passive ones recoupled
  SolveStatus status = SolveStatus::kInvalidInput;
  int iterations = 0;       // LM iterations, all runs together
  int restarts = 0;         // restarts that ran (the whole body's restart variant)
  int restarts_allowed = 0; // the restarts this solve could spend (configured, within the budget):
                            // kNoValidSolution with restarts == restarts_allowed spent them all
  // Tracking (q_previous given): the largest joint step from q_previous as a
  // fraction of that joint's step bound (hrik/solve/continuity.h); above 1
  // only with kReconfiguration or an invalid result. 0 without q_previous.
  double step = 0;
  // Tracking: the warm start found no valid continuation within the bound,
  // and the local search near the last command ran (the costly part of a
  // tracking solve, hundreds of microseconds).
  bool searched_locally = false;
  // The budget's deadline stopped a search (a stage skipped or ended early):
  // a reconfiguration or kNoValidSolution may have a better answer than
  // this, which a complete search would have found.
  bool cut_short = false;
  // Each criterion at q (zeros from the nonlinear baseline; the whole body:
  // at LM's best point, before a local search or an acquisition moved arms).
  CriteriaValues criteria;
  ValidityReport report;    // TCP errors, limit and coupling violations of q
  std::chrono::nanoseconds solve_time{0};  // steady clock over the whole solve; set by hrik::Solver
};

}  // namespace hrik
