#pragma once
// Whole-body inverse kinematics with closed-form sub-chains (the source's
// "closed form subchains" variant): the optimisation variables are the
// active joints that belong to no arm (Justin's torso q1..q3) and one arm
// angle per arm. Every evaluation updates the passive joints, the torso
// frames and the arm base frames, then solves each arm in closed form, so
// both TCPs are reached exactly by construction; Levenberg-Marquardt
// (ceres::TinySolver, fixed sizes) only trades the criteria:
//   reach  heavily weighted, continuous: metres beyond an arm's reach, so LM
//          walks back from torso poses where a wrist cannot be reached;
//   c1     elbow preference: distance of each elbow to a point (optional);
//   c2     joint limits, variable ones evaluated at every iteration;
//   c3/c4  joint motion from the previous command, weighted more when the
//          TCP targets move little (no null-space drift when they stand still);
//   c5     singularity margins of the closed forms.
// The restart variant is WholeBodyOptions::restarts; the source's nonlinear
// baseline, for comparison, is NonlinearSolver (nonlinear_solver.h).
#include <ceres/tiny_solver.h>

#include <array>
#include <cstdint>

#include "hrik/solve/arm_ik.h"
#include "hrik/criteria/criteria.h"
#include "hrik/solve/budget.h"
#include "hrik/solve/result.h"
#include "hrik/srs/analysis.h"
#include "hrik/model/validity.h"

namespace hrik {

constexpr int kMaxBodyParameters = 8;  // torso joints + arm angles
constexpr int kMaxBodyResiduals = 2 * kMaxArms + 2 * kMaxJoints + 3 * kMaxArms;

struct WholeBodyOptions {
  int max_iterations = 4;                    // TinySolver iterations per solve
  int max_recovery_rounds = 5;               // more rounds of max_iterations while no valid point was found
  // The notes' stop rules besides n: LM stops when a step lowers the cost
  // (sum of squared residuals / 2) by less than this, or moves x by less
  // than step_tolerance * |x|. 1e-4: while tracking, the first step from the
  // warm start leaves less than that to gain (the tray demo's whole cost is
  // ~2e-6; where joint limits act, ~0.1), so one Jacobian serves most
  // solves, and the criteria end as low as with 1e-5 (docs/benchmarks.md);
  // 1e-10 optimises them further (5 % lower on the tray) for about 1.5x the time.
  double cost_change_tolerance = 1e-4;
  double step_tolerance = 1e-6;
  // The restart variant ("subchains-iterative"): while nothing valid was
  // found, restart from torso poses (the best one first, then random within
  // the limits), each arm placed by a complete arm-angle and branch search
  // at that torso, then LM. 0 = the plain variant. Deterministic: the random
  // torso poses come from `seed` afresh in every solve.
  int restarts = 0;
  std::uint64_t seed = 1;
  int restart_search_levels = 5;             // 2^levels arm-angle samples per arm and restart
  int restart_draws = 16;                    // random torso poses tried per restart for one that
                                             // keeps both wrists in reach (cheap: torso chain only)
  Derivatives derivatives = Derivatives::kImplicit;  // or kFiniteDifferences (comparison)
  double difference_step = 1e-7;             // radians, forward differences
  ValidityTolerances tolerances;
};

// The residuals of the optimisation variables and their Jacobian, by the
// arms' implicit joint rates (arm_rates.h) chained with the torso's geometric
// Jacobian, or by forward differences (options). Works at full capacity;
// TinySolver sees it through WholeBodyLmProblem, sized to the model.
class WholeBodyProblem {
 public:
  enum { NUM_RESIDUALS = kMaxBodyResiduals, NUM_PARAMETERS = kMaxBodyParameters };
  // Column-major, `rows` per column: TinySolver's own storage.
  struct JacobianView {
    double* data;
    int rows;
    double& operator()(int k, int c) const { return data[c * rows + k]; }
  };

