// A user's controller, built against an installed hrik: loads the installed
// Justin model and default solver configuration, solves both hands' targets
// (forward kinematics of a configuration within the limits) from another
// start, checks the result, and touches the runtime and message libraries
// (a latency histogram, a joint command encoded and decoded).
// Prints "consumer: solved ..." and exits 0 only if everything checks.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "hrik/loader/model_loader.h"
#include "hrik/loader/solver_config.h"
#include "hrik/model/kinematics.h"
#include "hrik/model/model.h"
#include "hrik/solve/solver.h"
#include "hrik_lcm/joint_command_t.hpp"
#include "hrik_rt/latency_histogram.h"

namespace {

int fail(const char* what) {
  std::fprintf(stderr, "consumer: %s\n", what);
  return 1;
}

// Every active joint at `fraction` of its range (variable limits included; 0 if
// unlimited), passive ones coupled.
hrik::JointVector<double> configurationAt(const hrik::Model& m, double fraction) {
  hrik::JointVector<double> q{};
  for (int j = 0; j < m.num_joints; ++j) {
    if (m.joints[j].passive) continue;
    const hrik::JointRange lim = hrik::jointLimits(m, j, q.data());
    if (std::isfinite(lim.lower) && std::isfinite(lim.upper)) q[j] = lim.lower + fraction * (lim.upper - lim.lower);
  }
  hrik::applyPassiveCouplings(m, q.data());
  return q;
}

}  // namespace

int main() {
  hrik::LoadError err;
  const std::unique_ptr<hrik::Model> model = hrik::loadModel(HRIK_MODEL_DIR "/justin.yaml", &err);
  if (!model) return fail(err.what().c_str());
  hrik::SolverConfig config;
  hrik::SolverSettings settings;
  if (!hrik::loadSolverConfig(HRIK_MODEL_DIR "/solver.yaml", &config, &err) ||
      !hrik::toSolverSettings(config, *model, &settings, &err))
    return fail(err.what().c_str());
  hrik::Solver solver(*model, settings);
  if (!solver.valid()) return fail("no solver for the installed justin model");

  const hrik::JointVector<double> goal = configurationAt(*model, 0.55);
  const hrik::JointVector<double> start = configurationAt(*model, 0.5);
  hrik::LinkFrames<double> frames;
  hrik::forwardKinematics(*model, goal.data(), frames.data());
  const hrik::Pose<double>* targets[hrik::kMaxArms] = {};
  for (int a = 0; a < model->num_arms; ++a) targets[a] = &frames[model->arms[a].tcp_link];
  const hrik::SolveResult& r = solver.solve(targets, start.data());
  if (r.status != hrik::SolveStatus::kSolved) return fail(hrik::toString(r.status));
  if (!(r.report.position_error < 1e-6)) return fail("TCP position error above 1e-6 m");

  hrik::rt::LatencyHistogram histogram;
  histogram.record(r.solve_time.count() > 0 ? r.solve_time.count() : 1);
  if (histogram.count() != 1) return fail("the latency histogram did not record");

  hrik_lcm::joint_command_t command{};
  command.num_joints = static_cast<int16_t>(model->num_joints);
  for (int j = 0; j < model->num_joints; ++j) {
    command.joint_name.push_back(model->joints[j].name.c_str());
    command.joint_position.push_back(r.q[j]);
    command.joint_velocity.push_back(0.0);
  }
  std::vector<unsigned char> bytes(static_cast<std::size_t>(command.getEncodedSize()));
  hrik_lcm::joint_command_t decoded;
  if (command.encode(bytes.data(), 0, static_cast<int>(bytes.size())) != static_cast<int>(bytes.size()) ||
      decoded.decode(bytes.data(), 0, static_cast<int>(bytes.size())) != static_cast<int>(bytes.size()) ||
      decoded.joint_position != command.joint_position)
    return fail("joint_command_t did not survive an encode and decode");

  std::printf("consumer: solved justin with hrik %s: %d joints, TCP error %.3g m, %d iterations\n", HRIK_VERSION,
              model->num_joints, r.report.position_error, r.iterations);
  return 0;
}
