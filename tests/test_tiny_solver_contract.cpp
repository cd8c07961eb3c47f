// What our solvers rely on in ceres::TinySolver (hrik/solve/lm_function.h),
// pinned on small problems, so that an upgrade which changes it fails here
// instead of changing the solvers' results unnoticed:
//   1. x0 with its Jacobian, then one trial point per iteration without; an
//      accepted trial is evaluated again, with the Jacobian, at the same x,
//      unless its cost change ended the run; a rejected one never again;
//   2. n iterations allow n - 1 trial points;
//   3. function_tolerance is compared with twice the cost change.
// And LmFunction over that sequence: each point evaluated once, the Jacobian
// that can only end the run skipped, the same minimiser either way.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "hrik/solve/lm_function.h"

namespace hrik {
namespace {

// Rosenbrock's valley as least squares: LM rejects steps on its way down.
struct Rosenbrock {
  bool residuals(const double* x, double* r) const {
    r[0] = 10.0 * (x[1] - x[0] * x[0]);
    r[1] = 1.0 - x[0];
    return true;
  }
  void jacobian(const double* x, const double*, double* J, int rows) const {
    J[0] = -20.0 * x[0], J[rows] = 10.0;  // column-major
    J[1] = -1.0, J[rows + 1] = 0.0;
  }
};

// A linear fit r = A x - b: one Gauss-Newton step solves it.
struct Linear {
  bool residuals(const double* x, double* r) const {
    r[0] = x[0] + 2.0 * x[1] - 3.0;
    r[1] = 3.0 * x[0] - x[1] - 1.0;
    return true;
  }
  void jacobian(const double*, const double*, double* J, int rows) const {
    J[0] = 1.0, J[rows] = 2.0;
    J[1] = 3.0, J[rows + 1] = -1.0;
  }
  double cost(const double* x) const {
    double r[2];
    residuals(x, r);
    return 0.5 * (r[0] * r[0] + r[1] * r[1]);
  }
};

// TinySolver's Function over a problem, recording every call.
template <class Problem>
struct Recording {
  using Scalar = double;
  enum { NUM_RESIDUALS = 2, NUM_PARAMETERS = 2 };
  struct Call {
    std::array<double, 2> x;
    bool jacobian;
  };
  Problem problem;
  mutable std::vector<Call> calls;
  bool operator()(const double* x, double* r, double* J) const {
    calls.push_back({{x[0], x[1]}, J != nullptr});
    problem.residuals(x, r);
    if (J != nullptr) problem.jacobian(x, r, J, NUM_RESIDUALS);
    return true;
  }
};

using Vec2 = Eigen::Matrix<double, 2, 1>;

TEST(TinySolverContract, EvaluatesAnAcceptedTrialPointTwiceAndARejectedOneOnce) {
  Recording<Rosenbrock> f;
  ceres::TinySolver<Recording<Rosenbrock>> lm;
  lm.options.max_num_iterations = 25;     // short of the minimum, which it reaches after ~35
  lm.options.function_tolerance = 0.0;  // no other stop
  lm.options.parameter_tolerance = 0.0;
  lm.options.gradient_tolerance = 0.0;
  lm.options.cost_threshold = 0.0;
  Vec2 x(-1.2, 1.0);
  const auto summary = lm.Solve(f, &x);
  ASSERT_GE(f.calls.size(), 3u);
  EXPECT_TRUE(f.calls[0].jacobian);
  EXPECT_EQ(f.calls[0].x, (std::array<double, 2>{-1.2, 1.0}));
  int trials = 0, accepted = 0, rejected = 0;
  for (size_t i = 1; i < f.calls.size(); ++i) {
    if (!f.calls[i].jacobian) {
      ++trials;
      continue;
    }
    // A Jacobian is asked for only right after a trial, at that very point.
    ASSERT_FALSE(f.calls[i - 1].jacobian) << i;
    EXPECT_EQ(f.calls[i].x, f.calls[i - 1].x) << i;
    ++accepted;
  }
  for (size_t i = 1; i + 1 < f.calls.size(); ++i)
    if (!f.calls[i].jacobian && !f.calls[i + 1].jacobian) {
      ++rejected;  // the next trial starts from the same point again, so it differs
      EXPECT_NE(f.calls[i].x, f.calls[i + 1].x) << i;
    }
  EXPECT_GT(accepted, 5);
  EXPECT_GT(rejected, 0) << "the valley should make LM reject steps";
  // One trial per iteration after the first evaluation, and no more.
  EXPECT_EQ(summary.status, ceres::TinySolver<Recording<Rosenbrock>>::HIT_MAX_ITERATIONS);
  EXPECT_EQ(trials, lm.options.max_num_iterations - 1);
}

TEST(TinySolverContract, NIterationsAllowNMinusOneTrialPoints) {
  for (int n : {1, 2, 3, 4, 7}) {
    Recording<Rosenbrock> f;
    ceres::TinySolver<Recording<Rosenbrock>> lm;
    lm.options.max_num_iterations = n;
    lm.options.function_tolerance = 0.0;
    lm.options.parameter_tolerance = 0.0;
    lm.options.gradient_tolerance = 0.0;
    lm.options.cost_threshold = 0.0;
    Vec2 x(-1.2, 1.0);
    EXPECT_EQ(lm.Solve(f, &x).iterations, n);
    int trials = 0;
    for (const auto& c : f.calls) trials += !c.jacobian;
    EXPECT_EQ(trials, n - 1) << n;
  }
}

// The first step of the linear fit lowers the cost by `drop`; TinySolver
// stops after it iff its function_tolerance exceeds 2 * drop.
TEST(TinySolverContract, ComparesTheToleranceWithTwiceTheCostChange) {
  const Linear problem;
  const double x0[2] = {0.0, 0.0};
  double drop = 0;
  {
    Recording<Linear> f;
    ceres::TinySolver<Recording<Linear>> lm;
    lm.options.function_tolerance = 0.0;
    Vec2 x(x0[0], x0[1]);
    lm.Solve(f, &x);
    ASSERT_GE(f.calls.size(), 3u);
    ASSERT_FALSE(f.calls[1].jacobian);
    drop = problem.cost(x0) - problem.cost(f.calls[1].x.data());
    ASSERT_GT(drop, 1.0);
  }
  auto stopsAfterTheFirstStep = [&](double tolerance) {
    Recording<Linear> f;
    ceres::TinySolver<Recording<Linear>> lm;
    lm.options.function_tolerance = tolerance;
    Vec2 x(x0[0], x0[1]);
    lm.Solve(f, &x);
    return f.calls.size() == 2;  // x0 with its Jacobian, the trial, nothing more
  };
  EXPECT_FALSE(stopsAfterTheFirstStep(1.98 * drop));
  EXPECT_TRUE(stopsAfterTheFirstStep(2.02 * drop));

  // applyStopRule takes the cost change in our terms.
  ceres::TinySolver<Recording<Linear>> lm;
  applyStopRule(LmStopRule{50, 0.99 * drop, 0.0}, lm.options);
  EXPECT_FALSE(stopsAfterTheFirstStep(lm.options.function_tolerance));
  applyStopRule(LmStopRule{50, 1.01 * drop, 0.0}, lm.options);
  EXPECT_TRUE(stopsAfterTheFirstStep(lm.options.function_tolerance));
}

// A problem that counts what LmFunction asks of it.
struct Counted : Rosenbrock {
  mutable int residual_calls = 0, jacobian_calls = 0;
  bool residuals(const double* x, double* r) {
    ++residual_calls;
    return Rosenbrock::residuals(x, r);
  }
  void jacobian(const double* x, const double* r, double* J, int rows) {
    ++jacobian_calls;
    Rosenbrock::jacobian(x, r, J, rows);
  }
};

TEST(LmFunction, EvaluatesEachPointOnceAndSkipsTheJacobianThatOnlyEndsTheRun) {
  for (int n : {2, 3, 5, 20}) {
    Recording<Rosenbrock> bare;
    ceres::TinySolver<Recording<Rosenbrock>> lm_bare;
    Counted computed, skipped;
    LmFunction<Counted, 2, 2> f_computed(computed, LastJacobian::kCompute), f_skipped(skipped, LastJacobian::kSkip);
    ceres::TinySolver<LmFunction<Counted, 2, 2>> lm_computed, lm_skipped;
    lm_bare.options.max_num_iterations = lm_computed.options.max_num_iterations = n;
    lm_skipped.options.max_num_iterations = n;
    Vec2 x_bare(-1.2, 1.0), x_computed = x_bare, x_skipped = x_bare;
    lm_bare.Solve(bare, &x_bare);
    runLm(lm_computed, f_computed, x_computed);
    runLm(lm_skipped, f_skipped, x_skipped);
    // The same minimiser, bit for bit.
    EXPECT_EQ(x_computed, x_bare) << n;
    EXPECT_EQ(x_skipped, x_bare) << n;
    // Each point once: TinySolver's calls without the repeats of accepted points.
    int points = 0, jacobians = 0;
    for (const auto& c : bare.calls) points += !c.jacobian, jacobians += c.jacobian;
    EXPECT_EQ(computed.residual_calls, points + 1) << n;  // x0 too
    EXPECT_EQ(computed.jacobian_calls, jacobians) << n;
    // Skipped: the Jacobian after trial n - 1, if that trial was accepted.
    int trials = 0;
    bool last_accepted = false;
    for (size_t i = 0; i < bare.calls.size(); ++i) {
      if (bare.calls[i].jacobian) continue;
      if (++trials == n - 1) last_accepted = i + 1 < bare.calls.size() && bare.calls[i + 1].jacobian;
    }
    EXPECT_EQ(skipped.jacobian_calls, jacobians - (last_accepted ? 1 : 0)) << n;
  }
}

TEST(LmFunction, KeepsItsPointAcrossRunsUntilForgotten) {
  Counted problem;
  LmFunction<Counted, 2, 2> f(problem, LastJacobian::kCompute);
  ceres::TinySolver<LmFunction<Counted, 2, 2>> lm;
  lm.options.max_num_iterations = 1;  // x0 only
  Vec2 x(0.5, 0.5);
  runLm(lm, f, x);
  runLm(lm, f, x);  // the same x0: its residuals are reused
  EXPECT_EQ(problem.residual_calls, 1);
  f.forget();
  runLm(lm, f, x);
  EXPECT_EQ(problem.residual_calls, 2);
}

}  // namespace
}  // namespace hrik
