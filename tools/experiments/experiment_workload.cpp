#include "experiment_workload.h"

#include "experiment_options.h"
#include "hrik/workloads/configurations.h"
#include "hrik/workloads/hard_targets.h"
#include "hrik/workloads/targets.h"

namespace hrik::experiment {

std::vector<Sample> drawSamples(const Model& m, int count, unsigned long long seed, const std::string& target_kind) {
  std::mt19937_64 rng(seed);
  std::vector<Sample> out(count);
  workloads::HardKind kind;
  const bool hard = workloads::hardKindFromName(target_kind, &kind);
  for (Sample& s : out) {
    s.q_valid = hard ? workloads::hardTarget(m, kind, rng).q : workloads::validConfiguration(m, rng);
    s.targets = workloads::tcpTargets(m, s.q_valid).pose;
  }
  return out;
}

JointVector<double> initialGuess(const Model& m, const Sample& s, double eps_deg, std::mt19937_64& rng) {
  if (eps_deg == kNoGuess) return workloads::validConfiguration(m, rng);
  return workloads::perturbedActiveJoints(m, s.q_valid, eps_deg * kPi / 180.0, rng);
}

}  // namespace hrik::experiment
