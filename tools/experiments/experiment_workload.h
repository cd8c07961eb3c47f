#pragma once
// The source's workload: reachable TCP frames from random valid joint
// vectors q_valid, and initial guesses q_init = q_valid + U[-1, 1] * eps per
// joint (or uniformly random ones for "no guess").
#include <array>
#include <random>
#include <vector>

#include "hrik/model/kinematics.h"

namespace hrik::experiment {

using Targets = std::array<Pose<double>, kMaxArms>;

struct Sample {
  JointVector<double> q_valid{};
  Targets targets{};  // every arm's TCP at q_valid, root frame
};

// Targets of every arm at q.
Targets tcpTargets(const Model& m, const JointVector<double>& q);

// count samples from one seed. q_valid is uniform within the static limits
// (at most [-pi, pi]) and redrawn until checkValidity with its own TCPs
// passes: passive joint coupled and within its limits, q2 within its
// q1-dependent limits.
std::vector<Sample> drawSamples(const Model& m, int count, unsigned long long seed);

// A uniformly random configuration within the limits (variable ones
// included), passive joints coupled.
JointVector<double> randomValidConfiguration(const Model& m, std::mt19937_64& rng);

// q_valid + U[-1, 1] * eps on every active joint, passive joints recoupled;
// not clamped to the limits (the source's definition). eps_deg = kNoGuess:
// randomValidConfiguration instead.
JointVector<double> initialGuess(const Model& m, const Sample& s, double eps_deg, std::mt19937_64& rng);

}  // namespace hrik::experiment