  // Once per model: the variables, the torso chain. False for a model this
  // problem does not cover (too many variables or residuals, no arm).
  bool configure(const Model& model, const WholeBodyOptions* options, const Criteria* criteria);
  // Once per solve (arguments as WholeBodySolver::solve; q_init must be
  // valid input): the held joints, c3/c4 references, branches, and the
  // initial variables x (NUM_PARAMETERS, padded with zeros).
  void prepare(const Pose<double>* const* targets, const double* q_init, const double* q_previous,
               const Pose<double>* const* previous_targets, double* x);
  // x: num_parameters values; r: num_residuals (>= residualCount()); the
  // Jacobian (may be null) num_residuals x num_parameters.
  bool compute(const double* x, int num_parameters, double* r, int num_residuals, double* jacobian) const;
  int residualCount() const { return 5 * model->num_arms + 2 * model->num_joints; }
  int variableCount() const { return num_torso + model->num_arms; }

  // Set up by configure() and prepare().
  const Model* model = nullptr;
  const WholeBodyOptions* options = nullptr;
  const Criteria* criteria = nullptr;
  int num_torso = 0;                                   // torso variables, then one arm angle per arm
  std::array<int, kMaxBodyParameters> torso_joint{};   // joint index of each torso variable
  std::array<const Pose<double>*, kMaxArms> target{};  // nullptr: arm inactive (holds its joints)
  std::array<ArmBranch, kMaxArms> branch{};
  JointVector<double> reference{};                     // previous command (c3/c4), all joints
  std::array<bool, kMaxJoints> solved_by_arm{};        // joint written by an active arm's closed form
  double motion_weight = 0;                            // c3 + c4 for this solve
  JointVector<double> held{};                          // the initial configuration, passive recoupled
  std::array<int, kMaxLinks> torso_links{};            // links the arm bases need, in order
  int num_torso_links = 0;
  // The revolute links between the root and each arm base: what moves it.
  std::array<std::array<int, kMaxLinks>, kMaxArms> base_chain{};
  std::array<int, kMaxArms> base_chain_length{};
  // Arms whose arm angle has gaps (a skewed shoulder; no shipped arm): their
  // LM variable u picks the arm angle inside one feasible arc,
  // psi = centre + half_width * sin(u) (design notes, point 3), the arc
  // recomputed for the arm base pose of every evaluation, so every iterate
  // reaches the TCP. Elsewhere psi = u.
  std::array<bool, kMaxArms> mapped{};
  std::array<double, kMaxArms> arc_centre{};  // this solve's arc, by its centre where it was chosen
  // The arm angle of arm a for its LM variable u with the arm base at `base`.
  double armAngleAt(int a, double u, const Pose<double>& base) const;
  // The LM variable that gives arm angle psi at `base`, choosing the arc
  // that contains psi (the nearest if none does) for the rest of the solve.
  double armVariableFor(int a, double psi, const Pose<double>& base);
  // One evaluated point: its joints, the torso frames and each arm's solution.
  struct Evaluation {
    JointVector<double> q{};
    LinkFrames<double> frames;
    std::array<ArmSolution<double>, kMaxArms> arm{};
  };
  // The point last evaluated (not a perturbation), reused when TinySolver
  // asks for its Jacobian, and the scratch of the difference columns.
  mutable Evaluation point, scratch;
  mutable bool cached = false;
  mutable std::array<double, NUM_PARAMETERS> cached_x{};  // padded with zeros
  mutable std::array<double, NUM_RESIDUALS> cached_r{};
  // Trial points evaluated in this LM run: the Jacobian after the last
  // allowed step would only be used to stop, so it is not computed.
  mutable int trials = 0;
  // The best point evaluated so far, by (every active TCP reached, every
  // joint within its limits, cost): what solve() returns, so a step that
  // trades reach or limits for the other criteria is never handed out.
  struct Best {
    bool any = false, reached = false, within = false;
    double cost = 0;
    int updates = 0;  // how often a better point replaced it
    std::array<double, NUM_PARAMETERS> x{};
    JointVector<double> q{};
    CriteriaValues criteria;
  };
  mutable Best best;

