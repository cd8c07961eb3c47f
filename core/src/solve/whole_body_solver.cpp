// TinySolver forms J^T J (Justin: 5 x 5 over 48 rows) with Eigen's blocked
// GEMM, whose packing costs more than the product at this size; the
// coefficient-based product takes a third of the instructions. Must precede
// every Eigen include; TinySolver is instantiated in this file only.
#define EIGEN_GEMM_TO_COEFFBASED_THRESHOLD 128
#include "hrik/solve/whole_body_solver.h"

#include <algorithm>
#include <cmath>

#include "hrik/criteria/elbow.h"
#include "hrik/criteria/joint_limits.h"
#include "hrik/criteria/motion.h"
#include "hrik/criteria/reach.h"
#include "hrik/criteria/singularity.h"
#include "whole_body_residuals.h"

namespace hrik {

using whole_body::Layout;

namespace {

// SplitMix64: a tiny, fixed-memory generator, reseeded every solve so that
// the same inputs and seed give the same restarts.
struct SplitMix64 {
  std::uint64_t state;
  double uniform(double lo, double hi) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
  }
};

}  // namespace

void WholeBodyProblem::armResiduals(int a, const ArmSolution<double>& s, const Pose<double>& base,
                                    JointVector<double>& qv, double* r) const {
  const Model& m = *model;
  const Criteria& c = *criteria;
  const Layout L{m.num_arms, m.num_joints};
  const Arm& arm = m.arms[a];
  for (int k = 0; k < kArmJoints; ++k) qv[arm.joint[k]] = s.q[k];
  r[L.reach(a)] = reachPenalty(s.reach_excess, c).value;
  r[L.singular(a)] = singularityPenalty(s.singularity_distance, c).value;
  for (int k = 0; k < kArmJoints; ++k) jointResiduals(arm.joint[k], qv, r);
  if (elbowActs(c)) {
    const ArmPosture p = armPosture(arm.geometry, s.q.data());
    const Eigen::Vector3d elbow = base * (arm.geometry.shoulder + p.shoulder_rotation * arm.geometry.e);
    const Eigen::Vector3d d = elbowResidual(elbow, a, c);
    for (int i = 0; i < 3; ++i) r[L.elbow(a) + i] = d(i);
  }
}

void WholeBodyProblem::jointResiduals(int j, const JointVector<double>& qv, double* r) const {
  const Layout L{model->num_arms, model->num_joints};
  r[L.limit(j)] = limitPenalty(limitGapOf(*model, j, qv.data()).gap, *criteria).value;
  if (!model->joints[j].passive) r[L.motion(j)] = motionPenalty(qv[j], reference[j], motion_weight).value;
}

bool WholeBodyProblem::evaluate(const double* x, double* r, Evaluation& e) const {
  const Model& m = *model;
  JointVector<double>& qv = e.q;
  std::fill(r, r + residualCount(), 0.0);  // the rest are never written: callers pass zeros
  qv = held;
  for (int i = 0; i < num_torso; ++i) qv[torso_joint[i]] = x[i];
  applyPassiveCouplings(m, qv.data());
  forwardKinematicsOf(m, qv.data(), torso_links.data(), num_torso_links, e.frames.data());
  bool reached = true;
  for (int a = 0; a < m.num_arms; ++a) {
    if (target[a] == nullptr) continue;
    const Arm& arm = m.arms[a];
    const Pose<double>& base = e.frames[arm.base_link];
    const ArmSolution<double>& s = e.arm[a] = solveArm(arm.geometry, base, *target[a], ArmAlgorithm::kArmAngle,
                                                       armAngleAt(a, x[armAngleIndex(a)], base), branch[a]);
    reached = reached && reachesTarget(s.status);
    armResiduals(a, s, e.frames[arm.base_link], qv, r);
  }
  // The joints no arm solve wrote: torso, passive, held arms.
  for (int j = 0; j < m.num_joints; ++j)
    if (!solved_by_arm[j]) jointResiduals(j, qv, r);
  return reached;
}

