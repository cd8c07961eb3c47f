// One evaluation of the whole-body residuals: passive joints recoupled, the
// torso chain up to the arm bases, every active arm in closed form on its
// branch, then every criterion's residual (layout: whole_body_layout.h).
#include <algorithm>

#include "hrik/criteria/elbow.h"
#include "hrik/criteria/joint_limits.h"
#include "hrik/criteria/motion.h"
#include "hrik/criteria/reach.h"
#include "hrik/criteria/singularity.h"
#include "hrik/criteria/step.h"
#include "hrik/criteria/tilt.h"
#include "hrik/solve/whole_body_problem.h"
#include "hrik/srs/analysis.h"

namespace hrik {

Penalty<double> WholeBodyProblem::motionRow(int j, double q) const {
  return data_.tracking ? trackingMotionPenalty(q, data_.reference[j], data_.motion_weight,
                                                structure_.inv_step_bound[j], structure_.criteria)
                        : motionPenalty(q, data_.reference[j], data_.motion_weight);
}

Penalty<double> WholeBodyProblem::tiltOf(int a, int i, const double* cq, const double* sq) const {
  const Arm& arm = structure_.model->arms[a];
  // Below the margin itself, not the last command's tilts (tilt.h): the
  // whole body's tilts also move its torso, and with those floors its
  // flagged solves doubled on tame paths (docs/tracking.md).
  return tiltPenalty(armAngleSingularityMeasure(arm.geometry, cq, sq, data_.branch[a], kBodyTilts[i]),
                     structure_.criteria.tilt_margin, structure_.criteria, TiltWeight::kWholeBody);
}

Penalty<double> WholeBodyProblem::singularRow(int a, const ArmSolution<double>& s, Penalty<double>* tilts) const {
  if (!data_.tracking) return singularityPenalty(s.singularity_distance, structure_.criteria);
  Penalty<double> sum;
  for (std::size_t i = 0; i < kBodyTilts.size(); ++i) {
    const Penalty<double> p = tiltOf(a, int(i), s.cos_q.data(), s.sin_q.data());
    if (tilts != nullptr) tilts[i] = p;
    sum.value += p.value;
    sum.active = sum.active || p.active;
  }
  return sum;
}

ArmSolution<double> WholeBodyProblem::solveArmAt(int a, double u, const Pose<double>& base) const {
  const Arm& arm = structure_.model->arms[a];
  return solveArm(arm.geometry, base, *data_.target[a], ArmAlgorithm::kArmAngle, armAngleAt(a, u, base),
                  data_.branch[a]);
}

inline bool WholeBodyProblem::jointResiduals(int j, const JointVector<double>& qv, double* r,
                                             whole_body::RowSlopes* slopes) const {
  const WholeBodyLayout& L = structure_.layout;
  const JointRange lim = jointLimits(*structure_.model, j, qv.data());
  const double gap = limitGap(qv[j], lim.lower, lim.upper);
  r[L.limit(j)] =
      limitPenalty(gap, structure_.criteria, BeyondLimit::kSteep, limitWeight(structure_.criteria, data_.tracking)).value;
  if (!structure_.model->joints[j].passive) {
    const Penalty<double> motion = motionRow(j, qv[j]);
    r[L.motion(j)] = motion.value;
    if (slopes != nullptr) slopes->motion[j] = motion.slope;
  }
  return gap >= 0.0;
}

bool WholeBodyProblem::armResiduals(int a, const ArmSolution<double>& s, const Pose<double>& base,
                                    JointVector<double>& qv, double* r, whole_body::RowSlopes* slopes) const {
  const Criteria& c = structure_.criteria;
  const WholeBodyLayout& L = structure_.layout;
  const Arm& arm = structure_.model->arms[a];
  for (int k = 0; k < kArmJoints; ++k) qv[arm.joint[k]] = s.q[k];
  r[L.reach(a)] = reachPenalty(s.reach_excess, c).value;
  r[L.singular(a)] = singularRow(a, s, slopes != nullptr ? slopes->tilt[a].data() : nullptr).value;
  bool within = true;
  for (int k = 0; k < kArmJoints; ++k) within = jointResiduals(arm.joint[k], qv, r, slopes) && within;
  if (elbowActs(c)) {
    const ArmPosture p = armPosture(arm.geometry, s.q.data());
    const Eigen::Vector3d elbow = base * (arm.geometry.shoulder + p.shoulder_rotation * arm.geometry.e);
    const Eigen::Vector3d d = elbowResidual(elbow, a, c);
    for (int i = 0; i < 3; ++i) r[L.elbow(a) + i] = d(i);
  }
  return within;
}

WholeBodyProblem::Outcome WholeBodyProblem::evaluate(const double* x, double* r, whole_body::Evaluation& e) const {
  const whole_body::Structure& s = structure_;
  const Model& m = *s.model;
  JointVector<double>& qv = e.q;
  std::fill(r, r + numResiduals(), 0.0);  // the rest are never written: callers pass zeros
  qv = data_.held;
  for (int i = 0; i < s.num_torso; ++i) qv[s.torso_joint[i]] = x[i];
  applyPassiveCouplings(m, qv.data());
  forwardKinematicsOf(m, qv.data(), s.torso_links.data(), s.num_torso_links, e.frames.data());
  bool reached = true, within = true;
  for (int a = 0; a < m.num_arms; ++a) {
    if (data_.target[a] == nullptr) continue;
    const Pose<double>& base = e.frames[m.arms[a].base_link];
    const ArmSolution<double>& arm = e.arm[a] = solveArmAt(a, x[s.armAngleIndex(a)], base);
    reached = reached && reachesTarget(arm.status);
    within = armResiduals(a, arm, base, qv, r, &e.slopes) && within;
  }
  // The joints no arm solve wrote: torso, passive, held arms.
  for (int j = 0; j < m.num_joints; ++j)
    if (!data_.solved_by_arm[j]) within = jointResiduals(j, qv, r, &e.slopes) && within;
  return {reached, within};
}

}  // namespace hrik
