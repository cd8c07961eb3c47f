#pragma once
// The nonlinear-optimisation baseline: plain Levenberg-Marquardt
// (ceres::TinySolver, fixed sizes) over every joint of the model, the passive
// ones included, with an analytic Jacobian. Nothing is solved in closed form,
// so the TCP goals and the passive coupling are only weighted residuals that
// compete with the criteria:
//   tcp       per active arm: position error and rotation vector, heavily weighted;
//   coupling  per passive joint: q_p - g(q), heavily weighted (not enforced);
//   c2        joint limits, variable ones evaluated at every evaluation;
//   c3        joint motion from the previous command;
//   c5        per arm: elbow stretch and wrist alignment, the S-R-S arm's
//             singular configurations.
// It is what WholeBodySolver is compared against (docs/architecture.md): the
// TCPs are reached only as well as the weighting and convergence allow.
#include <ceres/tiny_solver.h>

#include <array>

#include "hrik/criteria/criteria.h"
#include "hrik/model/jacobian.h"
#include "hrik/model/validity.h"
#include "hrik/solve/budget.h"
#include "hrik/solve/lm_function.h"
#include "hrik/solve/result.h"

namespace hrik {

// Every joint of a model is a parameter; joints the model lacks (or an
// inactive arm holds) keep zero Jacobian columns, so LM never moves them.
// Tighter than kMaxJoints on purpose: forming J^T J (residuals x parameters^2)
// is most of an iteration's time (docs/architecture.md); Justin has 18
// joints. Models with more get valid() false.
constexpr int kNonlinearParameters = 24;

// The residual vector, defined once:
//   tcp (6) per arm | coupling per passive joint | c2 per joint | c3 per joint |
//   c5 (elbow, wrist) per arm
struct NonlinearLayout {
  int arms, passive, joints;
  constexpr int tcp(int a) const { return 6 * a; }
  constexpr int coupling(int k) const { return 6 * arms + k; }
  constexpr int limit(int j) const { return 6 * arms + passive + j; }
  constexpr int motion(int j) const { return 6 * arms + passive + joints + j; }
  constexpr int singular(int a) const { return 6 * arms + passive + 2 * joints + 2 * a; }
  constexpr int size() const { return singular(arms); }
};
inline NonlinearLayout nonlinearLayoutOf(const Model& m) { return {m.num_arms, m.num_passive, m.num_joints}; }
constexpr int kNonlinearResiduals = NonlinearLayout{kMaxArms, kMaxPassiveJoints, kNonlinearParameters}.size();

struct NonlinearOptions {
  int max_iterations = 300;                  // TinySolver iterations per solve (bounded)
  // Stop rules (LmStopRule), on the weighted cost |r|^2 / 2.
  double gradient_tolerance = 1e-12;
  double step_tolerance = 1e-12;
  double cost_change_tolerance = 5e-19;
  // Start nearly Gauss-Newton (TinySolver's default is 1e4): the criteria's
  // null-space directions have a curvature some 1e-8 of the TCP rows', and
  // with more damping they wait dozens of iterations for it to shrink.
  double initial_trust_region_radius = 1e10;
  double weight_position = 1e4;              // tcp, per metre
  double weight_rotation = 1e4;              // tcp, per radian
  double weight_coupling = 1e4;              // per radian of q_p - g(q)
  ValidityTolerances tolerances;
};

// What TinySolver sees: the residuals of the full joint vector x and their
// analytic Jacobian.
class NonlinearProblem {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = kNonlinearResiduals, NUM_PARAMETERS = kNonlinearParameters };

  NonlinearProblem(const Model& model, const NonlinearOptions& options, const Criteria& criteria)
      : model_(model), options_(options), criteria_(criteria) {}

  // Per solve. targets[a]: arm a's TCP target or nullptr (arm held at
  // q_held); q_reference: the previous command (c3). Pointers are kept.
  void prepare(const Pose<double>* const* targets, const double* q_held, const double* q_reference);

  bool operator()(const double* x, double* r, double* jacobian) const;

  bool isFree(int j) const { return free_[j]; }

 private:
  void tcpRows(double* r, double* jacobian) const;  // from frames_
  void couplingRows(const double* q, double* r, double* jacobian) const;
  void limitRows(const double* q, double* r, double* jacobian) const;
  void motionRows(const double* q, double* r, double* jacobian) const;
  void singularRows(const double* q, double* r, double* jacobian) const;

  const Model& model_;
  const NonlinearOptions& options_;
  const Criteria& criteria_;  // c2, c3 and c5 (c1 and c4 are not the baseline's)
  std::array<const Pose<double>*, kMaxArms> target_{};
  std::array<bool, kMaxJoints> free_{};  // a parameter LM may move
  JointVector<double> held_{};           // values of the joints that are not free
  JointVector<double> reference_{};
  // Scratch of an evaluation.
  mutable JointVector<double> q_{};
  mutable LinkFrames<double> frames_;
  mutable Jacobian link_jacobian_;
};

class NonlinearSolver {
 public:
  // Fails (valid() false) for models without arms or beyond the fixed sizes.
  // Construct once; solve() allocates nothing.
  NonlinearSolver(const Model& model, const NonlinearOptions& options = NonlinearOptions(),
                  const Criteria& criteria = Criteria());
  NonlinearSolver(const NonlinearSolver&) = delete;
  NonlinearSolver& operator=(const NonlinearSolver&) = delete;

  bool valid() const { return valid_; }

  // The conventions of WholeBodySolver::solve: targets[a] is arm a's TCP
  // target in the root frame or nullptr to hold that arm; q_init holds all
  // joints; q_previous is the last command (c3; q_init if null). Returns all
  // joints with the passive ones recoupled (q_p = g(q)): the configuration
  // the robot takes, so the validity report sees what the coupling residual
  // cost in TCP accuracy.
  const SolveResult& solve(const Pose<double>* const* targets, const double* q_init,
                           const double* q_previous = nullptr);

  // Budget of the next solves: max_iterations lowers the configured
  // NonlinearOptions::max_iterations (there are no restarts).
  void setBudget(const SolveBudget& budget);

  // The optimiser's own joint vector of the last solve, passive joints as LM
  // left them (before recoupling).
  const JointVector<double>& iterate() const { return iterate_; }

 private:
  const Model& model_;
  NonlinearOptions options_;
  Criteria criteria_;
  bool valid_ = false;
  NonlinearProblem problem_;
  ceres::TinySolver<NonlinearProblem> lm_;
  JointVector<double> iterate_{};
  SolveResult result_;
};

}  // namespace hrik