namespace {

// The arc of f nearest (by centre) to an earlier arc's centre.
const AngleInterval& nearestArc(const FeasibleSet& f, double centre) {
  const bool second = f.count == 2 && std::abs(wrapAngle(f.interval[1].centre - centre)) <
                                          std::abs(wrapAngle(f.interval[0].centre - centre));
  return f.interval[second ? 1 : 0];
}

FeasibleSet armAngleArcs(const Arm& arm, const Pose<double>& base, const Pose<double>& target, int elbow_sign) {
  return feasibleSet(arm.geometry, prepareArmTarget(arm.geometry, base, target), elbow_sign, ArmAlgorithm::kArmAngle);
}

}  // namespace

double WholeBodyProblem::armAngleAt(int a, double u, const Pose<double>& base) const {
  if (!mapped[a]) return u;
  const FeasibleSet f = armAngleArcs(model->arms[a], base, *target[a], branch[a].elbow);
  if (f.count == 0) return u;  // out of reach: the reach residual leads back
  const AngleInterval& arc = nearestArc(f, arc_centre[a]);
  return wrapAngle(arc.centre + arc.half_width * fastSinCos(u).sin);
}

double WholeBodyProblem::armVariableFor(int a, double psi, const Pose<double>& base) {
  if (!mapped[a]) return psi;
  const FeasibleSet f = armAngleArcs(model->arms[a], base, *target[a], branch[a].elbow);
  if (f.count == 0) return psi;
  int k = 0;
  if (f.count == 2 && (f.interval[1].half_width - std::abs(wrapAngle(psi - f.interval[1].centre))) >
                          (f.interval[0].half_width - std::abs(wrapAngle(psi - f.interval[0].centre))))
    k = 1;  // the arc psi is in, or nearer to
  const AngleInterval& arc = f.interval[k];
  arc_centre[a] = arc.centre;
  if (!(arc.half_width > 1e-12)) return 0.0;  // an arc shrunk to a point: its centre (no 0 / 0)
  return std::asin(std::clamp(wrapAngle(psi - arc.centre) / arc.half_width, -1.0, 1.0));
}

void WholeBodyProblem::consider(const double* x, const double* r, bool reached) const {
  const Layout L{model->num_arms, model->num_joints};
  bool within = true;  // a limit residual above its weight means beyond the limit
  for (int j = 0; j < model->num_joints; ++j) within = within && r[L.limit(j)] <= criteria->weight_limits;
  double cost = 0;
  for (int i = 0; i < residualCount(); ++i) cost += r[i] * r[i];
  const bool better = !best.any || (reached && !best.reached) ||
                      (reached == best.reached && ((within && !best.within) || (within == best.within && cost < best.cost)));
  if (!better) return;
  best.any = true, best.reached = reached, best.within = within, best.cost = cost;
  ++best.updates;
  std::copy(x, x + NUM_PARAMETERS, best.x.begin());
  best.q = point.q;
  CriteriaValues& v = best.criteria;
  v = CriteriaValues();
  for (int a = 0; a < L.arms; ++a) {
    v.reach += r[L.reach(a)] * r[L.reach(a)];
    v.singular += r[L.singular(a)] * r[L.singular(a)];
    for (int i = 0; i < 3; ++i) v.elbow += r[L.elbow(a) + i] * r[L.elbow(a) + i];
  }
  for (int j = 0; j < L.joints; ++j)
    v.limits += r[L.limit(j)] * r[L.limit(j)], v.motion += r[L.motion(j)] * r[L.motion(j)];
}

bool WholeBodyProblem::compute(const double* x_in, int num_parameters, double* r_out, int num_residuals,
                               double* jacobian) const {
  std::array<double, NUM_PARAMETERS> x{};
  std::copy(x_in, x_in + num_parameters, x.begin());
  // TinySolver evaluates an accepted point twice (without, then with the
  // Jacobian): reuse the first.
  const bool hit = cached && x == cached_x;
  if (!hit) {
    consider(x.data(), cached_r.data(), evaluate(x.data(), cached_r.data(), point));
    cached_x = x;
    cached = true;
  }
  const double* r = cached_r.data();
  std::copy(r, r + num_residuals, r_out);  // residualCount() <= num_residuals <= NUM_RESIDUALS
  if (jacobian == nullptr) {
    ++trials;
    return true;
  }
  const JacobianView J{jacobian, num_residuals};
  std::fill(jacobian, jacobian + num_residuals * num_parameters, 0.0);
  // After the last allowed step TinySolver only tests the gradient to stop:
  // a zero Jacobian stops it just the same, without the work.
  if (trials + 1 >= options->max_iterations) return true;
  if (options->derivatives == Derivatives::kFiniteDifferences) {
    differenceJacobian(x.data(), r, J);
  } else {
    implicitJacobian(x.data(), r, J);
  }
  return true;
}

