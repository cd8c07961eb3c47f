// The whole-body Jacobian (implicit arm rates chained with the torso's
// geometric Jacobian, and its forward-difference fallback per arm) against
// Richardson-extrapolated central differences of the residuals themselves, at
// random points of Justin (passive coupling and variable limits included),
// with every criterion acting: c1 elbow points, c2 near limits, c3/c4 motion,
// c5 near singularities (always, never, and the default margin), and an arm
// out of reach (its columns by forward differences), and a passive joint
// driven by a user function instead of the linear coupling.
#include <gtest/gtest.h>

#include "hrik/solve/whole_body_problem.h"
#include "test_support.h"

namespace hrik {
namespace {

using Residuals = std::array<double, kMaxBodyResiduals>;

struct Case {
  const char* name;
  double singular_margin;  // 0: c5 never acts; 1: c5 always acts
  Derivatives derivatives;
  bool out_of_reach;       // the first arm's target 0.4 m out: that arm by differences
  bool user_coupling = false;  // torso_4 from a user function (value and gradient)
};

class WholeBodyJacobian : public ::testing::TestWithParam<Case> {};

TEST_P(WholeBodyJacobian, MatchesCentralDifferencesOfTheResiduals) {
  const Case& c = GetParam();
  auto m = test::loadShipped("justin");
  const test::WavyTorsoCoupling wavy(*m);
  if (c.user_coupling) wavy.install(*m);
  WholeBodyProblem::Setup setup;
  setup.derivatives = c.derivatives;
  Criteria criteria;
  criteria.singular_margin = c.singular_margin;
  criteria.weight_elbow = 0.3;
  criteria.elbow_points[0] = Eigen::Vector3d(0.2, -0.5, 0.8);
  criteria.elbow_points[1] = Eigen::Vector3d(0.2, 0.5, 0.8);
  criteria.limit_margin = 0.5;  // c2 acts on more joints
  WholeBodyProblem p;
  ASSERT_TRUE(p.configure(*m, setup, criteria));
  const int P = p.numVariables(), R = kMaxBodyResiduals;
  std::mt19937_64 rng(41);
  int compared = 0, skipped = 0, nonzero = 0;
  // The tracking rows' gains (c3 per step bound, c6, the tilts): their
  // slopes are checked relative to them.
  double tracking_gain = 1.0;
  for (int j = 0; j < m->num_joints; ++j)
    tracking_gain = std::max(tracking_gain, (criteria.weight_tracking_motion + criteria.weight_step) /
                                                stepBound(*m, j, setup.continuity));
  tracking_gain = std::max(tracking_gain, criteria.weight_tilt_body / criteria.tilt_margin);
  for (int n = 0; n < 300; ++n) {
    const bool tracking = n % 2 == 1;  // every other sample with the tracking criteria
    const JointVector<double> q = test::validConfiguration(*m, rng);
    JointVector<double> previous = q, other = q;
    for (int j = 0; j < m->num_joints; ++j) {
      previous[j] += std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
      other[j] += std::uniform_real_distribution<double>(-0.02, 0.02)(rng);
    }
    test::Targets t = test::tcpTargets(*m, other);  // targets near q: every arm reaches
    if (c.out_of_reach) t.pose[0].p += 0.4 * (t.pose[0].p - test::tcpTargets(*m, q).pose[1].p).normalized();
    std::array<double, kMaxBodyParameters> x;
    p.prepare(t.ptr.data(), q.data(), previous.data(), nullptr, x.data());
    if (!tracking) p.stopTracking();
    Residuals r{};
    std::array<double, kMaxBodyResiduals * kMaxBodyParameters> jac{};
    p.residuals(x.data(), r.data());
    p.jacobian(x.data(), r.data(), jac.data(), R);
    auto residualsAt = [&](int column, double step) {
      auto xs = x;
      xs[column] += step;
      Residuals rs{};
      p.residuals(xs.data(), rs.data());
      return rs;
    };
    const double h = 1e-5;
    for (int col = 0; col < P; ++col) {
      const Residuals plus = residualsAt(col, h), minus = residualsAt(col, -h);
      const Residuals plus2 = residualsAt(col, h / 2), minus2 = residualsAt(col, -h / 2);
      for (int k = 0; k < p.numResiduals(); ++k) {
        const double forward = (plus[k] - r[k]) / h, backward = (r[k] - minus[k]) / h;
        const double scale = 1.0 + std::abs(forward) + std::abs(backward);
        // A kink within h (a margin's edge, a min switching): no derivative to compare.
        if (std::abs(forward - backward) > 1e-3 * scale) {
          ++skipped;
          continue;
        }
        const double numeric = (4.0 * (plus2[k] - minus2[k]) / h - (plus[k] - minus[k]) / (2 * h)) / 3.0;
        ASSERT_NEAR(jac[col * R + k], numeric, 1e-5 * scale * (tracking ? tracking_gain : 1.0))
            << c.name << " sample " << n << " residual " << k << " variable " << col
            << (tracking ? " (tracking)" : "");
        ++compared;
        nonzero += std::abs(numeric) > 1e-6;
      }
    }
  }
  EXPECT_GT(compared, 300 * 5 * 30);
  EXPECT_GT(nonzero, 300 * 5 * 10) << "slopes that are not zero";
  std::printf("%s: %d compared, %d non-zero, %d at kinks\n", c.name, compared, nonzero, skipped);
  EXPECT_LT(skipped, compared / 20);
}

INSTANTIATE_TEST_SUITE_P(Derivatives, WholeBodyJacobian,
                         ::testing::Values(Case{"implicit", 0.26, Derivatives::kImplicit, false},
                                           Case{"implicit_without_c5", 0.0, Derivatives::kImplicit, false},
                                           Case{"implicit_c5_everywhere", 1.0, Derivatives::kImplicit, false},
                                           Case{"implicit_one_arm_out_of_reach", 0.26, Derivatives::kImplicit, true},
                                           Case{"implicit_user_coupling", 0.26, Derivatives::kImplicit, false, true},
                                           Case{"finite_differences", 0.26, Derivatives::kFiniteDifferences, false}),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace hrik