  // Returns whether every active arm reached its TCP.
  bool evaluate(const double* x, double* r, Evaluation& e) const;
  // Jacobian at `point` (x, residuals r): implicit rates, or forward
  // differences per arm where those do not apply (out of reach, at a
  // closed-form singularity).
  void implicitJacobian(const double* x, const double* r, const JacobianView& J) const;
  void differenceJacobian(const double* x, const double* r, const JacobianView& J) const;

 private:
  void consider(const double* x, const double* r, bool reached) const;
  void armResiduals(int a, const ArmSolution<double>& s, const Pose<double>& base, JointVector<double>& qv,
                    double* r) const;
  // c2 and c3/c4 of joint j at qv.
  void jointResiduals(int j, const JointVector<double>& qv, double* r) const;
  int armAngleIndex(int a) const { return num_torso + a; }
};

// What TinySolver sees: the problem at the model's size, so its normal
// equations are no larger than the model needs (Justin: 5 x 46 of 8 x 84).
template <int P, int R>
struct WholeBodyLmProblem {
  using Scalar = double;
  enum { NUM_RESIDUALS = R, NUM_PARAMETERS = P };
  const WholeBodyProblem* problem = nullptr;
  bool operator()(const double* x, double* r, double* jacobian) const {
    return problem->compute(x, P, r, R, jacobian);
  }
};

class WholeBodySolver {
 public:
  // Fails (valid() false) for models this solver does not cover: more than
  // kMaxBodyParameters variables. Construct once; solve() allocates nothing.
  WholeBodySolver(const Model& model, const WholeBodyOptions& options = WholeBodyOptions(),
                  const Criteria& criteria = Criteria());
  WholeBodySolver(const WholeBodySolver&) = delete;
  WholeBodySolver& operator=(const WholeBodySolver&) = delete;

  bool valid() const { return valid_; }
  // Budget of the next solves (a target message may ask for one), within
  // the configured LM iterations per run and restarts.
  void setBudget(const SolveBudget& budget);
  int numVariables() const { return problem_.variableCount(); }
  // The fixed sizes TinySolver runs at for this model.
  int lmParameters() const { return use_small_ ? int(SmallLm::NUM_PARAMETERS) : int(LargeLm::NUM_PARAMETERS); }
  int lmResiduals() const { return use_small_ ? int(SmallLm::NUM_RESIDUALS) : int(LargeLm::NUM_RESIDUALS); }

  // targets[a]: arm a's TCP target in the root frame, or nullptr to hold that
  // arm. q_init: the initial configuration (all joints); q_previous: the last
  // command (c3/c4; q_init if null); previous_targets: the targets the last
  // command answered (c4; none if null).
  const SolveResult& solve(const Pose<double>* const* targets, const double* q_init,
                               const double* q_previous = nullptr,
                         const Pose<double>* const* previous_targets = nullptr);

 private:
  // Whether at torso pose q every active arm's wrist is within its reach and
  // the passive joints within their limits (the cheap test before a restart).
  bool torsoCanReach(const JointVector<double>& torso_pose, const Pose<double>* const* targets);
  // One LM run from x (counted into r.iterations).
  void runLm(Eigen::Matrix<double, kMaxBodyParameters, 1>& x, SolveResult& r);
  template <class Function>
  void runLmWith(ceres::TinySolver<Function>& lm, const Function& f, Eigen::Matrix<double, kMaxBodyParameters, 1>& x,
                 SolveResult& r);
  // One restart from torso pose q (arms searched there); true if LM ran.
  bool restartFrom(const JointVector<double>& torso_pose, const Pose<double>* const* targets, SolveResult& r);

  const Model& model_;
  WholeBodyOptions options_;
  const WholeBodyOptions configured_;
  const Criteria criteria_;
  bool valid_ = false;
  WholeBodyProblem problem_;
  // Two arms on up to three torso joints (Justin), and anything else.
  using SmallLm = WholeBodyLmProblem<5, 48>;
  using LargeLm = WholeBodyLmProblem<kMaxBodyParameters, kMaxBodyResiduals>;
  SmallLm small_;
  LargeLm large_;
  bool use_small_ = false;
  ceres::TinySolver<SmallLm> lm_small_;
  ceres::TinySolver<LargeLm> lm_large_;
  SolveResult result_;
};

}  // namespace hrik
