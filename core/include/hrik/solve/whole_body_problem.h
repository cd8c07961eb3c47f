#pragma once
// The whole body's least-squares problem: residuals of the optimisation
// variables (torso joints, one arm angle per arm) and their Jacobian. Every
// evaluation recouples the passive joints, computes the torso chain up to
// the arm bases and solves each active arm in closed form on its branch, so
// every evaluated point reaches the TCPs exactly unless a wrist is out of
// reach for that torso. The Jacobian comes from the arms' implicit joint
// rates chained with the torso's geometric Jacobian (implicit_jacobian.cpp),
// or from forward differences (difference_jacobian.cpp).
//
// WholeBodySolver runs it under TinySolver (through LmFunction); tests use
// the same public calls. Works at full capacity; fixed memory.
#include <array>

#include "hrik/criteria/penalty.h"
#include "hrik/solve/budget.h"
#include "hrik/solve/continuity.h"
#include "hrik/solve/whole_body_state.h"
#include "hrik/srs/analysis.h"

namespace hrik {

class WholeBodyProblem {
 public:
  // What configure() needs of the solver's options.
  struct Setup {
    Derivatives derivatives = Derivatives::kImplicit;  // or kFiniteDifferences
    double difference_step = 1e-7;                     // radians, forward differences
    // Arms with gaps in their arm angle get the arc mapping; false gives
    // them the raw arm angle (for comparison only).
    bool map_arm_angles = true;
    Continuity continuity;  // tracking: every joint's step bound
  };

  // Once per model. False for a model this problem does not cover (no arm,
  // too many variables or residuals).
  bool configure(const Model& model, const Setup& setup, const Criteria& criteria);

  // Once per solve (arguments as WholeBodySolver::solve; the input must be
  // valid): the held joints, the c3/c4 reference, the branches and the
  // initial variables x (kMaxBodyParameters values, zeros past the model's).
  void prepare(const Pose<double>* const* targets, const double* q_init, const double* q_previous,
               const Pose<double>* const* previous_targets, double* x);

  // The residuals at x (numResiduals() values) and whether every active arm
  // reached its TCP. The point becomes the one jacobian() differentiates,
  // and the best point of the solve if it is better.
  bool residuals(const double* x, double* r);
  // The Jacobian at the point residuals() evaluated last (x and r its
  // arguments), column-major with `rows` per column, into zeros.
  void jacobian(const double* x, const double* r, double* J, int rows);

  int numVariables() const { return structure_.variables(); }
  int numResiduals() const { return structure_.layout.size(); }
  const whole_body::Structure& structure() const { return structure_; }
  const whole_body::SolveData& solveData() const { return data_; }
  // The rest of this solve without the tracking criteria: when nothing
  // within the step bound reaches, reach must not be traded for a small step.
  void stopTracking() { data_.tracking = false; }
  const whole_body::Evaluation& lastPoint() const { return point_; }
  const whole_body::BestPoint& best() const { return best_; }

  // A solve that continues a previous command (limit_restoration.cpp): from
  // x (LM's best point), at most `rounds` constrained steps that put each
  // joint beyond its limit back just inside it, with the least change of the
  // linearised cost. True, with x moved, if x then reaches every TCP with
  // every joint within its limits and its step bound: that point is then the
  // best one. Otherwise the best point is left as it was.
  bool restoreLimits(double* x, int rounds);

  // Restarts (restarts.cpp). Whether at torso pose q every active arm's
  // wrist is within reach with an elbow angle joint 4 allows, and the
  // passive joints within their limits: the cheap test before a restart.
  bool torsoCanReach(const JointVector<double>& torso_pose);
  // The variables x of a restart from torso pose q: each active arm placed
  // by the complete arm-angle and branch search at that torso (its branch
  // may change for the rest of the solve). False if a passive joint is
  // beyond its limits or an arm finds nothing within its limits.
  // Restart k's branch preferences: bits 3a..3a+2 of branch_flips flip arm
  // a's elbow, wrist and shoulder signs (0: the initial configuration's).
  // Each arm's search stops once `deadline` (if any) has passed.
  bool restartPoint(const JointVector<double>& torso_pose, int search_levels, int branch_flips, double* x,
                    const Deadline* deadline = nullptr);
  // The feasibility phase (torso_feasibility.cpp): LM over the torso
  // variables of torso_pose on the conditions a restart needs before any
  // arm search (each active wrist within the distances joint 4 allows,
  // torso and passive joints within their limits), at most `iterations`
  // steps. True, with the pose moved, once they all hold.
  bool feasibleTorso(JointVector<double>& torso_pose, int iterations);
  // A conservative bound from the closed forms (hrik/model/reach_bound.h):
  // some active wrist is farther from every shoulder position the joints
  // above it allow than the arm reaches, so no torso pose helps.
  bool wristBeyondEveryTorsoPose() const;

