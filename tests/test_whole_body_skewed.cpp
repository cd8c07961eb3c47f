// Whole body with skewed shoulders (axis 2 of both Justin arms tilted 20 deg
// towards axis 1, still meeting axes 1 and 3): the arm angle then has gaps
// where no shoulder solution exists. The LM variable maps into the feasible
// arc of the arm base pose at hand (arm_angle_arcs.cpp), so every
// evaluation in reach gives exact TCPs; the raw arm angle would not.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hrik/solve/whole_body_problem.h"
#include "hrik/solve/whole_body_solver.h"
#include "hrik/loader/model_loader.h"
#include "test_support.h"

namespace hrik {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<Model> skewedJustin() {
  std::ifstream in(std::string(HRIK_MODEL_DIR) + "/justin.urdf");
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  for (const char* joint : {"right_arm_joint_2", "left_arm_joint_2"}) {
    const size_t at = urdf.find(std::string("<joint name=\"") + joint + "\"");
    const size_t axis = urdf.find("<axis xyz=\"0 1 0\"/>", at);
    EXPECT_NE(at, std::string::npos);
    EXPECT_LT(axis, urdf.find("</joint>", at));
    urdf.replace(axis, std::string("<axis xyz=\"0 1 0\"/>").size(),
                 "<axis xyz=\"0 0.9396926207859084 0.3420201433256687\"/>");
  }
  const fs::path dir = fs::temp_directory_path() / ("hrik_skewed_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "justin.urdf") << urdf;
  fs::copy_file(std::string(HRIK_MODEL_DIR) + "/justin.yaml", dir / "justin.yaml", fs::copy_options::overwrite_existing);
  LoadError error;
  auto m = loadModel((dir / "justin.yaml").string(), &error);
  EXPECT_TRUE(m) << error.what();
  fs::remove_all(dir);
  return m;
}

TEST(WholeBodySkewed, EveryEvaluationInReachIsExact) {
  const auto m = skewedJustin();
  ASSERT_TRUE(m);
  ASSERT_GT(std::abs(m->arms[0].geometry.axis[0].dot(m->arms[0].geometry.axis[1])), 0.3);
  WholeBodyProblem::Setup setup, raw_setup;
  raw_setup.map_arm_angles = false;  // the raw arm angle, for comparison
  const Criteria c;
  WholeBodyProblem mapped, raw;
  ASSERT_TRUE(mapped.configure(*m, setup, c));
  ASSERT_TRUE(raw.configure(*m, raw_setup, c));
  ASSERT_TRUE(mapped.structure().mapped[0] && mapped.structure().mapped[1]);
  ASSERT_FALSE(raw.structure().mapped[0] || raw.structure().mapped[1]);
  std::mt19937_64 rng(91);
  int in_reach = 0, raw_missed = 0;
  for (int n = 0; n < 200; ++n) {
    const JointVector<double> q = test::validConfiguration(*m, rng);
    const test::Targets t = test::tcpTargets(*m, q);
    std::array<double, kMaxBodyParameters> x0;
    mapped.prepare(t.ptr.data(), q.data(), nullptr, nullptr, x0.data());
    raw.prepare(t.ptr.data(), q.data(), nullptr, nullptr, x0.data());
    for (int k = 0; k < 20; ++k) {
      // LM's trial points: torso near q, any arm-angle variable.
      const whole_body::Structure& s = mapped.structure();
      std::array<double, kMaxBodyParameters> x{};
      for (int i = 0; i < s.num_torso; ++i)
        x[i] = q[s.torso_joint[i]] + std::uniform_real_distribution<double>(-0.1, 0.1)(rng);
      for (int a = 0; a < m->num_arms; ++a) x[s.armAngleIndex(a)] = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
      std::array<double, kMaxBodyResiduals> r{};
      const bool reached = mapped.residuals(x.data(), r.data());
      bool wrists_in_reach = true;
      for (int a = 0; a < m->num_arms; ++a)
        wrists_in_reach = wrists_in_reach && mapped.lastPoint().arm[a].reach_excess <= 0.0;
      if (!wrists_in_reach) continue;
      ++in_reach;
      ASSERT_TRUE(reached) << n << " " << k;
      const ValidityReport report = checkValidity(*m, mapped.lastPoint().q.data(), t.ptr.data(), ValidityTolerances());
      ASSERT_LT(report.position_error, 1e-9);
      ASSERT_LT(report.rotation_error, 1e-9);
      raw_missed += !raw.residuals(x.data(), r.data());
    }
  }
  std::printf("%d evaluations in reach, %d of them missed with the raw arm angle\n", in_reach, raw_missed);
  EXPECT_GT(in_reach, 1000);
  EXPECT_GT(raw_missed, 100);  // the gaps are real: the raw arm angle falls into them
}

TEST(WholeBodySkewed, TracksSmoothPathsExactly) {
  const auto m = skewedJustin();
  ASSERT_TRUE(m);
  WholeBodySolver solver(*m);
  ASSERT_TRUE(solver.valid());
  std::mt19937_64 rng(92);
  int solves = 0, valid = 0;
  for (int path = 0; path < 6; ++path) {
    test::trackPath(
        *m, test::smoothPath(*m, rng), 300,
        [&](const test::Targets& t, const JointVector<double>& command,
            const test::Targets& previous) -> const SolveResult& {
          return solver.solve(t.ptr.data(), command.data(), command.data(), previous.ptr.data());
        },
        [&](int step, const SolveResult& r) {
          ASSERT_LT(r.report.position_error, 1e-9) << "path " << path << " step " << step;
          ASSERT_LT(r.report.rotation_error, 1e-9) << "path " << path << " step " << step;
          valid += isValid(r.status);  // a reconfiguration reaches the TCPs too (its steps: test_tracking.cpp)
          ++solves;
        });
  }
  std::printf("skewed shoulders: %d of %d tracking solves valid\n", valid, solves);
  EXPECT_GE(valid, solves * 99 / 100);  // the raw arm angle: 97 %
}

}  // namespace
}  // namespace hrik
