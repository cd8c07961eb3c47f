// The torso poses from which a restart can work: every active wrist within
// the shoulder-wrist distances joint 4 allows (the elbow closed form), every
// torso and passive joint within its limits. These conditions, not the
// criteria, are what a random torso pose mostly fails, and the set they
// leave can be thin (both arms nearly stretched): rather than drawing until
// a pose lands in it, LM on their hinge residuals carries each draw there.
#include <algorithm>
#include <cmath>

#include "hrik/solve/whole_body_problem.h"

namespace hrik {

namespace {

// LM aims at kAim inside every bound: a pose on the edge of the reach set
// has a stretched elbow, which the criteria then have to undo. Where the set
// is thinner than that (both arms nearly stretched), LM ends at its best
// compromise, and if that is not kMargin inside every bound (so the closed
// forms' own checks never see it on an edge), LM goes on aiming there.
constexpr double kAim = 0.1;      // metres or radians
constexpr double kMargin = 1e-6;

double hinge(double v, double lo, double hi) { return v < lo ? lo - v : v > hi ? v - hi : 0.0; }

}  // namespace

bool WholeBodyProblem::wristBeyondEveryTorsoPose() const {
  const Model& m = *structure_.model;
  for (int a = 0; a < m.num_arms; ++a) {
    if (data_.target[a] == nullptr) continue;
    const ArmReachBound& b = structure_.reach_bound[a];
    // The bound is conservative; the slack only absorbs rounding.
    if ((data_.wrist[a] - b.centre).norm() > b.wristRadius() * (1.0 + 1e-9) + 1e-9) return true;
  }
  return false;
}

double WholeBodyProblem::feasibilityResiduals(const JointVector<double>& torso_pose, double margin,
                                              FeasibilityRows& r) {
  const whole_body::Structure& st = structure_;
  const Model& m = *st.model;
  JointVector<double> q = torso_pose;
  applyPassiveCouplings(m, q.data());
  forwardKinematicsOf(m, q.data(), st.torso_links.data(), st.num_torso_links, scratch_.frames.data());
  r.setZero();
  int n = 0;
  for (int a = 0; a < m.num_arms; ++a, ++n) {
    if (data_.target[a] == nullptr) continue;
    const Arm& arm = m.arms[a];
    const Pose<double>& base = scratch_.frames[arm.base_link];
    const double distance = (data_.wrist[a] - (base.p + base.R * arm.geometry.shoulder)).norm();
    const ReachRange& reach = st.reach_bound[a].reach;
    r(n) = hinge(distance, reach.lower + margin, reach.upper - margin);
  }
  n = kMaxArms;
  for (int i = 0; i < st.num_torso; ++i, ++n) {
    const int j = st.torso_joint[i];
    const JointRange lim = jointLimits(m, j, q.data());
    r(n) = hinge(q[j], lim.lower + margin, lim.upper - margin);
  }
  n = kMaxArms + kMaxBodyParameters;
  for (int k = 0; k < m.num_passive; ++k, ++n) {
    const int j = m.passive[k].joint;
    const JointRange lim = jointLimits(m, j, q.data());
    r(n) = hinge(q[j], lim.lower + margin, lim.upper - margin);
  }
  return r.squaredNorm();
}

template <int P>
double WholeBodyProblem::feasibilityLm(JointVector<double>& torso_pose, double margin, int iterations) {
  constexpr double kStep = 1e-7;  // forward differences, radians
  const int n = structure_.num_torso;
  FeasibilityRows r, trial;
  double cost = feasibilityResiduals(torso_pose, margin, r);
  Eigen::Matrix<double, kFeasibilityRows, P> J = Eigen::Matrix<double, kFeasibilityRows, P>::Zero();
  double lambda = 1e-4;
  for (int it = 0; it < iterations && cost > 0.0; ++it) {
    for (int i = 0; i < n; ++i) {
      JointVector<double> q = torso_pose;
      q[structure_.torso_joint[i]] += kStep;
      feasibilityResiduals(q, margin, trial);
      J.col(i) = (trial - r) / kStep;
    }
    // Coefficient-based products: the blocked GEMM's packing costs more than
    // these products at this size.
    Eigen::Matrix<double, P, P> A = J.transpose().lazyProduct(J);
    const Eigen::Matrix<double, P, 1> g = J.transpose().lazyProduct(r);
    for (int i = n; i < P; ++i) A(i, i) = 1.0;  // columns of no variable
    bool accepted = false;
    for (int tries = 0; tries < 6 && !accepted; ++tries) {
      Eigen::Matrix<double, P, P> D = A;
      for (int i = 0; i < n; ++i) D(i, i) += lambda * std::max(A(i, i), 1e-9);
      const Eigen::Matrix<double, P, 1> step = -D.ldlt().solve(g);
      JointVector<double> q = torso_pose;
      for (int i = 0; i < n; ++i) q[structure_.torso_joint[i]] += step(i);
      const double c = feasibilityResiduals(q, margin, trial);
      if (c < cost) {
        torso_pose = q, r = trial, cost = c, accepted = true;
        lambda = std::max(0.1 * lambda, 1e-12);
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) break;  // a local minimum of the violation
  }
  return cost;
}

double WholeBodyProblem::feasibilityLm(JointVector<double>& torso_pose, double margin, int iterations) {
  // A small torso (Justin's three joints) at its own size: the 8 x 8
  // factorisation was most of this phase's time.
  return structure_.num_torso <= kSmallTorso ? feasibilityLm<kSmallTorso>(torso_pose, margin, iterations)
                                             : feasibilityLm<kMaxBodyParameters>(torso_pose, margin, iterations);
}

bool WholeBodyProblem::feasibleTorso(JointVector<double>& torso_pose, int iterations) {
  FeasibilityRows r;
  if (feasibilityResiduals(torso_pose, kMargin, r) == 0.0) return true;  // already inside: keep the draw
  if (feasibilityLm(torso_pose, kAim, iterations) == 0.0 || feasibilityResiduals(torso_pose, kMargin, r) == 0.0)
    return true;
  return feasibilityLm(torso_pose, kMargin, iterations) == 0.0;  // a set thinner than the aim
}

}  // namespace hrik
