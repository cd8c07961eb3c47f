#include "hrik/solve/nonlinear_solver.h"

#include <cmath>

namespace hrik {

NonlinearSolver::NonlinearSolver(const Model& model, const NonlinearOptions& options, const Criteria& criteria)
    : model_(model), options_(options), criteria_(criteria), problem_(model_, options_, criteria_) {
  applyStopRule({options.max_iterations, options.cost_change_tolerance, options.step_tolerance,
                 options.gradient_tolerance},
                lm_.options);
  lm_.options.initial_trust_region_radius = options.initial_trust_region_radius;
  valid_ = model.num_arms > 0 && model.num_arms <= kMaxArms && model.num_joints <= kNonlinearParameters &&
           model.num_passive <= kMaxPassiveJoints && nonlinearLayoutOf(model).size() <= kNonlinearResiduals;
}

void NonlinearSolver::setBudget(const SolveBudget& budget) {
  lm_.options.max_num_iterations = budget.iterationsWithin(options_.max_iterations);
}

const SolveResult& NonlinearSolver::solve(const Pose<double>* const* targets, const double* q_init,
                                          const double* q_previous) {
  SolveResult& r = result_;
  r = SolveResult();
  const Model& m = model_;
  for (int j = 0; j < m.num_joints; ++j) r.q[j] = q_init[j];
  if (!valid_ || !isValidSolveInput(m, targets, q_init, q_previous)) {
    r.status = SolveStatus::kInvalidInput;
    return r;
  }
  // Start on the coupling: the robot's passive joints are where g puts them.
  JointVector<double> start = r.q;
  applyPassiveCouplings(m, start.data());
  problem_.prepare(targets, start.data(), q_previous != nullptr ? q_previous : start.data());

  Eigen::Matrix<double, kNonlinearParameters, 1> x = Eigen::Matrix<double, kNonlinearParameters, 1>::Zero();
  for (int j = 0; j < m.num_joints; ++j) x(j) = start[j];
  r.iterations = lm_.Solve(problem_, &x).iterations;
  bool finite = true;
  for (int j = 0; j < m.num_joints; ++j) {
    iterate_[j] = problem_.isFree(j) ? x(j) : start[j];  // held joints exactly as given
    finite = finite && std::isfinite(iterate_[j]);
  }
  if (!finite) iterate_ = start;  // TinySolver rejects non-finite steps; never hand one out regardless
  r.q = iterate_;
  applyPassiveCouplings(m, r.q.data());  // what the robot's passive joints will do
  r.report = checkValidity(m, r.q.data(), targets, options_.tolerances);
  r.status = r.report.valid ? SolveStatus::kSolved : SolveStatus::kNoValidSolution;
  return r;
}

}  // namespace hrik
