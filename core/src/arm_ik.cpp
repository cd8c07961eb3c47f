#include "hrik/arm_ik.h"

namespace hrik {

namespace {

bool validTarget(const Pose<double>& t) {
  if (!t.R.allFinite() || !t.p.allFinite()) return false;
  return (t.R.transpose() * t.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 && t.R.determinant() > 0.0;
}

// j-th of 2^levels samples in bit-reversed order: the first samples spread
// over the whole circle, later ones fill the gaps (coarse to fine).
double sampleOffset(int j, int levels) {
  int r = 0;
  for (int b = 0; b < levels; ++b) r |= ((j >> b) & 1) << (levels - 1 - b);
  return 2.0 * kPi * r / (1 << levels);
}

}  // namespace

ArmIkSolver::ArmIkSolver(const Model& model, int arm, const ArmIkOptions& options)
    : model_(model), arm_(model.arms[arm]), options_(options), autodiff_(criteria_) {
  criteria_.geometry = &arm_.geometry;
  criteria_.limit_margin = options.limit_margin;
  criteria_.singular_margin = options.singular_margin;
  criteria_.weight_limits = options.weight_limits;
  criteria_.weight_motion = options.weight_motion;
  criteria_.weight_singular = options.weight_singular;
  lm_.options.max_num_iterations = options.max_iterations;
  lm_.options.gradient_tolerance = 1e-12;
  lm_.options.parameter_tolerance = 1e-10;
  lm_.options.function_tolerance = 1e-12;
}

ArmSolution<double> ArmIkSolver::refine(double& psi) {
  Eigen::Matrix<double, 1, 1> x(psi);
  lm_.Solve(autodiff_, &x);
  result_.iterations += lm_.summary.iterations;
  psi = wrapAngle(x(0));
  return solveArm(arm_.geometry, criteria_.base, criteria_.target, ArmAlgorithm::kArmAngle, psi, criteria_.branch);
}

bool ArmIkSolver::withinLimits(const ArmSolution<double>& s) const {
  if (!reachesTarget(s.status)) return false;
  for (int k = 0; k < kArmJoints; ++k)
    if (s.q[k] < criteria_.lower[k] || s.q[k] > criteria_.upper[k]) return false;
  return true;
}

const ArmIkResult& ArmIkSolver::solve(const Pose<double>& target, const double* q_init) {
  ArmIkResult& r = result_;
  r = ArmIkResult();
  bool finite = true;
  for (int j = 0; j < model_.num_joints; ++j) {
    r.q[j] = q_init[j];
    finite = finite && std::isfinite(q_init[j]);
  }
  if (!finite || !validTarget(target)) {
    r.status = IkStatus::kInvalidInput;
    return r;
  }
  const SrsGeometry& g = arm_.geometry;
  LinkFrames<double> frames;
  forwardKinematics(model_, q_init, frames.data());
  criteria_.base = frames[arm_.base_link];
  criteria_.target = target;
  double qa[kArmJoints];
  for (int k = 0; k < kArmJoints; ++k) {
    qa[k] = q_init[arm_.joint[k]];
    criteria_.reference[k] = qa[k];
    const JointRange lim = jointLimits(model_, arm_.joint[k], q_init);
    criteria_.lower[k] = lim.lower;
    criteria_.upper[k] = lim.upper;
  }
  if (prepareArmTarget(g, criteria_.base, target).reach_excess > ArmSolveOptions().reach_tolerance) {
    r.status = IkStatus::kOutOfReach;
    return r;
  }

  // Warm start: the initial configuration's own branch and arm angle.
  const ArmBranch own = branchOf(g, ArmAlgorithm::kArmAngle, qa);
  double psi = armAngleOf(g, qa);
  criteria_.branch = own;
  ArmSolution<double> best = refine(psi);
  bool found = withinLimits(best);

  // Complete search, coarse to fine from the initial arm angle; at each
  // sample all 8 branches at once, the initial branch preferred.
  if (!found) {
    r.searched = true;
    const double psi0 = psi;
    std::array<ArmSolution<double>, kNumArmBranches> all;
    const int samples = 1 << options_.search_levels;
    for (int j = 0; j < samples && !found; ++j) {
      const double candidate = wrapAngle(psi0 + sampleOffset(j, options_.search_levels));
      solveArmAllBranches(g, criteria_.base, target, ArmAlgorithm::kArmAngle, candidate, all);
      ++r.evaluations;
      for (int b = 0; b < kNumArmBranches && !found; ++b) {
        const ArmBranch branch = ArmBranch::fromIndex(own.index() ^ b);
        if (!withinLimits(all[branch.index()])) continue;
        found = true;
        criteria_.branch = branch;
        psi = candidate;
        best = all[branch.index()];
      }
    }
    if (found) {  // polish the criteria; keep the sample if LM leaves the limits
      double refined_psi = psi;
      const ArmSolution<double> refined = refine(refined_psi);
      if (withinLimits(refined)) best = refined, psi = refined_psi;
    }
  }

  r.branch = criteria_.branch;
  r.arm_angle = psi;
  for (int k = 0; k < kArmJoints; ++k) r.q[arm_.joint[k]] = best.q[k];
  applyPassiveCouplings(model_, r.q.data());
  std::array<const Pose<double>*, kMaxArms> targets{};
  for (int a = 0; a < model_.num_arms; ++a) targets[a] = &model_.arms[a] == &arm_ ? &target : nullptr;
  r.report = checkValidity(model_, r.q.data(), targets.data(), options_.tolerances);
  r.status = r.report.valid ? IkStatus::kSolved : IkStatus::kLimitsViolated;
  return r;
}

}  // namespace hrik