 private:
  // Every active joint of q within its step bound of the previous command
  // (true when the solve does not continue one).
  bool stepsWithinBound(const JointVector<double>& q) const;
  // restoreLimits' rounds; true once x is within the limits.
  bool putBackInsideLimits(double* x, int rounds);
  // prepare()'s held torso joints moved into their limits (a tracking solve).
  void clampTorsoIntoLimits();
  // Evaluation (evaluation.cpp). Whether every active arm reached its TCP
  // and every joint is within its limits.
  struct Outcome {
    bool reached, within;
  };
  Outcome evaluate(const double* x, double* r, whole_body::Evaluation& e) const;
  // Arm a's residuals from its solution s at base; writes its joints into qv
  // (and, given slopes, its rows' slopes). False if one of them is beyond its limits.
  bool armResiduals(int a, const ArmSolution<double>& s, const Pose<double>& base, JointVector<double>& qv,
                    double* r, whole_body::RowSlopes* slopes = nullptr) const;
  // c2 and c3/c4 of joint j at qv; false if it is beyond its limits.
  bool jointResiduals(int j, const JointVector<double>& qv, double* r, whole_body::RowSlopes* slopes) const;
  // The rows whose function changes while tracking (criteria/step.h,
  // tilt.h): a joint's c3 (+ c6), an arm's c5 (its singularity distance, or
  // its shoulder, wrist and elbow tilts), and tilt i's penalty at cos/sin of the joints.
  Penalty<double> motionRow(int j, double q) const;
  // (tilts, if given: each tilt's penalty while tracking.)
  Penalty<double> singularRow(int a, const ArmSolution<double>& s, Penalty<double>* tilts = nullptr) const;
  Penalty<double> tiltOf(int a, int i, const double* cq, const double* sq) const;
  // Arm a's closed form at base for its LM variable u.
  ArmSolution<double> solveArmAt(int a, double u, const Pose<double>& base) const;

  // Skewed shoulders (arm_angle_arcs.cpp): the arm angle of arm a for its LM
  // variable u with the arm base at `base`, and the variable that gives arm
  // angle psi there, choosing the arc that contains psi (the nearest if none
  // does) for the rest of the solve. Elsewhere psi = u.
  double armAngleAt(int a, double u, const Pose<double>& base) const {
    return structure_.mapped[a] ? mappedArmAngle(a, u, base) : u;
  }
  double armVariableFor(int a, double psi, const Pose<double>& base);
  double mappedArmAngle(int a, double u, const Pose<double>& base) const;

  // Jacobians (implicit_jacobian.cpp, difference_jacobian.cpp).
  struct JacobianView;
  using JointRates = Eigen::Matrix<double, kMaxJoints, kMaxBodyParameters>;  // dq/dx of every joint
  void implicitJacobian(const double* x, const double* r, const JacobianView& J);
  void differenceJacobian(const double* x, const double* r, const JacobianView& J);
  // The implicit Jacobian's stages, in order.
  void torsoRates(const double* x, JointRates& rates) const;
  bool armRateColumns(int a, JointRates& rates, const JacobianView& J) const;  // false: rates do not apply
  void singularityColumns(int a, const JointRates& rates, const JacobianView& J) const;
  void armDifferenceColumns(const double* x, const double* r, const std::array<bool, kMaxArms>& arms,
                            JointRates& rates, const JacobianView& J);
  void jointCriteriaColumns(const JointRates& rates, const JacobianView& J) const;

  // The feasibility phase's residuals: one per arm, torso variable and
  // passive joint (zeros where there is none), each how far its value is
  // beyond its bounds narrowed by margin, and their squared norm.
  static constexpr int kFeasibilityRows = kMaxArms + kMaxBodyParameters + kMaxPassiveJoints;
  using FeasibilityRows = Eigen::Matrix<double, kFeasibilityRows, 1>;
  double feasibilityResiduals(const JointVector<double>& torso_pose, double margin, FeasibilityRows& r);
  // At most `iterations` LM steps on them from torso_pose; the cost left.
  // P: the fixed size of the variables (at least num_torso).
  static constexpr int kSmallTorso = kSmallBodyParameters - 2;
  double feasibilityLm(JointVector<double>& torso_pose, double margin, int iterations);
  template <int P>
  double feasibilityLm(JointVector<double>& torso_pose, double margin, int iterations);

  whole_body::Structure structure_;
  whole_body::SolveData data_;
  whole_body::Evaluation point_;    // the point residuals() evaluated last
  whole_body::Evaluation scratch_;  // perturbed points of the difference columns, restart poses
  whole_body::BestPoint best_;
};

}  // namespace hrik
