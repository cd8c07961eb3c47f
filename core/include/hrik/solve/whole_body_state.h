#pragma once
// What WholeBodyProblem keeps, in the spirit of Pinocchio's Model and Data:
// the structure a model and its options fix once (configure), the data of
// one solve (prepare), one evaluated point, and the best point of a solve.
// Read through the problem's accessors; nothing here is an interface.
#include <array>

#include "hrik/criteria/criteria.h"
#include "hrik/criteria/penalty.h"
#include "hrik/criteria/tilt.h"
#include "hrik/model/reach_bound.h"
#include "hrik/model/kinematics.h"
#include "hrik/solve/continuity.h"
#include "hrik/solve/derivatives.h"
#include "hrik/solve/whole_body_layout.h"
#include "hrik/srs/types.h"

namespace hrik::whole_body {

// Fixed by configure(): the variables, the torso chain, the criteria.
struct Structure {
  const Model* model = nullptr;
  Criteria criteria;
  Derivatives derivatives = Derivatives::kImplicit;
  double difference_step = 1e-7;
  Continuity continuity;                               // what bounds a step while continuing
  JointVector<double> inv_step_bound{};                // tracking: 1 / each joint's step bound
  WholeBodyLayout layout{0, 0};
  int num_torso = 0;                                   // torso variables, then one arm angle per arm
  std::array<int, kMaxBodyParameters> torso_joint{};   // joint index of each torso variable
  std::array<int, kMaxLinks> torso_links{};            // links the arm bases need, in order
  int num_torso_links = 0;
  // The revolute links between the root and each arm base: what moves it.
  std::array<std::array<int, kMaxLinks>, kMaxArms> base_chain{};
  std::array<int, kMaxArms> base_chain_length{};
  // Arms whose arm angle has gaps (a skewed shoulder; no shipped arm): their
  // LM variable picks the arm angle inside one feasible arc (arm_angle_arcs.cpp).
  std::array<bool, kMaxArms> mapped{};
  // Where each arm's shoulder and wrist can be (unreachable targets, the
  // restarts' feasibility phase).
  std::array<ArmReachBound, kMaxArms> reach_bound{};

  int variables() const { return num_torso + model->num_arms; }
  int armAngleIndex(int a) const { return num_torso + a; }
};

// Set by prepare() for one solve (restarts change the branches and arcs).
struct SolveData {
  std::array<const Pose<double>*, kMaxArms> target{};  // nullptr: arm inactive (holds its joints)
  std::array<ArmBranch, kMaxArms> branch{};
  JointVector<double> held{};                          // the initial configuration, passive recoupled
  JointVector<double> reference{};                     // previous command (c3/c4), all joints
  std::array<bool, kMaxJoints> solved_by_arm{};        // joint written by an active arm's closed form
  double motion_weight = 0;                            // c3 + c4 for this solve
  bool tracking = false;                               // q_previous given: c3 per step bound, c6, c5 of the tilts
  bool continues = false;                              // q_previous given (moving targets or not): steps are bounded
  std::array<double, kMaxArms> arc_centre{};           // a mapped arm's arc, by its centre where it was chosen
  std::array<Eigen::Vector3d, kMaxArms> wrist{};       // each active target's wrist centre, root frame
};

// Slopes of rows an evaluation has at hand, for the Jacobian at the same
// point: each joint's motion row (c3, with c6 while tracking) and, while
// tracking, each arm's tilts (kBodyTilts' order).
struct RowSlopes {
  JointVector<double> motion{};
  std::array<std::array<Penalty<double>, kBodyTilts.size()>, kMaxArms> tilt{};
};

// One evaluated point: its joints, the torso frames, each arm's solution
// and the slopes its rows had.
struct Evaluation {
  JointVector<double> q{};
  LinkFrames<double> frames;
  std::array<ArmSolution<double>, kMaxArms> arm{};
  RowSlopes slopes;
};

// The best point evaluated in a solve, by (every active TCP reached, every
// joint within its limits, every step within its bound while continuing (a
// reached point's), cost): what the solver returns, so a step that trades
// reach or limits for the other criteria is never handed out, and a
// continuation is not traded for a lower cost beyond the step bound.
struct BestPoint {
  bool any = false, reached = false, within = false, bounded = false;
  double cost = 0;
  int updates = 0;  // how often a better point replaced it
  std::array<double, kMaxBodyParameters> x{};
  JointVector<double> q{};
  CriteriaValues criteria;

  bool valid() const { return reached && within; }
  // Takes the point if it is better; r: its residuals (layout's size).
  void consider(const double* x_in, int num_variables, const double* r, const WholeBodyLayout& layout, bool reached_in,
                bool within_in, bool bounded_in, const JointVector<double>& q_in);
};

}  // namespace hrik::whole_body
