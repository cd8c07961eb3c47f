#pragma once
// Shared helpers of the test suite: shipped models, the workloads, a user coupling.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include "hrik/loader/model_loader.h"
#include "hrik/model/kinematics.h"
#include "hrik/solve/budget.h"
#include "hrik/workloads/configurations.h"
#include "hrik/workloads/paths.h"
#include "hrik/workloads/targets.h"

namespace hrik::test {

inline std::string modelPath(const std::string& name) { return std::string(HRIK_MODEL_DIR) + "/" + name + ".yaml"; }

inline std::unique_ptr<Model> loadShipped(const std::string& name) {
  LoadError err;
  auto m = loadModel(modelPath(name), &err);
  EXPECT_TRUE(m) << err.what();
  return m;
}

// The workloads (hrik/workloads/), under the names the tests use.
using workloads::nearbyGuess;
using workloads::randomConfiguration;
using workloads::smoothPath;
using workloads::SmoothPath;
using workloads::tcpTargets;
using workloads::validConfiguration;
using Targets = workloads::TargetSet;

// The joints of one arm out of a full joint vector.
inline std::array<double, kArmJoints> armJoints(const Arm& arm, const JointVector<double>& q) {
  std::array<double, kArmJoints> a;
  for (int k = 0; k < kArmJoints; ++k) a[k] = q[arm.joint[k]];
  return a;
}

// Tracks `steps` steps of a smooth path as the IK task does: the robot
// starts at the path's start, every solve starts from the last command and
// knows the targets that command answered. solve(targets, command, previous)
// returns the next command; check(step, result) sees every result.
template <class Solve, class Check>
void trackPath(const Model& m, const SmoothPath& path, int steps, Solve&& solve, Check&& check) {
  JointVector<double> command = path.at(0);
  Targets previous = tcpTargets(m, command);
  for (int step = 1; step <= steps; ++step) {
    const Targets t = tcpTargets(m, path.at(step));
    const auto& r = solve(t, command, previous);
    check(step, r);
    command = r.q;
    previous = t;
  }
}

// A user coupling function for Justin's passive torso_4 in place of the
// linear one: torso_4 = 0.3 sin q1 - q2 - q3 - 0.2 q2 q3, with its gradient.
struct WavyTorsoCoupling {
  std::array<int, 3> source;  // torso_1, torso_2, torso_3
  explicit WavyTorsoCoupling(const Model& m)
      : source{m.findJoint("torso_1"), m.findJoint("torso_2"), m.findJoint("torso_3")} {}
  static double evaluate(const double* q, int n, double* grad, const void* data) {
    const int* idx = static_cast<const int*>(data);
    for (int i = 0; i < n; ++i) grad[i] = 0.0;
    grad[idx[0]] = 0.3 * std::cos(q[idx[0]]);
    grad[idx[1]] = -1.0 - 0.2 * q[idx[2]];
    grad[idx[2]] = -1.0 - 0.2 * q[idx[1]];
    return 0.3 * std::sin(q[idx[0]]) - q[idx[1]] - q[idx[2]] - 0.2 * q[idx[1]] * q[idx[2]];
  }
  // Replaces m's first coupling; this object must outlive m's use.
  void install(Model& m) const {
    m.passive[0].function = &WavyTorsoCoupling::evaluate;
    m.passive[0].user_data = source.data();
  }
};

inline double positionError(const Pose<double>& a, const Pose<double>& b) { return (a.p - b.p).norm(); }
inline double rotationError(const Pose<double>& a, const Pose<double>& b) { return rotationDistance(a.R, b.R); }

// A deadline that counts its checks and passes from check number pass_after
// + 1 on (never with a negative pass_after).
class CountedDeadline final : public Deadline {
 public:
  explicit CountedDeadline(int pass_after = -1) : pass_after_(pass_after) {}
  bool passed() const override {
    const bool past = pass_after_ >= 0 && checks_ >= pass_after_;
    ++checks_;
    checks_after_passing_ += past && passed_once_;
    passed_once_ = passed_once_ || past;
    return past;
  }
  int checks() const { return checks_; }
  int checksAfterPassing() const { return checks_after_passing_; }  // after the first that said passed

 private:
  int pass_after_;
  mutable int checks_ = 0, checks_after_passing_ = 0;
  mutable bool passed_once_ = false;
};

}  // namespace hrik::test
