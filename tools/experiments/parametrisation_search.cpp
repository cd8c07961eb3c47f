#include "parametrisation_search.h"

#include <algorithm>
#include <cmath>

namespace hrik::experiment {

namespace {

// The searched set as intervals of the real line, walked by arc length.
struct Domain {
  static constexpr int kMax = 2 * 5;  // two arcs, each shifted by whole turns into the limits
  double lo[kMax], hi[kMax];
  int count = 0;
  double length = 0;

  void add(double a, double b) {
    if (b <= a || count == kMax) return;
    lo[count] = a, hi[count] = b, ++count, length += b - a;
  }
  // Arc-length coordinate of the point of the domain nearest to value.
  double coordinate(double value) const {
    double s = 0, best_s = 0, best_d = INFINITY;
    for (int i = 0; i < count; ++i) {
      const double v = std::clamp(value, lo[i], hi[i]);
      if (std::abs(v - value) < best_d) best_d = std::abs(v - value), best_s = s + (v - lo[i]);
      s += hi[i] - lo[i];
    }
    return best_s;
  }
  double valueAt(double s) const {
    for (int i = 0; i < count; ++i) {
      if (s <= hi[i] - lo[i]) return lo[i] + s;
      s -= hi[i] - lo[i];
    }
    return hi[count - 1];
  }
};

Domain domainOf(const FeasibleSet& f, bool bounded, double lower, double upper) {
  Domain d;
  for (int i = 0; i < f.count; ++i) {
    const double hw = std::min(f.interval[i].half_width, kPi);
    const double a = f.interval[i].centre - hw, b = f.interval[i].centre + hw;
    if (!bounded) {
      d.add(a, b);
      continue;
    }
    for (int k = -2; k <= 2; ++k) d.add(std::max(a + 2 * kPi * k, lower), std::min(b + 2 * kPi * k, upper));
  }
  return d;
}

}  // namespace

ParametrisationSearch searchParametrisation(const SrsGeometry& g, const Pose<double>& base, const Pose<double>& target,
                                            const ArmLimits& limits, ArmAlgorithm algorithm, const double* q_init,
                                            int levels) {
  ParametrisationSearch out;
  const ArmTarget<double> t = prepareArmTarget(g, base, target);
  if (t.reach_excess > ArmSolveOptions().reach_tolerance) return out;
  const ArmBranch preferred = branchOf(g, algorithm, q_init);
  const double start = redundancyValueOf(g, algorithm, q_init);
  const int fixed = fixedJointIndex(algorithm);
  const ElbowChoices elbows = elbowChoices(g, t, limits, preferred.elbow);
  Domain domain[2];
  double start_s[2];
  bool usable[2];
  for (int e = 0; e < 2; ++e) {
    const FeasibleSet f = feasibleSet(g, t, elbows.sign[e], algorithm);
    domain[e] = fixed >= 0 ? domainOf(f, true, limits.lower[fixed], limits.upper[fixed]) : domainOf(f, false, 0, 0);
    start_s[e] = domain[e].coordinate(fixed >= 0 ? start : wrapAngle(start));
    usable[e] = domain[e].count > 0 && elbows.within[e];
  }
  if (!usable[0] && !usable[1]) return out;
  for (int j = 0; j < (1 << levels); ++j) {
    ++out.samples;
    const double fraction = static_cast<double>(bitReversed(j, levels)) / (1 << levels);
    for (int e = 0; e < 2; ++e) {
      if (!usable[e]) continue;
      const double s = std::fmod(start_s[e] + fraction * domain[e].length, domain[e].length);
      int shoulder_sign, wrist_sign;
      if (firstWithinLimits(g, t, elbows.stage[e], algorithm, domain[e].valueAt(s), preferred, limits, out.solution,
                            &shoulder_sign, &wrist_sign)) {
        out.found = true;
        return out;
      }
    }
  }
  return out;
}

}  // namespace hrik::experiment
