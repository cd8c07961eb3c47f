#pragma once
// Shared helpers of the test suite: shipped models and random configurations.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include "hrik/model/kinematics.h"
#include "hrik/loader/model_loader.h"

namespace hrik::test {

inline std::string modelPath(const std::string& name) { return std::string(HRIK_MODEL_DIR) + "/" + name + ".yaml"; }

inline std::unique_ptr<Model> loadShipped(const std::string& name) {
  LoadError err;
  auto m = loadModel(modelPath(name), &err);
  EXPECT_TRUE(m) << err.what();
  return m;
}

// Uniform within the static limits (continuous joints: [-pi, pi]), passive
// joints from their couplings.
inline JointVector<double> randomConfiguration(const Model& m, std::mt19937_64& rng) {
  JointVector<double> q{};
  for (int j = 0; j < m.num_joints; ++j) {
    const double lo = std::isfinite(m.joints[j].lower) ? m.joints[j].lower : -kPi;
    const double hi = std::isfinite(m.joints[j].upper) ? m.joints[j].upper : kPi;
    q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  applyPassiveCouplings(m, q.data());
  return q;
}

// The joints of one arm out of a full joint vector.
inline std::array<double, kArmJoints> armJoints(const Arm& arm, const JointVector<double>& q) {
  std::array<double, kArmJoints> a;
  for (int k = 0; k < kArmJoints; ++k) a[k] = q[arm.joint[k]];
  return a;
}

// A random configuration within every limit (passive and variable ones too),
// by rejection sampling (about a third of draws qualify on Justin).
inline JointVector<double> validConfiguration(const Model& m, std::mt19937_64& rng) {
  for (;;) {
    const JointVector<double> q = randomConfiguration(m, rng);
    if (limitViolation(m, q.data()) <= 0.0) return q;
  }
}

// A smooth joint-space path around a valid configuration: every joint a
// sinusoid of up to 0.15 rad, 0.01 rad of phase per step (passive joints
// recoupled), for tracking tests.
struct SmoothPath {
  const Model* model;
  JointVector<double> centre{}, amplitude{}, phase{};
  JointVector<double> at(int step) const {
    JointVector<double> q = centre;
    for (int j = 0; j < model->num_joints; ++j) q[j] += amplitude[j] * std::sin(0.01 * step + phase[j]);
    applyPassiveCouplings(*model, q.data());
    return q;
  }
};
inline SmoothPath smoothPath(const Model& m, std::mt19937_64& rng) {
  SmoothPath p{&m};
  p.centre = validConfiguration(m, rng);
  for (int j = 0; j < m.num_joints; ++j) {
    p.amplitude[j] = std::uniform_real_distribution<double>(0.0, 0.15)(rng);
    p.phase[j] = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
  }
  return p;
}

// Every arm's TCP at q, with the pointer array the solvers take.
struct Targets {
  std::array<Pose<double>, kMaxArms> pose;
  std::array<const Pose<double>*, kMaxArms> ptr{};
};
inline Targets tcpTargets(const Model& m, const JointVector<double>& q) {
  Targets t;
  LinkFrames<double> f;
  forwardKinematics(m, q.data(), f.data());
  for (int a = 0; a < m.num_arms; ++a) {
    t.pose[a] = f[m.arms[a].tcp_link];
    t.ptr[a] = &t.pose[a];
  }
  return t;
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

}  // namespace hrik::test
