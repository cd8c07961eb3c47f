// Skewed shoulders (axes 1-3 meeting in a point but not orthogonal; no
// shipped arm): the arm angle then has gaps where the shoulder has no
// solution (feasibleSet, in closed form). For such an arm the LM variable u
// picks the arm angle inside one feasible arc, psi = centre + half_width *
// sin(u), the arc recomputed for the arm base pose of every evaluation, so
// every iterate reaches the TCP (a penalty on infeasibility alone lets LM
// settle just outside). The arc is chosen once per solve: the one that
// contains the initial arm angle, followed by its centre.
#include <algorithm>
#include <cmath>

#include "hrik/solve/whole_body_problem.h"
#include "hrik/srs/analysis.h"

namespace hrik {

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

double WholeBodyProblem::mappedArmAngle(int a, double u, const Pose<double>& base) const {
  const FeasibleSet f = armAngleArcs(structure_.model->arms[a], base, *data_.target[a], data_.branch[a].elbow);
  if (f.count == 0) return u;  // out of reach: the reach residual leads back
  const AngleInterval& arc = nearestArc(f, data_.arc_centre[a]);
  return wrapAngle(arc.centre + arc.half_width * fastSinCos(u).sin);
}

double WholeBodyProblem::armVariableFor(int a, double psi, const Pose<double>& base) {
  if (!structure_.mapped[a]) return psi;
  const FeasibleSet f = armAngleArcs(structure_.model->arms[a], base, *data_.target[a], data_.branch[a].elbow);
  if (f.count == 0) return psi;
  int k = 0;
  if (f.count == 2 && (f.interval[1].half_width - std::abs(wrapAngle(psi - f.interval[1].centre))) >
                          (f.interval[0].half_width - std::abs(wrapAngle(psi - f.interval[0].centre))))
    k = 1;  // the arc psi is in, or nearer to
  const AngleInterval& arc = f.interval[k];
  data_.arc_centre[a] = arc.centre;
  if (!(arc.half_width > 1e-12)) return 0.0;  // an arc shrunk to a point: its centre (no 0 / 0)
  return std::asin(std::clamp(wrapAngle(psi - arc.centre) / arc.half_width, -1.0, 1.0));
}

}  // namespace hrik
