// The solver configuration file: the shipped one is the defaults, good files
// set what they say, bad ones fail naming the file, the key, its line and
// what is wrong.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "hrik/loader/solver_config.h"
#include "test_support.h"

namespace hrik {
namespace {

// Writes text to a file of its own under the test's temporary directory.
std::string writeConfig(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "hrik_solver_config_" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

void expectSameWholeBody(const WholeBodyOptions& a, const WholeBodyOptions& b) {
  EXPECT_EQ(a.max_iterations, b.max_iterations);
  EXPECT_EQ(a.max_recovery_rounds, b.max_recovery_rounds);
  EXPECT_EQ(a.restoration_rounds, b.restoration_rounds);
  EXPECT_EQ(a.cost_change_tolerance, b.cost_change_tolerance);
  EXPECT_EQ(a.step_tolerance, b.step_tolerance);
  EXPECT_EQ(a.derivatives, b.derivatives);
  EXPECT_EQ(a.restarts, b.restarts);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.restart_search_levels, b.restart_search_levels);
  EXPECT_EQ(a.restart_draws, b.restart_draws);
  EXPECT_EQ(a.difference_step, b.difference_step);
  EXPECT_EQ(a.acquisition_levels, b.acquisition_levels);
  EXPECT_EQ(a.acquisition_torsos, b.acquisition_torsos);
}

void expectSameArm(const ArmIkOptions& a, const ArmIkOptions& b) {
  EXPECT_EQ(a.max_iterations, b.max_iterations);
  EXPECT_EQ(a.derivatives, b.derivatives);
  EXPECT_EQ(a.difference_step, b.difference_step);
  EXPECT_EQ(a.search_levels, b.search_levels);
  EXPECT_EQ(a.acquisition_levels, b.acquisition_levels);
}

// Every number of kCriteriaKeys, bit for bit (15 deg read back as 15 * pi / 180).
void expectSameCriteria(const Criteria& a, const Criteria& b) {
  for (const CriteriaKey& k : kCriteriaKeys) EXPECT_EQ(a.*(k.member), b.*(k.member)) << k.key;
}

void expectSameTolerances(const ValidityTolerances& a, const ValidityTolerances& b) {
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.rotation, b.rotation);
  EXPECT_EQ(a.limits, b.limits);
  EXPECT_EQ(a.coupling, b.coupling);
}

void expectSameTracking(const Continuity& a, const Continuity& b) {
  EXPECT_EQ(a.period, b.period);
  EXPECT_EQ(a.max_step, b.max_step);
  EXPECT_EQ(a.velocity_share, b.velocity_share);
}

TEST(SolverConfig, TheShippedFileIsTheDefaults) {
  SolverConfig c;
  LoadError err;
  ASSERT_TRUE(loadSolverConfig(std::string(HRIK_MODEL_DIR) + "/solver.yaml", &c, &err)) << err.what();
  const SolverConfig d;
  EXPECT_EQ(c.variant, d.variant);
  expectSameCriteria(c.criteria, d.criteria);
  expectSameWholeBody(c.whole_body, d.whole_body);
  expectSameArm(c.arm, d.arm);
  expectSameTolerances(c.tolerances, d.tolerances);
  expectSameTracking(c.tracking, d.tracking);
  EXPECT_TRUE(c.elbow_points.empty());
  // And the defaults are the solvers' own, but for the restarts the iterative variant needs.
  WholeBodyOptions body;
  body.restarts = kDefaultIterativeRestarts;
  expectSameCriteria(c.criteria, Criteria());
  expectSameWholeBody(c.whole_body, body);
  expectSameArm(c.arm, ArmIkOptions());
  expectSameTolerances(c.tolerances, ValidityTolerances());
  expectSameTracking(c.tracking, Continuity());
}

TEST(SolverConfig, AnEmptyFileKeepsEveryDefault) {
  SolverConfig c;
  LoadError err;
  ASSERT_TRUE(loadSolverConfig(writeConfig("empty", "# nothing\n"), &c, &err)) << err.what();
  const SolverConfig d;
  EXPECT_EQ(c.variant, d.variant);
  expectSameCriteria(c.criteria, d.criteria);
  expectSameWholeBody(c.whole_body, d.whole_body);
  expectSameArm(c.arm, d.arm);
  expectSameTracking(c.tracking, d.tracking);
}

TEST(SolverConfig, GoodValuesAreRead) {
  const std::string path = writeConfig("good",
                                       "variant: subchains-iterative\n"
                                       "whole_body:\n"
                                       "  max_iterations: 12\n"
                                       "  derivatives: finite-differences\n"
                                       "  cost_change_tolerance: 1e-8\n"
                                       "  restarts: 7\n"
                                       "  seed: 18446744073709551615\n"
                                       "  acquisition_levels: 0\n"
                                       "  acquisition_torsos: 3\n"
                                       "  restoration_rounds: 0\n"
                                       "criteria:\n"
                                       "  limit_margin_deg: 10\n"
                                       "  weights: {c1_elbow: 0.5, c3_motion: 0.2, c5_singular: 0}\n"
                                       "  elbow_points:\n"
                                       "    right: [0.1, -0.6, 0.9]\n"
                                       "    left: [0.1, 0.6, 0.9]\n"
                                       "arm:\n"
                                       "  derivatives: automatic\n"
                                       "  search_levels: 0\n"
                                       "  acquisition_levels: 10\n"
                                       "tolerances: {position: 1e-9, limits: 0}\n"
                                       "tracking: {velocity_share: 0.7}\n");
  SolverConfig c;
  LoadError err;
  ASSERT_TRUE(loadSolverConfig(path, &c, &err)) << err.what();
  EXPECT_EQ(c.file, path);
  EXPECT_EQ(c.variant, SolverVariant::kSubchainsIterative);
  EXPECT_EQ(c.whole_body.max_iterations, 12);
  EXPECT_EQ(c.whole_body.derivatives, Derivatives::kFiniteDifferences);
  EXPECT_EQ(c.whole_body.cost_change_tolerance, 1e-8);
  EXPECT_EQ(c.whole_body.restarts, 7);
  EXPECT_EQ(c.whole_body.restoration_rounds, 0);
  EXPECT_EQ(c.whole_body.seed, 18446744073709551615ull);
  EXPECT_DOUBLE_EQ(c.criteria.limit_margin, 10.0 * kPi / 180.0);
  EXPECT_EQ(c.criteria.weight_elbow, 0.5);
  EXPECT_EQ(c.criteria.weight_motion, 0.2);
  EXPECT_EQ(c.criteria.weight_singular, 0.0);
  EXPECT_EQ(c.criteria.weight_limits, Criteria().weight_limits);  // missing: default
  EXPECT_EQ(c.arm.derivatives, Derivatives::kAutomatic);
  EXPECT_EQ(c.arm.search_levels, 0);
  EXPECT_EQ(c.arm.acquisition_levels, 10);
  EXPECT_EQ(c.whole_body.acquisition_levels, 0);
  EXPECT_EQ(c.whole_body.acquisition_torsos, 3);
  EXPECT_EQ(c.arm.max_iterations, ArmIkOptions().max_iterations);
  EXPECT_EQ(c.tolerances.position, 1e-9);
  EXPECT_EQ(c.tolerances.limits, 0.0);
  EXPECT_EQ(c.tolerances.rotation, ValidityTolerances().rotation);
  EXPECT_EQ(c.tracking.velocity_share, 0.7);
  EXPECT_EQ(c.tracking.max_step, Continuity().max_step);
  ASSERT_EQ(c.elbow_points.size(), 2u);

  // Resolved against Justin: points by arm index, tolerances in both solvers.
  auto m = test::loadShipped("justin");
  SolverSettings s;
  ASSERT_TRUE(toSolverSettings(c, *m, &s, &err)) << err.what();
  EXPECT_EQ(s.variant, SolverVariant::kSubchainsIterative);
  EXPECT_EQ(s.criteria.weight_motion, 0.2);
  EXPECT_EQ(s.criteria.elbow_points[m->findArm("right")], Eigen::Vector3d(0.1, -0.6, 0.9));
  EXPECT_EQ(s.criteria.elbow_points[m->findArm("left")], Eigen::Vector3d(0.1, 0.6, 0.9));
  EXPECT_EQ(s.whole_body.tolerances.position, 1e-9);
  EXPECT_EQ(s.arm.tolerances.position, 1e-9);
  EXPECT_EQ(s.whole_body.restarts, 7);
  EXPECT_EQ(s.continuity.velocity_share, 0.7);
}

TEST(SolverConfig, VariantNamesRoundTrip) {
  for (const SolverVariantName& n : kSolverVariants) {
    SolverVariant v{};
    ASSERT_TRUE(solverVariantFromName(n.name, &v));
    EXPECT_EQ(v, n.variant);
    EXPECT_STREQ(toString(v), n.name);
  }
  SolverVariant v{};
  EXPECT_FALSE(solverVariantFromName("Subchains", &v));
}

struct BadCase {
  const char* name;
  const char* text;
  const char* element;  // expected in LoadError::element
  const char* message;  // expected in LoadError::message
};

class SolverConfigBad : public testing::TestWithParam<BadCase> {};

TEST_P(SolverConfigBad, NamesFileKeyLineAndProblem) {
  const BadCase& b = GetParam();
  const std::string path = writeConfig(b.name, b.text);
  SolverConfig c;
  c.whole_body.max_iterations = -42;  // untouched on failure
  LoadError err;
  ASSERT_FALSE(loadSolverConfig(path, &c, &err));
  EXPECT_EQ(err.file, path);
  EXPECT_NE(err.element.find(b.element), std::string::npos) << err.what();
  EXPECT_NE(err.message.find(b.message), std::string::npos) << err.what();
  EXPECT_NE(err.what().find(path), std::string::npos) << err.what();
  EXPECT_EQ(c.whole_body.max_iterations, -42);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SolverConfigBad,
    testing::Values(
        BadCase{"body_derivatives", "whole_body:\n  derivatives: automatic\n", "whole_body.derivatives (line 2)",
                "'automatic' is not one of: implicit, finite-differences"},
        BadCase{"unknown_top", "variant: subchains\nsolver: x\n", "solver (line 2)", "unknown key"},
        BadCase{"unknown_nested", "whole_body:\n  max_iterations: 3\n  max_iteration: 4\n",
                "whole_body.max_iteration (line 3)", "unknown key (expected one of: max_iterations"},
        BadCase{"unknown_weight", "criteria:\n  weights: {c6_speed: 1}\n", "criteria.weights.c6_speed (line 2)",
                "unknown key"},
        // The criteria live in one section now: a weight under a solver's section is unknown there.
        BadCase{"weight_in_a_solver_section", "arm:\n  weights: {c2_limits: 1}\n", "arm.weights (line 2)",
                "unknown key"},
        BadCase{"not_a_number", "arm:\n  difference_step: small\n", "arm.difference_step (line 2)",
                "'small' is not a number"},
        BadCase{"not_an_integer", "arm:\n  max_iterations: 2.5\n", "arm.max_iterations (line 2)",
                "'2.5' is not an integer"},
        BadCase{"list_for_number", "tolerances:\n  position: [1, 2]\n", "tolerances.position (line 2)",
                "expected a number"},
        BadCase{"section_not_map", "whole_body: 3\n", "whole_body (line 1)", "expected a mapping"},
        BadCase{"restoration_rounds", "whole_body:\n  restoration_rounds: 17\n",
                "whole_body.restoration_rounds (line 2)", "17 is out of range: must be in [0, 16]"},
        BadCase{"zero_iterations", "whole_body:\n  max_iterations: 0\n", "whole_body.max_iterations (line 2)",
                "0 is out of range: must be in [1, 100]"},
        BadCase{"duplicate_key", "whole_body:\n  max_iterations: 3\n  max_iterations: 4\n",
                "whole_body.max_iterations (line 3)", "given twice (first on line 2)"},
        BadCase{"duplicate_elbow_point", "criteria:\n  elbow_points:\n    right: [0, 0, 1]\n    right: [0, 1, 0]\n",
                "criteria.elbow_points.right (line 4)", "given twice (first on line 3)"},
        BadCase{"duplicate_section", "arm:\n  max_iterations: 3\narm:\n  search_levels: 4\n", "arm (line 3)",
                "given twice (first on line 1)"},
        BadCase{"too_many_iterations", "whole_body:\n  max_iterations: 101\n", "whole_body.max_iterations (line 2)",
                "101 is out of range: must be in [1, 100]"},
        BadCase{"too_many_arm_iterations", "arm:\n  max_iterations: 2000000000\n", "arm.max_iterations (line 2)",
                "must be in [1, 100]"},
        BadCase{"too_many_recovery_rounds", "whole_body:\n  max_recovery_rounds: 101\n",
                "whole_body.max_recovery_rounds (line 2)", "must be in [0, 100]"},
        BadCase{"negative_weight", "criteria:\n  weights:\n    c2_limits: -1\n",
                "criteria.weights.c2_limits (line 3)", "-1 is out of range: must not be negative"},
        BadCase{"infinite_weight", "criteria:\n  weights:\n    reach: .inf\n", "criteria.weights.reach (line 3)",
                "must be finite"},
        BadCase{"levels", "arm:\n  search_levels: 17\n", "arm.search_levels (line 2)", "must be in [0, 16]"},
        BadCase{"acquisition_levels", "whole_body:\n  acquisition_levels: -1\n", "whole_body.acquisition_levels (line 2)",
                "must be in [0, 16]"},
        BadCase{"acquisition_torsos", "whole_body:\n  acquisition_torsos: 65\n",
                "whole_body.acquisition_torsos (line 2)", "must be in [0, 64]"},
        BadCase{"arm_acquisition_levels", "arm:\n  acquisition_levels: 17\n", "arm.acquisition_levels (line 2)",
                "must be in [0, 16]"},
        BadCase{"margin_zero", "criteria:\n  limit_margin_deg: 0\n", "criteria.limit_margin_deg (line 2)",
                "must be in (0, 180]"},
        BadCase{"singular_margin", "criteria:\n  singular_margin: 1.5\n", "criteria.singular_margin (line 2)",
                "must be in (0, 1]"},
        BadCase{"velocity_share", "tracking:\n  velocity_share: 1.5\n", "tracking.velocity_share (line 2)",
                "must be in (0, 1]"},
        BadCase{"max_step_zero", "tracking: {max_step: 0}\n", "tracking.max_step (line 1)", "must be positive"},
        BadCase{"tolerance_zero", "tolerances:\n  rotation: 0\n", "tolerances.rotation (line 2)", "must be positive"},
        BadCase{"negative_seed", "whole_body:\n  seed: -1\n", "whole_body.seed (line 2)",
                "not a non-negative 64-bit integer"},
        BadCase{"variant", "variant: nonsense\n", "variant (line 1)",
                "'nonsense' is not one of: subchains, subchains-iterative, nonlinear"},
        BadCase{"iterative_no_restarts", "variant: subchains-iterative\nwhole_body:\n  restarts: 0\n",
                "whole_body.restarts (line 3)", "needs at least 1 restart"},
        BadCase{"derivatives", "arm:\n  derivatives: symbolic\n", "arm.derivatives (line 2)",
                "'symbolic' is not one of: finite-differences, automatic"},
        BadCase{"elbow_point", "criteria:\n  elbow_points:\n    right: [0.1, 0.2]\n",
                "criteria.elbow_points.right (line 3)", "expected [x, y, z]"},
        BadCase{"top_not_map", "- 1\n- 2\n", "document", "expected a mapping"},
        BadCase{"bad_yaml", "whole_body:\n  max_iterations: [1, 2\n", "line ", "not valid YAML"}),
    [](const testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(SolverConfig, AMissingFileIsNamed) {
  SolverConfig c;
  LoadError err;
  const std::string path = testing::TempDir() + "hrik_no_such_solver_config.yaml";
  ASSERT_FALSE(loadSolverConfig(path, &c, &err));
  EXPECT_EQ(err.file, path);
  EXPECT_NE(err.message.find("cannot open"), std::string::npos) << err.what();
}

TEST(SolverConfig, ElbowPointsMustNameArmsOfTheModel) {
  auto m = test::loadShipped("justin");
  SolverConfig c;
  LoadError err;
  ASSERT_TRUE(loadSolverConfig(writeConfig("elbow_arm", "criteria:\n  elbow_points:\n    middle: [0, 0, 1]\n"), &c,
                               &err));
  SolverSettings s;
  ASSERT_FALSE(toSolverSettings(c, *m, &s, &err));
  EXPECT_EQ(err.file, c.file);
  EXPECT_NE(err.element.find("criteria.elbow_points.middle (line 3)"), std::string::npos) << err.what();
  EXPECT_NE(err.message.find("no arm 'middle'"), std::string::npos) << err.what();
  EXPECT_NE(err.message.find("right"), std::string::npos) << err.what();
}

TEST(SolverConfig, AnElbowWeightNeedsAPointForEveryArm) {
  auto m = test::loadShipped("justin");
  SolverConfig c;
  LoadError err;
  ASSERT_TRUE(loadSolverConfig(
      writeConfig("elbow_weight", "criteria:\n  weights: {c1_elbow: 1}\n  elbow_points:\n    right: [0, 0, 1]\n"),
      &c, &err));
  SolverSettings s;
  ASSERT_FALSE(toSolverSettings(c, *m, &s, &err));
  EXPECT_NE(err.element.find("criteria.weights.c1_elbow (line 2)"), std::string::npos) << err.what();
  EXPECT_NE(err.message.find("no point for arm 'left'"), std::string::npos) << err.what();
}

}  // namespace
}  // namespace hrik