bool WholeBodyProblem::configure(const Model& m, const WholeBodyOptions* o, const Criteria* c) {
  *this = WholeBodyProblem();
  model = &m;
  options = o;
  criteria = c;
  if (m.num_arms <= 0 || m.num_arms > kMaxArms) return false;
  // Torso variables: active joints outside every arm.
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive) continue;
    bool in_arm = false;
    for (int a = 0; a < m.num_arms; ++a)
      for (int k = 0; k < kArmJoints; ++k) in_arm = in_arm || m.arms[a].joint[k] == j;
    if (in_arm) continue;
    if (num_torso + m.num_arms >= kMaxBodyParameters) return false;  // not covered
    torso_joint[num_torso++] = j;
  }
  // The links whose frames the arm bases need: their ancestors, in order.
  std::array<bool, kMaxLinks> needed{};
  for (int a = 0; a < m.num_arms; ++a)
    for (int l = m.arms[a].base_link; l > 0; l = m.links[l].parent) needed[l] = true;
  for (int l = 1; l < m.num_links; ++l)
    if (needed[l]) torso_links[num_torso_links++] = l;
  for (int a = 0; a < m.num_arms; ++a)
    for (int l = m.arms[a].base_link; l > 0; l = m.links[l].parent)
      if (m.links[l].kind == JointKind::kRevolute) base_chain[a][base_chain_length[a]++] = l;
  for (int a = 0; a < m.num_arms; ++a) mapped[a] = armAngleHasGaps(m.arms[a].geometry);
  return residualCount() <= NUM_RESIDUALS;
}

void WholeBodyProblem::prepare(const Pose<double>* const* targets, const double* q_init, const double* q_previous,
                               const Pose<double>* const* previous_targets, double* x) {
  const Model& m = *model;
  for (int j = 0; j < m.num_joints; ++j) held[j] = q_init[j];
  applyPassiveCouplings(m, held.data());
  for (int j = 0; j < m.num_joints; ++j) reference[j] = q_previous ? q_previous[j] : held[j];
  motion_weight = motionWeight(*criteria, targets, previous_targets, m.num_arms);
  std::fill(x, x + NUM_PARAMETERS, 0.0);
  for (int i = 0; i < num_torso; ++i) x[i] = held[torso_joint[i]];
  for (int a = 0; a < m.num_arms; ++a) {
    target[a] = targets[a];
    for (int k = 0; k < kArmJoints; ++k) solved_by_arm[m.arms[a].joint[k]] = targets[a] != nullptr;
    double qa[kArmJoints];
    for (int k = 0; k < kArmJoints; ++k) qa[k] = held[m.arms[a].joint[k]];
    branch[a] = branchOf(m.arms[a].geometry, ArmAlgorithm::kArmAngle, qa);
    x[armAngleIndex(a)] = armAngleOf(m.arms[a].geometry, qa);
  }
  bool torso_frames = false;  // the arm bases at x0, for the arcs of mapped arms
  for (int a = 0; a < m.num_arms; ++a) {
    if (!mapped[a] || target[a] == nullptr) continue;
    if (!torso_frames) forwardKinematicsOf(m, held.data(), torso_links.data(), num_torso_links, scratch.frames.data());
    torso_frames = true;
    x[armAngleIndex(a)] = armVariableFor(a, x[armAngleIndex(a)], scratch.frames[m.arms[a].base_link]);
  }
  cached = false;
  cached_r.fill(0.0);
  best = Best();
}

