#pragma once
// Start of the input path (LCM thread): decodes a raw packet from our
// channels and checks it before anything reaches the IK task. Each failure
// has its own status (and counter): another type's fingerprint is foreign, a
// packet that fails to decode is malformed, NaN/inf is an invalid number, a
// quaternion far from unit length is invalid, an arm not in the model is
// unknown, an old utime is stale, a non-increasing seq is out of order.
// Joint states have their own verdicts (admitJointState).
#include <cstdint>

#include "hrik_rt/counters.h"
#include "hrik_rt/messages.h"
#include "hrik_rt/path_frames.h"

namespace hrik::rt {

struct TargetChecks {
  double quaternion_tolerance = 1e-3;     // | |q| - 1 | beyond this is invalid (below: normalised)
  std::int64_t max_age_us = 100000;       // older targets (sender's utime) are stale
  // A lower seq this much newer than the last accepted target (its utime), or
  // arriving this long after it (the daemon's monotonic clock): a restarted sender.
  std::int64_t stream_restart_us = 1000000;
};

// The staleness rule of every stamped input: its utime (the sender's
// CLOCK_REALTIME) more than max_age_us before or after now. Compared without
// subtracting the sender's value: no overflow on hostile stamps.
inline bool isStale(std::int64_t utime_us, std::int64_t now_realtime_us, std::int64_t max_age_us) {
  return utime_us < now_realtime_us - max_age_us || utime_us > now_realtime_us + max_age_us;
}

// A seq jump larger than this is not counted as lost targets (a new stream).
constexpr std::int64_t kMaxSeqGap = 1000000;

// The counter that goes with a rejection status.
Counter counterFor(TargetStatus s);

// Whether a stamped, numbered input continues a sender's order: its seq above
// the last accepted one's, unless the sender restarted. One rule for the
// targets and the paths.
class SeqOrder {
 public:
  // A lower seq this much newer than the last accepted input (its utime), or
  // arriving this long after it (the daemon's monotonic clock): a restarted sender.
  explicit SeqOrder(std::int64_t restart_us) : restart_us_(restart_us) {}
  // In order, or the sender restarted (*restarted, when given).
  bool admits(std::int64_t seq, std::int64_t utime_us, std::int64_t arrival_ns, bool* restarted = nullptr) const;
  void accept(std::int64_t seq, std::int64_t utime_us, std::int64_t arrival_ns);
  bool any() const { return any_; }
  std::int64_t lastSeq() const { return last_seq_; }

 private:
  std::int64_t restart_us_;
  bool any_ = false;
  std::int64_t last_seq_ = 0, last_utime_us_ = 0, last_arrival_ns_ = 0;
};

// One arm's pose from the wire: finite numbers (else kInvalidNumber), a
// quaternion (w, x, y, z) within the tolerance of unit length (else
// kInvalidQuaternion), normalised.
bool poseFromWire(const double* position, const double* orientation, double quaternion_tolerance, Pose<double>* out,
                  TargetStatus* reason);

class TargetGate {
 public:
  TargetGate(const Model& model, const TargetChecks& checks)
      : model_(model), checks_(checks), order_(checks.stream_restart_us) {}

  // True when the packet is a target to solve (filled into *out); otherwise
  // *reason says why not.
  bool admit(const void* data, int size, std::int64_t now_realtime_us, std::int64_t arrival_ns, TargetFrame* out,
             TargetStatus* reason);
  // Seq numbers skipped before the last admitted target (0: none, or a new stream).
  std::int64_t lastSeqGap() const { return last_seq_gap_; }
  const TargetChecks& checks() const { return checks_; }

 private:
  const Model& model_;
  TargetChecks checks_;
  SeqOrder order_;
  std::int64_t last_seq_gap_ = 0;
};

// The paths' gate (tcp_path_t): as the targets' (decoded, every pose checked,
// stale, out of order), and a path the daemon cannot play is
// kUnplayablePath: no target, more than `capacity`, a period other than
// period_us, or not every arm of the model listed (an arm unknown or listed
// twice is kUnknownArm). Its decoding buffers are made here, once.
class PathGate {
 public:
  PathGate(const Model& model, const TargetChecks& checks, int capacity, std::int64_t period_us);

  // True when the packet is a path to plan (filled into *out, whose capacity
  // must be at least this gate's); otherwise *reason says why not (and *out's
  // poses may have been written).
  bool admit(const void* data, int size, std::int64_t now_realtime_us, std::int64_t arrival_ns, PathFrame* out,
             TargetStatus* reason);
  int capacity() const { return capacity_; }

 private:
  const Model& model_;
  TargetChecks checks_;
  int capacity_;
  std::int64_t period_us_;
  SeqOrder order_;
  std::vector<double> position_, orientation_;  // capacity x TcpPathWire::kArmCapacity poses
};

enum class JointStateVerdict : std::int8_t {
  kAccepted,
  kRejected,     // malformed, foreign, unknown or repeated joint names, an active joint missing, non-finite
  kOutOfLimits,  // a joint (passive ones through their coupling) beyond its limits by more than the tolerance
  kStale,        // otherwise usable, but stamped too far from now (isStale): a delayed or replayed measurement
};

// Measured joints within this of their limits (variable limits and passive
// joints included) are encoder noise and overshoot: accepted, clamped into
// the limits. Further out is a broken sensor or a wrong robot: rejected.
constexpr double kJointStateLimitTolerance = 0.02;  // rad

// Measured joints: every active joint must be named, all values finite
// (velocities too, though not used yet), within the limits to the
// tolerance, and the state stamped within max_age_us of now (the targets'
// staleness limit, TargetChecks). Passive joints are recomputed from their
// coupling. *out is written only when accepted.
JointStateVerdict admitJointState(const Model& model, const void* data, int size, std::int64_t now_realtime_us,
                                  std::int64_t max_age_us, std::int64_t arrival_ns, JointStateFrame* out,
                                  double limit_tolerance = kJointStateLimitTolerance);

}  // namespace hrik::rt
