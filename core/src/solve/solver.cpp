#include "hrik/solve/solver.h"

#include <cmath>

namespace hrik {

namespace {

// One arm and no active joint outside it: nothing for a torso search to do.
bool isSingleArm(const Model& m) {
  if (m.num_arms != 1) return false;
  int in_arm = 0;
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive) continue;
    for (int k = 0; k < kArmJoints; ++k) in_arm += m.arms[0].joint[k] == j;
  }
  return in_arm == m.numActiveJoints();
}

// The variant decides the restarts, so a config that sets restarts for the
// iterative variant does not silently change the real-time one: subchains
// restarts only when a budget asks to acquire.
SolveBudget variantBudget(SolverVariant v, SolveBudget b) {
  if (v == SolverVariant::kSubchains && !b.acquire) b.restarts = SolveBudget::kNoRestarts;
  return b;
}

}  // namespace

const char* toString(SolverVariant v) {
  for (const SolverVariantName& n : kSolverVariants)
    if (n.variant == v) return n.name;
  return "?";
}

bool solverVariantFromName(std::string_view name, SolverVariant* out) {
  for (const SolverVariantName& n : kSolverVariants) {
    if (name == n.name) {
      *out = n.variant;
      return true;
    }
  }
  return false;
}

WholeBodyOptions defaultWholeBodySettings() {
  WholeBodyOptions o;
  o.restarts = kDefaultIterativeRestarts;
  return o;
}

Solver::Solver(const Model& model, const SolverSettings& settings)
    : model_(model), settings_(settings), single_arm_(isSingleArm(model)) {
  if (model.num_arms <= 0) return;
  if (settings.variant == SolverVariant::kNonlinear) {
    valid_ = nonlinear_.emplace(model, settings.nonlinear, settings.criteria).valid();
  } else if (single_arm_) {
    arm_.emplace(model, 0, settings.arm, settings.criteria, settings.continuity);
    valid_ = true;
  } else {
    valid_ = body_.emplace(model, settings.whole_body, settings.criteria, settings.continuity).valid();
  }
  setBudget(SolveBudget());
}

void Solver::setBudget(const SolveBudget& budget) {
  if (arm_) arm_->setBudget(budget);
  if (body_) body_->setBudget(variantBudget(settings_.variant, budget));
  if (nonlinear_) nonlinear_->setBudget(budget);
}

const SolveResult& Solver::solve(const Pose<double>* const* targets, const double* q_init, const double* q_previous,
                                 const Pose<double>* const* previous_targets) {
  const auto start = std::chrono::steady_clock::now();
  result_ = SolveResult();
  if (!valid_ || targets == nullptr || q_init == nullptr) {
    if (q_init != nullptr)
      for (int j = 0; j < model_.num_joints; ++j) result_.q[j] = q_init[j];
  } else if (nonlinear_) {
    result_ = nonlinear_->solve(targets, q_init, q_previous);
  } else if (arm_) {
    solveSingleArm(targets, q_init, q_previous, previous_targets);
  } else {
    result_ = body_->solve(targets, q_init, q_previous, previous_targets);
  }
  result_.solve_time = std::chrono::steady_clock::now() - start;
  return result_;
}

void Solver::solveSingleArm(const Pose<double>* const* targets, const double* q_init, const double* q_previous,
                            const Pose<double>* const* previous_targets) {
  SolveResult& r = result_;
  if (targets[0] != nullptr) {
    r = static_cast<const SolveResult&>(
        arm_->solve(*targets[0], q_init, q_previous, previous_targets ? previous_targets[0] : nullptr));
    return;
  }
  // The only arm inactive: hold everything, recouple, report the limits.
  bool finite = true;
  for (int j = 0; j < model_.num_joints; ++j) {
    r.q[j] = q_init[j];
    finite = finite && std::isfinite(q_init[j]);
  }
  if (!finite) {
    r.status = SolveStatus::kInvalidInput;
    return;
  }
  applyPassiveCouplings(model_, r.q.data());
  r.report = checkValidity(model_, r.q.data(), targets, settings_.arm.tolerances);
  r.status = r.report.valid ? SolveStatus::kSolved : SolveStatus::kNoValidSolution;
}

}  // namespace hrik