WholeBodySolver::WholeBodySolver(const Model& model, const WholeBodyOptions& options, const Criteria& criteria)
    : model_(model), options_(options), configured_(options), criteria_(criteria) {
  WholeBodyProblem& p = problem_;
  if (!p.configure(model_, &options_, &criteria_)) return;  // not covered: valid_ stays false
  valid_ = true;
  small_.problem = large_.problem = &problem_;
  use_small_ = p.variableCount() <= SmallLm::NUM_PARAMETERS && p.residualCount() <= SmallLm::NUM_RESIDUALS;
  auto configure = [&](auto& o) {
    o.max_num_iterations = options.max_iterations;
    o.gradient_tolerance = 1e-10;
    o.parameter_tolerance = options.step_tolerance;
    o.function_tolerance = 2.0 * options.cost_change_tolerance;  // TinySolver compares twice the change
  };
  configure(lm_small_.options);
  configure(lm_large_.options);
}

bool WholeBodySolver::restartFrom(const JointVector<double>& torso_pose, const Pose<double>* const* targets,
                                  SolveResult& r) {
  WholeBodyProblem& p = problem_;
  const Model& m = model_;
  JointVector<double> q = torso_pose;
  applyPassiveCouplings(m, q.data());
  for (int k = 0; k < m.num_passive; ++k) {  // a passive joint beyond its limits: no use
    const int j = m.passive[k].joint;
    const JointRange lim = jointLimits(m, j, q.data());
    if (q[j] < lim.lower || q[j] > lim.upper) return false;
  }
  forwardKinematicsOf(m, q.data(), p.torso_links.data(), p.num_torso_links, p.scratch.frames.data());
  Eigen::Matrix<double, kMaxBodyParameters, 1> x = Eigen::Matrix<double, kMaxBodyParameters, 1>::Zero();
  for (int i = 0; i < p.num_torso; ++i) x(i) = q[p.torso_joint[i]];
  std::array<ArmBranch, kMaxArms> branch = p.branch;
  for (int a = 0; a < m.num_arms; ++a) {
    const Arm& arm = m.arms[a];
    double qa[kArmJoints];
    for (int k = 0; k < kArmJoints; ++k) qa[k] = q[arm.joint[k]];
    x(p.num_torso + a) = armAngleOf(arm.geometry, qa);
    if (targets[a] == nullptr) continue;
    ArmLimits limits;
    for (int k = 0; k < kArmJoints; ++k) {
      const JointRange lim = jointLimits(m, arm.joint[k], q.data());
      limits.lower[k] = lim.lower, limits.upper[k] = lim.upper;
    }
    const ArmSearchResult s = searchArmAngle(arm.geometry, p.scratch.frames[arm.base_link], *targets[a], limits,
                                             x(p.num_torso + a), p.branch[a], options_.restart_search_levels);
    if (!s.found) return false;
    x(p.num_torso + a) = s.psi;
    branch[a] = s.branch;
  }
  p.branch = branch;
  for (int a = 0; a < m.num_arms; ++a)
    if (targets[a] != nullptr)
      x(p.num_torso + a) = p.armVariableFor(a, x(p.num_torso + a), p.scratch.frames[m.arms[a].base_link]);
  p.cached = false;
  runLm(x, r);
  return true;
}

template <class Function>
void WholeBodySolver::runLmWith(ceres::TinySolver<Function>& lm, const Function& f,
                                Eigen::Matrix<double, kMaxBodyParameters, 1>& x, SolveResult& r) {
  constexpr int P = Function::NUM_PARAMETERS;
  Eigen::Matrix<double, P, 1> xs = x.template head<P>();
  problem_.trials = 0;
  r.iterations += lm.Solve(f, &xs).iterations;
  x.template head<P>() = xs;
}

void WholeBodySolver::runLm(Eigen::Matrix<double, kMaxBodyParameters, 1>& x, SolveResult& r) {
  if (use_small_) {
    runLmWith(lm_small_, small_, x, r);
  } else {
    runLmWith(lm_large_, large_, x, r);
  }
}

void WholeBodySolver::setBudget(const SolveBudget& budget) {
  options_.max_iterations = budget.iterationsWithin(configured_.max_iterations);
  options_.restarts = budget.restartsWithin(configured_.restarts);
  lm_small_.options.max_num_iterations = lm_large_.options.max_num_iterations = options_.max_iterations;
}

