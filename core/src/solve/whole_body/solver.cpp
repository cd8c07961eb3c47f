// TinySolver forms J^T J (Justin: 5 x 5 over 48 rows) with Eigen's blocked
// GEMM, whose packing costs more than the product at this size; the
// coefficient-based product is far cheaper (docs/architecture.md). Must
// precede every Eigen include (so this file skips the precompiled header);
// TinySolver is instantiated in this file only.
#ifdef EIGEN_CORE_H
#error "Eigen was included before EIGEN_GEMM_TO_COEFFBASED_THRESHOLD: the threshold would not apply"
#endif
#define EIGEN_GEMM_TO_COEFFBASED_THRESHOLD 128
#include "hrik/solve/whole_body_solver.h"

#include <algorithm>

namespace hrik {

namespace {

WholeBodyProblem::Setup setupOf(const WholeBodyOptions& o, const Continuity& continuity) {
  WholeBodyProblem::Setup s;
  s.derivatives = o.derivatives;
  s.difference_step = o.difference_step;
  s.continuity = continuity;
  return s;
}

}  // namespace

WholeBodySolver::WholeBodySolver(const Model& model, const WholeBodyOptions& options, const Criteria& criteria,
                                 const Continuity& continuity)
    : model_(model),
      options_(options),
      continuity_(continuity),
      max_iterations_(options.max_iterations),
      restarts_(options.restarts),
      small_(problem_, LastJacobian::kSkip),
      large_(problem_, LastJacobian::kSkip) {
  if (!problem_.configure(model_, setupOf(options, continuity), criteria)) return;  // not covered: valid_ stays false
  valid_ = true;
  use_small_ = problem_.numVariables() <= kSmallBodyParameters && problem_.numResiduals() <= kSmallBodyResiduals;
  const LmStopRule rule{options.max_iterations, options.cost_change_tolerance, options.step_tolerance};
  applyStopRule(rule, lm_small_.options);
  applyStopRule(rule, lm_large_.options);
}

void WholeBodySolver::setBudget(const SolveBudget& budget) {
  max_iterations_ = budget.iterationsWithin(options_.max_iterations);
  restarts_ = budget.restartsWithin(options_.restarts);
  deadline_.watch(budget.deadline);
  acquire_ = budget.acquire;
  lm_small_.options.max_num_iterations = lm_large_.options.max_num_iterations = max_iterations_;
}

namespace {

template <class Function>
int runAtSize(ceres::TinySolver<Function>& lm, Function& f, Eigen::Matrix<double, kMaxBodyParameters, 1>& x,
              bool forget) {
  constexpr int P = Function::NUM_PARAMETERS;
  Eigen::Matrix<double, P, 1> xs = x.template head<P>();
  if (forget) f.forget();
  const int iterations = runLm(lm, f, xs);
  x.template head<P>() = xs;
  return iterations;
}

}  // namespace

void WholeBodySolver::runLm(Variables& x, bool forget, SolveResult& r) {
  r.iterations += use_small_ ? runAtSize(lm_small_, small_, x, forget) : runAtSize(lm_large_, large_, x, forget);
}

void WholeBodySolver::recover(Variables& x, SolveResult& r) {
  // Not yet valid (e.g. a wrist out of reach for the initial torso): go on
  // from the best point, a bounded number of rounds. A round that found no
  // better point leaves the next one starting where it started, and the
  // solve is deterministic: it would only repeat itself, so stop. The first
  // round runs whatever the deadline (a bounded LM run), the others only
  // before it.
  const whole_body::BestPoint& best = problem_.best();
  for (int round = 0; round < options_.max_recovery_rounds && !best.valid(); ++round) {
    if (round > 0 && pastDeadline()) break;
    for (int i = 0; i < kMaxBodyParameters; ++i) x(i) = best.x[i];
    const int updates = best.updates;
    runLm(x, false, r);
    if (best.updates == updates) break;
  }
}

const SolveResult& WholeBodySolver::solve(const Pose<double>* const* targets, const double* q_init,
                                          const double* q_previous, const Pose<double>* const* previous_targets) {
  SolveResult& r = result_;
  r = SolveResult();
  deadline_.startSolve();
  for (int j = 0; j < model_.num_joints; ++j) r.q[j] = q_init[j];
  if (!valid_ || !isValidSolveInput(model_, targets, q_init, q_previous)) {
    r.status = SolveStatus::kInvalidInput;
    return r;
  }
  Variables x, x0;
  problem_.prepare(targets, q_init, q_previous, previous_targets, x.data());
  r.restarts_allowed = restarts_;
  if (problem_.wristBeyondEveryTorsoPose()) {  // no search can help: say so at once
    r.q = problem_.solveData().held;
    r.report = checkValidity(model_, r.q.data(), targets, options_.tolerances, check_frames_);
    r.status = SolveStatus::kOutOfReach;
    return r;
  }
  x0 = x;
  runLm(x, true, r);                               // 1. from the initial configuration
  recover(x, r);                                   // 2. from the best point
  const whole_body::BestPoint& best = problem_.best();
  if (q_previous != nullptr && best.reached && !best.within && options_.restoration_rounds > 0 && !pastDeadline()) {
    for (int i = 0; i < kMaxBodyParameters; ++i) x(i) = best.x[i];
    problem_.restoreLimits(x.data(), options_.restoration_rounds);  // 3. LM's point back into the limits
  }
  r.q = best.q;  // the best point evaluated: never one that traded a TCP away
  r.criteria = best.criteria;
  bool continued = false;
  if (q_previous != nullptr && (!best.valid() || !withinStepBound(largestStep(model_, r.q.data(), q_previous, continuity_))) &&
      !pastDeadline()) {
    JointVector<double> local{};  // zeros beyond num_joints, as every result
    r.searched_locally = true;
    if (continueLocally(targets, q_init, q_previous, r.q.data(), local)) r.q = local, continued = true;  // 4. near the last command
    // 5. reach first: LM again without the tracking criteria. Whatever the
    // deadline (a bounded LM run): where the local search ran out of time,
    // this is what still finds a valid result.
    if (!continued && !best.valid()) {
      problem_.stopTracking();
      x = x0;
      runLm(x, true, r);
      recover(x, r);
      r.q = best.q;
      r.criteria = best.criteria;
    }
  }
  if (!continued && restarts_ > 0 && !best.valid()) {  // 6. from other torso poses
    restart(r);
    r.q = best.q;
    r.criteria = best.criteria;
  }
  if (q_previous == nullptr && acquire_ && options_.acquisition_levels > 0 && best.valid()) acquisitionStart(targets, r.q);
  r.report = checkValidity(model_, r.q.data(), targets, options_.tolerances, check_frames_);
  if (q_previous != nullptr) r.step = largestStep(model_, r.q.data(), q_previous, continuity_);
  r.status = statusOf(r.report.valid, r.step);
  r.cut_short = deadline_.tripped();
  return r;
}

}  // namespace hrik
