#pragma once
// Torso poses spread over the torso's limits (a shifted Halton sequence: no
// clusters, no gaps, fixed memory, the same for every solve): where the
// whole body's restarts and its acquisition look for other torsos.
#include <algorithm>
#include <cstdint>

#include "hrik/model/kinematics.h"
#include "hrik/solve/whole_body_state.h"

namespace hrik::whole_body {

// SplitMix64: a tiny, fixed-memory generator.
struct SplitMix64 {
  std::uint64_t state;
  double uniform(double lo, double hi) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
  }
};

// The Halton sequence's k-th point, each coordinate shifted by a fixed
// offset from the seed (Cranley-Patterson rotation), so another seed gives
// another sequence of the same quality.
class TorsoSequence {
 public:
  explicit TorsoSequence(std::uint64_t seed) {
    SplitMix64 rng{seed};
    for (double& s : shift_) s = rng.uniform(0.0, 1.0);
  }
  double coordinate(std::uint64_t k, int dim) const {
    const double u = radicalInverse(k, kPrimes[dim]) + shift_[dim];
    return u < 1.0 ? u : u - 1.0;
  }

 private:
  static constexpr int kPrimes[kMaxBodyParameters] = {2, 3, 5, 7, 11, 13, 17, 19};
  static double radicalInverse(std::uint64_t k, int base) {
    double f = 1.0 / base, r = 0.0;
    for (; k > 0; k /= base, f /= base) r += f * static_cast<double>(k % base);
    return r;
  }
  double shift_[kMaxBodyParameters];
};

// The held configuration with torso variable i at coordinate i of point k
// within its limits at what is set so far (at most [-pi, pi]).
inline void sequenceTorsoPose(const Structure& s, const JointVector<double>& held, const TorsoSequence& seq,
                              std::uint64_t k, JointVector<double>& torso) {
  torso = held;
  for (int i = 0; i < s.num_torso; ++i) {
    const int j = s.torso_joint[i];
    const JointRange lim = jointLimits(*s.model, j, torso.data());
    const double lo = std::max(lim.lower, -kPi), hi = std::min(lim.upper, kPi);
    torso[j] = lo + (hi - lo) * seq.coordinate(k, i);
  }
}

}  // namespace hrik::whole_body
