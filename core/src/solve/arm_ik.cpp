#include "hrik/solve/arm_ik.h"

#include <algorithm>

#include "hrik/solve/limit_room.h"
#include "hrik/srs/arm_acquisition.h"

namespace hrik {

namespace {

// The criteria are soft: an arm-angle step below 1e-6 (|psi| + 1e-6) rad or
// a cost change below 5e-11 is converged; the TCP is exact regardless.
LmStopRule stopRule(int max_iterations) { return {max_iterations, 5e-11, 1e-6}; }

}  // namespace

ArmIkSolver::ArmIkSolver(const Model& model, int arm, const ArmIkOptions& options, const Criteria& criteria,
                         const Continuity& continuity)
    : model_(model),
      arm_valid_(arm >= 0 && arm < model.num_arms),
      arm_(model.arms[arm_valid_ ? arm : 0]),
      options_(options),
      weights_(criteria),
      continuity_(continuity),
      autodiff_(criteria_),
      numeric_(differences_, LastJacobian::kCompute) {
  options_.search_levels = std::clamp(options_.search_levels, 0, 16);
  criteria_.geometry = &arm_.geometry;
  criteria_.criteria = &weights_;
  differences_.criteria = &criteria_;
  differences_.step = options.difference_step;
  applyStopRule(stopRule(options.max_iterations), lm_autodiff_.options);
  applyStopRule(stopRule(options.max_iterations), lm_numeric_.options);
}

void ArmIkSolver::setBudget(const SolveBudget& budget) {
  const int n = budget.iterationsWithin(options_.max_iterations);
  lm_autodiff_.options.max_num_iterations = lm_numeric_.options.max_num_iterations = n;
  deadline_.watch(budget.deadline);
  acquire_ = budget.acquire;
}

ArmSolution<double> ArmIkSolver::refine(double& psi) {
  Eigen::Matrix<double, 1, 1> x(psi);
  if (options_.derivatives == Derivatives::kAutomatic) {
    result_.iterations += lm_autodiff_.Solve(autodiff_, &x).iterations;
  } else {
    numeric_.forget();  // the criteria changed since the last run
    result_.iterations += runLm(lm_numeric_, numeric_, x);
  }
  psi = wrapAngle(x(0));
  return solveArm(arm_.geometry, criteria_.base, criteria_.target, ArmAlgorithm::kArmAngle, psi, criteria_.branch);
}

CriteriaValues ArmAngleCriteria::valuesOf(const ArmSolution<double>& s) const {
  double r[kResiduals];
  residualsOf(s, r);
  CriteriaValues v;
  for (int k = 0; k < kArmJoints; ++k) {
    v.motion += r[ArmLayout::motion(k)] * r[ArmLayout::motion(k)] + r[ArmLayout::step(k)] * r[ArmLayout::step(k)];
    v.limits += r[ArmLayout::limit(k)] * r[ArmLayout::limit(k)];
  }
  v.singular = r[ArmLayout::singular()] * r[ArmLayout::singular()];
  return v;
}

bool ArmIkSolver::withinLimits(ArmSolution<double>& s) const { return fitArmToLimits(s, criteria_.limits); }

ArmContinuation ArmIkSolver::continuation() const {
  ArmContinuation c;
  c.reference = criteria_.reference;
  c.inv_step_bound = criteria_.inv_step_bound;
  return c;
}

bool ArmIkSolver::continueLocally(double& psi, ArmSolution<double>& best) {
  const ArmContinuation c = continuation();
  double local_psi = psi;
  ArmBranch local_branch = criteria_.branch;
  ArmSolution<double> local;
  const double step = nearestArmSolution(arm_.geometry, criteria_.base, criteria_.target, criteria_.limits, c,
                                         options_.local_search, local_psi, local_branch, local, &deadline_);
  if (!reachesTarget(local.status)) return false;
  criteria_.branch = local_branch;
  best = local, psi = local_psi;
  if (!withinStepBound(step)) return true;  // nothing within the bound: the nearest (a reconfiguration)
  // LM trades the criteria from there, kept if it stays within limits and bound.
  double refined_psi = local_psi;
  ArmSolution<double> refined = refine(refined_psi);
  if (withinLimits(refined) && withinStepBound(armStep(refined, c))) best = refined, psi = refined_psi;
  return true;
}

bool ArmIkSolver::warmStart(bool tracking, double& psi, ArmSolution<double>& best) {
  const ArmContinuation c = continuation();
  double held_psi = psi;
  ArmBranch held_branch = criteria_.branch;
  ArmSolution<double> held;
  const bool hold = criteria_.tracking && options_.roll_hold.zone > 0.0 &&
                    withinStepBound(rollHeldSolution(arm_.geometry, criteria_.base, criteria_.target, criteria_.limits,
                                                     c, options_.roll_hold, held_psi, held_branch, held));
  best = refine(psi);
  const bool inside = withinLimits(best), bounded = !tracking || withinStepBound(armStep(best, c));
  bool found = inside && bounded;
  // Within the bound but a joint beyond its limit: the single arm's c2 is
  // flat there, and the tracking rows pull against it.
  if (!found && tracking && bounded && reachesTarget(best.status))
    found = armBackInsideLimits(arm_.geometry, criteria_.base, criteria_.target, criteria_.limits, c, criteria_.branch,
                                psi, best);
  if (!hold) return found;
  ArmContinuation from_lm = c;
  for (int k = 0; k < kArmJoints; ++k) from_lm.reference[k] = best.q[k];
  if (found && armStep(held, from_lm) > options_.roll_hold.agreement) return true;
  best = held, psi = held_psi, criteria_.branch = held_branch;
  return true;
}

const ArmIkResult& ArmIkSolver::solve(const Pose<double>& target, const double* q_init, const double* q_previous,
                                      const Pose<double>* previous_target) {
  ArmIkResult& r = result_;
  r = ArmIkResult();
  deadline_.startSolve();
  bool finite = true;
  for (int j = 0; j < model_.num_joints; ++j) {
    r.q[j] = q_init[j];
    finite = finite && std::isfinite(q_init[j]) && (q_previous == nullptr || std::isfinite(q_previous[j]));
  }
  if (!arm_valid_ || !finite || !isValidTarget(target)) {
    r.status = SolveStatus::kInvalidInput;
    return r;
  }
  // Passive joints follow their couplings, whatever q_init held for them: the
  // arm base (and the final check) must see the same torso.
  applyPassiveCouplings(model_, r.q.data());
  const SrsGeometry& g = arm_.geometry;
  forwardKinematics(model_, r.q.data(), frames_.data());
  criteria_.base = frames_[arm_.base_link];
  criteria_.target = target;
  double qa[kArmJoints];
  for (int k = 0; k < kArmJoints; ++k) {
    qa[k] = r.q[arm_.joint[k]];
    criteria_.reference[k] = q_previous ? q_previous[arm_.joint[k]] : qa[k];
    criteria_.inv_step_bound[k] = 1.0 / stepBound(model_, arm_.joint[k], continuity_);
  }
  criteria_.limits = armLimitsAt(model_, arm_, r.q.data());
  std::array<const Pose<double>*, kMaxArms> targets{};
  for (int a = 0; a < model_.num_arms; ++a) targets[a] = &model_.arms[a] == &arm_ ? &target : nullptr;
  if (prepareArmTarget(g, criteria_.base, target).reach_excess > ArmSolveOptions().reach_tolerance) {
    // The errors of what is returned (the initial joints), as every result reports them.
    r.report = checkValidity(model_, r.q.data(), targets.data(), options_.tolerances, frames_);
    r.status = SolveStatus::kOutOfReach;
    return r;
  }

  // Warm start: the initial configuration's own branch and arm angle; when
  // tracking, the previous command's, continued through a singular crossing
  // the way the initial configuration (the caller's prediction) lies.
  const bool tracking = q_previous != nullptr;
  const Pose<double>* now[1] = {&target};
  const Pose<double>* before[1] = {previous_target};
  criteria_.tracking = tracking && targetMotion(now, previous_target ? before : nullptr, 1) != 0.0;
  if (criteria_.tracking) criteria_.tilt_floor = tiltFloors(g, criteria_.reference.data(), weights_);
  const double* seed = tracking ? criteria_.reference.data() : qa;
  ArmBranch own = branchOf(g, ArmAlgorithm::kArmAngle, seed);
  double psi = tracking ? armAngleNearestShoulder(g, criteria_.base, target, seed) : armAngleOf(g, seed);
  if (tracking) seedNearReference(g, criteria_.base, target, continuation(), psi, own, qa);
  criteria_.branch = own;
  const double psi_start = psi;
  ArmSolution<double> best;
  bool found = warmStart(tracking, psi, best);
  // Later searches start where the warm start began when tracking, next to
  // the previous command: LM trades the criteria and may have carried the
  // arm angle far from the narrow interval in which a crossing continues.
  const double search_start = tracking ? psi_start : psi;
  if (!found && tracking) {
    double local_psi = search_start;
    r.searched_locally = true;
    found = continueLocally(local_psi, best);
    if (found) psi = local_psi;  // else best and psi stay LM's
  }

  // Complete search, coarse to fine from the initial arm angle, the initial
  // branch first; the first valid sample is polished by LM, kept if the
  // polish stays within the limits.
  if (!found) {
    r.searched = true;
    const ArmSearchResult sr = searchArmAngle(g, criteria_.base, target, criteria_.limits, search_start, own,
                                             options_.search_levels, &deadline_);
    r.evaluations = sr.samples;
    if (sr.found) {
      found = true;
      criteria_.branch = sr.branch;
      psi = sr.psi;
      best = sr.solution;
      double refined_psi = psi;
      ArmSolution<double> refined = refine(refined_psi);
      if (withinLimits(refined)) best = refined, psi = refined_psi;
    }
  }

  // An acquisition starts where the arm has the most room to its limits,
  // if that is valid (a limit table may read a joint it moved).
  if (!tracking && acquire_ && options_.acquisition_levels > 0) {
    const ArmRoomiest roomiest =
        roomiestArmSolution(g, criteria_.base, target, criteria_.limits, options_.acquisition_levels, &deadline_);
    r.evaluations += roomiest.result.samples;
    if (roomiest.result.found && (!found || roomiest.room > armLimitRoom(best, criteria_.limits))) {
      JointVector<double> moved = r.q;
      for (int k = 0; k < kArmJoints; ++k) moved[arm_.joint[k]] = roomiest.result.solution.q[k];
      applyPassiveCouplings(model_, moved.data());
      if (checkValidity(model_, moved.data(), targets.data(), options_.tolerances, frames_).valid) {
        found = true;
        best = roomiest.result.solution;
        psi = roomiest.result.psi;
        criteria_.branch = roomiest.result.branch;
      }
    }
  }

  r.branch = criteria_.branch;
  r.arm_angle = psi;
  if (tracking) r.step = armStep(best, continuation());
  r.criteria = criteria_.valuesOf(best);
  for (int k = 0; k < kArmJoints; ++k) r.q[arm_.joint[k]] = best.q[k];
  applyPassiveCouplings(model_, r.q.data());
  r.report = checkValidity(model_, r.q.data(), targets.data(), options_.tolerances, frames_);
  r.status = statusOf(r.report.valid, r.step);
  r.cut_short = deadline_.tripped();
  return r;
}

}  // namespace hrik
