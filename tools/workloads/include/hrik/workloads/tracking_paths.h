#pragma once
// Smooth joint-space paths for tracking workloads, mapped to TCP targets by
// forward kinematics. Every configuration on a path is within every limit
// (variable and passive ones too), and no active joint moves faster than
// max_speed. Three kinds:
//   tame       every joint within the middle half of its range;
//   full-range every joint across its whole range, dwelling near its limits
//              (within limit_gap), so the arms cross their stretched-elbow,
//              wrist- and shoulder-singular configurations, the torso
//              reaches its extremes and q2 its variable limit;
//   singular   full-range, except that each arm's joints 2, 4 and 6 swing
//              around 0 with small amplitudes: the path stays next to the
//              shoulder, elbow and wrist singularities and keeps crossing them.
// Deterministic: the same model, kind and seed give the same path.
#include <cstdint>
#include <string_view>
#include <vector>

#include "hrik/model/kinematics.h"

namespace hrik::workloads {

enum class PathKind : std::uint8_t { kTame, kFullRange, kSingular };
const char* toString(PathKind k);
bool pathKindFromName(std::string_view name, PathKind* out);
// A comma-separated list of kinds ("tame,full-range"), in order, into out.
// False, with what is wrong in error, for an unknown or empty kind or list.
bool pathKindsFromList(std::string_view list, std::vector<PathKind>* out, std::string* error);
inline constexpr PathKind kPathKinds[] = {PathKind::kTame, PathKind::kFullRange, PathKind::kSingular};

struct PathOptions {
  PathKind kind = PathKind::kTame;
  double duration_s = 60.0;
  double rate_hz = 100.0;     // samples per second (the IK rate)
  double max_speed = 0.5;     // rad/s, every active joint
  double limit_gap = 0.005;   // rad: how close full-range joints come to a limit
  std::uint64_t seed = 1;
};

// A joint path, evaluable at any time in [0, duration]; at() is what the
// samples are made of, so a checker can look between them.
class JointPath {
 public:
  JointPath(const Model& model, const PathOptions& options);
  const PathOptions& options() const { return options_; }
  double duration() const { return options_.duration_s; }
  int numSamples() const { return static_cast<int>(options_.duration_s * options_.rate_hz) + 1; }
  double timeOf(int sample) const { return sample / options_.rate_hz; }
  // All joints, passive ones coupled; within every limit.
  JointVector<double> at(double t) const;
  JointVector<double> sample(int k) const { return at(timeOf(k)); }

 private:
  struct Wave {  // a sum of sinusoids in [-1, 1]
    static constexpr int kTerms = 3;
    double amplitude[kTerms], frequency[kTerms], phase[kTerms];
    double centre = 0, span = 1;  // the sum is centre + span * terms, within [-1, 1]
    double value(double tau) const;
  };
  double normalised(int j, double tau) const;  // joint j's signal in [-1, 1]

  const Model& model_;
  PathOptions options_;
  double time_scale_ = 1.0;  // tau = time_scale * t keeps every joint under max_speed
  JointVector<double> gain_{};
  std::array<Wave, kMaxJoints> wave_{};
  std::array<bool, kMaxJoints> near_zero_{};  // singular kind: this joint swings around 0
  std::array<double, kMaxJoints> swing_{};    // and by how much (rad)
};

// The TCP pose of every arm at q (index as model.arms).
std::array<Pose<double>, kMaxArms> tcpPoses(const Model& model, const JointVector<double>& q);

// Every sample's TCP poses, as a path of targets is sent and planned: sample
// t's arm a at [t * num_arms + a].
std::vector<Pose<double>> pathTargets(const Model& model, const JointPath& path);

}  // namespace hrik::workloads
