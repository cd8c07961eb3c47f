// The Solver facade: which solver a model gets, what the variants do, the
// statuses, inactive arms, and bit-identical results for identical inputs.
#include <gtest/gtest.h>

#include <cstring>

#include "hrik/solve/solver.h"
#include "test_support.h"

namespace hrik {
namespace {

struct Case {
  JointVector<double> q_valid{}, q_init{};
  std::array<Pose<double>, kMaxArms> target{};
};

// Targets by forward kinematics of random configurations; initial guesses
// within eps of them (per joint, uniform).
std::vector<Case> makeCases(const Model& m, int n, double eps, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Case> cases;
  while (static_cast<int>(cases.size()) < n) {
    Case c;
    c.q_valid = test::randomConfiguration(m, rng);
    const std::array<const Pose<double>*, kMaxArms> none{};
    if (!checkValidity(m, c.q_valid.data(), none.data()).valid) continue;  // variable limits
    LinkFrames<double> f;
    forwardKinematics(m, c.q_valid.data(), f.data());
    for (int a = 0; a < m.num_arms; ++a) c.target[a] = f[m.arms[a].tcp_link];
    c.q_init = test::nearbyGuess(m, c.q_valid, eps, rng);
    cases.push_back(c);
  }
  return cases;
}

std::array<const Pose<double>*, kMaxArms> pointers(const Model& m, const Case& c) {
  std::array<const Pose<double>*, kMaxArms> p{};
  for (int a = 0; a < m.num_arms; ++a) p[a] = &c.target[a];
  return p;
}

TEST(Solver, PicksTheSingleArmSolverForOneArmModels) {
  for (const char* name : {"lwr", "iiwa14"}) {
    auto m = test::loadShipped(name);
    Solver s(*m);
    EXPECT_TRUE(s.valid()) << name;
    EXPECT_TRUE(s.singleArm()) << name;
  }
  auto justin = test::loadShipped("justin");
  Solver s(*justin);
  EXPECT_TRUE(s.valid());
  EXPECT_FALSE(s.singleArm());
}

TEST(Solver, SolvesNearbyGuessesOnEveryModel) {
  for (const char* name : {"lwr", "iiwa14", "justin"}) {
    auto m = test::loadShipped(name);
    Solver s(*m);
    int solved = 0;
    const std::vector<Case> cases = makeCases(*m, 50, 0.02, 7);
    for (const Case& c : cases) {
      const auto t = pointers(*m, c);
      const SolveResult& r = s.solve(t.data(), c.q_init.data());
      if (r.status != SolveStatus::kSolved) continue;
      ++solved;
      EXPECT_TRUE(r.report.valid);
      EXPECT_LE(r.report.position_error, ValidityTolerances().position);
      EXPECT_GT(r.iterations, 0);
      EXPECT_EQ(r.restarts, 0);  // the plain variant never restarts
    }
    EXPECT_GE(solved, 45) << name;  // the whole-body docs report 94-96 % from close guesses
  }
}

TEST(Solver, TheIterativeVariantRestartsWhereThePlainOneGivesUp) {
  auto m = test::loadShipped("justin");
  SolverSettings plain_settings;
  SolverSettings iterative_settings;
  iterative_settings.variant = SolverVariant::kSubchainsIterative;
  Solver plain(*m, plain_settings), iterative(*m, iterative_settings);
  int plain_solved = 0, iterative_solved = 0, restarted = 0;
  for (const Case& c : makeCases(*m, 30, 10.0, 11)) {  // random guesses
    const auto t = pointers(*m, c);
    const SolveResult& p = plain.solve(t.data(), c.q_init.data());
    EXPECT_EQ(p.restarts, 0);
    plain_solved += p.status == SolveStatus::kSolved;
    const SolveResult& i = iterative.solve(t.data(), c.q_init.data());
    EXPECT_LE(i.restarts, kDefaultIterativeRestarts);
    restarted += i.restarts > 0;
    iterative_solved += i.status == SolveStatus::kSolved;
  }
  EXPECT_GT(restarted, 0);
  EXPECT_GT(iterative_solved, plain_solved);
}

TEST(Solver, TheNonlinearVariantIsTheBaselineOnEveryModel) {
  for (const char* name : {"justin", "iiwa14"}) {
    auto m = test::loadShipped(name);
    SolverSettings settings;
    settings.variant = SolverVariant::kNonlinear;
    Solver s(*m, settings);
    ASSERT_TRUE(s.valid()) << name;
    int solved = 0;
    for (const Case& c : makeCases(*m, 20, 0.02, 13)) {
      const auto t = pointers(*m, c);
      const SolveResult& r = s.solve(t.data(), c.q_init.data());
      EXPECT_EQ(r.restarts, 0);
      for (int j = 0; j < m->num_joints; ++j) ASSERT_TRUE(std::isfinite(r.q[j]));
      if (r.status != SolveStatus::kSolved) continue;
      ++solved;
      EXPECT_TRUE(r.report.valid);
      EXPECT_GT(r.iterations, 3);  // no closed form: LM does all the work
    }
    EXPECT_GE(solved, 17) << name;  // 98.7 % from close guesses on justin (docs/architecture.md)
  }
}

TEST(Solver, OutOfReachAndInvalidInput) {
  auto m = test::loadShipped("iiwa14");
  Solver s(*m);
  JointVector<double> q{};
  Pose<double> far;
  far.p = Eigen::Vector3d(5.0, 0.0, 0.0);
  const Pose<double>* t[kMaxArms] = {&far};
  EXPECT_EQ(s.solve(t, q.data()).status, SolveStatus::kOutOfReach);

  Pose<double> skew;
  skew.R(0, 1) = 0.5;  // not a rotation
  t[0] = &skew;
  EXPECT_EQ(s.solve(t, q.data()).status, SolveStatus::kInvalidInput);

  q[2] = std::numeric_limits<double>::quiet_NaN();
  t[0] = &far;
  EXPECT_EQ(s.solve(t, q.data()).status, SolveStatus::kInvalidInput);

  auto justin = test::loadShipped("justin");
  Solver body(*justin);
  JointVector<double> qj{};
  qj[0] = std::numeric_limits<double>::infinity();
  const Pose<double>* tj[kMaxArms] = {nullptr, nullptr};
  EXPECT_EQ(body.solve(tj, qj.data()).status, SolveStatus::kInvalidInput);
}

TEST(Solver, AnInactiveArmHoldsItsJoints) {
  auto m = test::loadShipped("justin");
  Solver s(*m);
  const int right = m->findArm("right"), left = m->findArm("left");
  for (const Case& c : makeCases(*m, 10, 0.02, 13)) {
    std::array<const Pose<double>*, kMaxArms> t{};
    t[right] = &c.target[right];
    const SolveResult& r = s.solve(t.data(), c.q_init.data());
    for (int k = 0; k < kArmJoints; ++k) EXPECT_EQ(r.q[m->arms[left].joint[k]], c.q_init[m->arms[left].joint[k]]);
  }
  auto iiwa = test::loadShipped("iiwa14");
  Solver single(*iiwa);
  const Case c = makeCases(*iiwa, 1, 0.0, 14)[0];
  const Pose<double>* none[kMaxArms] = {nullptr};
  const SolveResult& r = single.solve(none, c.q_init.data());
  EXPECT_EQ(r.status, SolveStatus::kSolved);  // a valid configuration, held
  for (int j = 0; j < iiwa->num_joints; ++j) EXPECT_EQ(r.q[j], c.q_init[j]);
}

// A budget means the same for every solver: 0 keeps what is configured, a
// positive count lowers it and never raises it, a negative restart count
// turns restarts off (the numbers of tcp_targets_t).
TEST(Solver, ABudgetOnlyLowersTheConfiguration) {
  EXPECT_EQ(SolveBudget{}.iterationsWithin(4), 4);
  EXPECT_EQ(SolveBudget{}.restartsWithin(1000), 1000);
  EXPECT_EQ((SolveBudget{2, 5}).iterationsWithin(4), 2);
  EXPECT_EQ((SolveBudget{2, 5}).restartsWithin(1000), 5);
  EXPECT_EQ((SolveBudget{40, 5000}).iterationsWithin(4), 4);
  EXPECT_EQ((SolveBudget{40, 5000}).restartsWithin(1000), 1000);
  EXPECT_EQ((SolveBudget{-3, SolveBudget::kNoRestarts}).iterationsWithin(4), 4);
  EXPECT_EQ((SolveBudget{-3, SolveBudget::kNoRestarts}).restartsWithin(1000), 0);

  // Every solver takes it: one LM iteration per run.
  auto lwr = test::loadShipped("lwr");
  auto justin = test::loadShipped("justin");
  SolverSettings nonlinear;
  nonlinear.variant = SolverVariant::kNonlinear;
  SolverSettings iterative;
  iterative.variant = SolverVariant::kSubchainsIterative;
  struct Setup {
    const Model* model;
    SolverSettings settings;
    int most_iterations;  // with one iteration per LM run
  };
  for (const Setup& setup : {Setup{lwr.get(), SolverSettings(), 2},      // warm start and polish
                             Setup{justin.get(), nonlinear, 1},
                             Setup{justin.get(), SolverSettings(), 6}}) {  // first run and 5 recovery rounds
    Solver s(*setup.model, setup.settings);
    s.setBudget(SolveBudget{1, 0});
    for (const Case& c : makeCases(*setup.model, 20, 0.3, 19)) {
      const auto t = pointers(*setup.model, c);
      EXPECT_LE(s.solve(t.data(), c.q_init.data()).iterations, setup.most_iterations);
    }
  }
  Solver s(*justin, iterative);
  s.setBudget(SolveBudget{0, SolveBudget::kNoRestarts});
  for (const Case& c : makeCases(*justin, 20, 10.0, 20)) {
    const auto t = pointers(*justin, c);
    EXPECT_EQ(s.solve(t.data(), c.q_init.data()).restarts, 0);
  }
}

// Everything but the time, bit for bit.
void expectIdentical(const SolveResult& a, const SolveResult& b) {
  EXPECT_EQ(std::memcmp(a.q.data(), b.q.data(), sizeof(a.q)), 0);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.restarts, b.restarts);
  EXPECT_EQ(a.report.valid, b.report.valid);
  EXPECT_EQ(std::memcmp(&a.report.position_error, &b.report.position_error, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.report.rotation_error, &b.report.rotation_error, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.report.limit_violation, &b.report.limit_violation, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.report.coupling_error, &b.report.coupling_error, sizeof(double)), 0);
}

TEST(Solver, IsDeterministicWhateverCameBefore) {
  for (const char* name : {"iiwa14", "justin"}) {
    auto m = test::loadShipped(name);
    SolverSettings settings;
    settings.variant = SolverVariant::kSubchainsIterative;
    Solver s(*m, settings);
    const std::vector<Case> cases = makeCases(*m, 20, 1.0, 17);  // far guesses: searches and restarts run
    std::vector<SolveResult> first;
    for (const Case& c : cases) {
      const auto t = pointers(*m, c);
      first.push_back(s.solve(t.data(), c.q_init.data(), c.q_valid.data()));
    }
    // Backwards, so every solve follows a different one than before, and on a second solver.
    Solver other(*m, settings);
    for (int i = static_cast<int>(cases.size()) - 1; i >= 0; --i) {
      const auto t = pointers(*m, cases[i]);
      SCOPED_TRACE(std::string(name) + " case " + std::to_string(i));
      expectIdentical(s.solve(t.data(), cases[i].q_init.data(), cases[i].q_valid.data()), first[i]);
      expectIdentical(other.solve(t.data(), cases[i].q_init.data(), cases[i].q_valid.data()), first[i]);
    }
  }
}

}  // namespace
}  // namespace hrik