bool WholeBodySolver::torsoCanReach(const JointVector<double>& torso_pose, const Pose<double>* const* targets) {
  WholeBodyProblem& p = problem_;
  const Model& m = model_;
  JointVector<double> q = torso_pose;
  applyPassiveCouplings(m, q.data());
  for (int k = 0; k < m.num_passive; ++k) {
    const int j = m.passive[k].joint;
    const JointRange lim = jointLimits(m, j, q.data());
    if (q[j] < lim.lower || q[j] > lim.upper) return false;
  }
  forwardKinematicsOf(m, q.data(), p.torso_links.data(), p.num_torso_links, p.scratch.frames.data());
  for (int a = 0; a < m.num_arms; ++a) {
    if (targets[a] == nullptr) continue;
    const Arm& arm = m.arms[a];
    const ArmTarget<double> t = prepareArmTarget(arm.geometry, p.scratch.frames[arm.base_link], *targets[a]);
    if (t.reach_excess > 0.0) return false;
    // The shoulder-wrist distance fixes the elbow up to its sign: one of the
    // two must be within joint 4's limits.
    const JointRange lim = jointLimits(m, arm.joint[3], q.data());
    const double half = std::acos(t.elbow_cos);
    bool elbow_ok = false;
    for (const double q4 : {arm.geometry.reach_phase + half, arm.geometry.reach_phase - half})
      for (const double turn : {-2.0 * kPi, 0.0, 2.0 * kPi})
        elbow_ok = elbow_ok || (q4 + turn >= lim.lower && q4 + turn <= lim.upper);
    if (!elbow_ok) return false;
  }
  return true;
}

const SolveResult& WholeBodySolver::solve(const Pose<double>* const* targets, const double* q_init,
                                              const double* q_previous, const Pose<double>* const* previous_targets) {
  SolveResult& r = result_;
  r = SolveResult();
  WholeBodyProblem& p = problem_;
  const Model& m = model_;
  for (int j = 0; j < m.num_joints; ++j) r.q[j] = q_init[j];
  if (!valid_ || !isValidSolveInput(m, targets, q_init, q_previous)) {
    r.status = SolveStatus::kInvalidInput;
    return r;
  }
  Eigen::Matrix<double, kMaxBodyParameters, 1> x;
  p.prepare(targets, q_init, q_previous, previous_targets, x.data());
  runLm(x, r);
  // Not yet valid (e.g. a wrist out of reach for the initial torso): go on
  // from the best point, a bounded number of rounds. A round that found no
  // better point leaves the next one starting where it started, and the
  // solve is deterministic: it would only repeat itself, so stop.
  for (int round = 0; round < options_.max_recovery_rounds && !(p.best.reached && p.best.within); ++round) {
    for (int i = 0; i < kMaxBodyParameters; ++i) x(i) = p.best.x[i];
    const int updates = p.best.updates;
    runLm(x, r);
    if (p.best.updates == updates) break;
  }
  // The restart variant: torso poses, each with a complete arm search.
  if (options_.restarts > 0 && !(p.best.reached && p.best.within)) {
    SplitMix64 rng{options_.seed};
    JointVector<double> torso = p.best.q;
    for (int k = 0; k < options_.restarts && !(p.best.reached && p.best.within); ++k) {
      if (k > 0) {
        // Anywhere within the limits, in joint order, so a variable-limit
        // table's source joint is drawn before the joint it limits. (Draws
        // near the initial torso did worse from random guesses.)
        // Most random torso poses leave a wrist out of reach or the passive
        // joint beyond its limits; such a draw is rejected for the price of
        // the torso chain instead of costing a whole arm search.
        for (int draw = 0; draw < options_.restart_draws; ++draw) {
          torso = p.held;
          for (int i = 0; i < p.num_torso; ++i) {
            const int j = p.torso_joint[i];
            const JointRange lim = jointLimits(m, j, torso.data());
            torso[j] = rng.uniform(std::max(lim.lower, -kPi), std::min(lim.upper, kPi));
          }
          if (torsoCanReach(torso, targets)) break;
        }
      }
      ++r.restarts;
      restartFrom(torso, targets, r);
    }
  }
  r.q = p.best.q;  // the best point evaluated: never one that traded a TCP away
  r.criteria = p.best.criteria;
  r.report = checkValidity(m, r.q.data(), targets, options_.tolerances);
  r.status = r.report.valid ? SolveStatus::kSolved : SolveStatus::kNoValidSolution;
  return r;
}

}  // namespace hrik
