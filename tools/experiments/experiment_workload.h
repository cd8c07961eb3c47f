#pragma once
// The experiment's workload: reachable TCP frames from random valid joint
// vectors q_valid, and initial guesses q_init = q_valid + U[-1, 1] * eps per
// active joint (or uniformly random valid ones for "no guess"), all from
// hrik/workloads/.
#include <array>
#include <random>
#include <string>
#include <vector>

#include "hrik/model/kinematics.h"

namespace hrik::experiment {

using Targets = std::array<Pose<double>, kMaxArms>;

struct Sample {
  JointVector<double> q_valid{};
  Targets targets{};  // every arm's TCP at q_valid, root frame
};

// count samples from one seed: q_valid from workloads::validConfiguration,
// or of a hard kind (hrik/workloads/hard_targets.h) when target_kind names one.
std::vector<Sample> drawSamples(const Model& m, int count, unsigned long long seed, const std::string& target_kind = "");

// workloads::perturbedActiveJoints of q_valid by eps_deg; eps_deg = kNoGuess:
// workloads::validConfiguration instead.
JointVector<double> initialGuess(const Model& m, const Sample& s, double eps_deg, std::mt19937_64& rng);

}  // namespace hrik::experiment
