#include "hrik_rt/message_checks.h"

#include <algorithm>
#include <cmath>

#include "hrik_rt/wire_messages.h"

namespace hrik::rt {

namespace {

bool allFinite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

}  // namespace

Counter counterFor(TargetStatus s) {
  switch (s) {
    case TargetStatus::kInvalidNumber: return Counter::kInvalidNumber;
    case TargetStatus::kInvalidQuaternion: return Counter::kInvalidQuaternion;
    case TargetStatus::kUnknownArm: return Counter::kUnknownArm;
    case TargetStatus::kStale: return Counter::kStale;
    case TargetStatus::kOutOfOrder: return Counter::kOutOfOrder;
    case TargetStatus::kForeign: return Counter::kForeign;
    case TargetStatus::kUnreachable: return Counter::kUnreachable;
    case TargetStatus::kSolved: return Counter::kSolved;
    case TargetStatus::kReconfiguration: return Counter::kReconfigurations;
    case TargetStatus::kUnplayablePath: return Counter::kPathsUnplayable;
    case TargetStatus::kMalformed:
    case TargetStatus::kNoTarget: break;
  }
  return Counter::kMalformed;
}

bool SeqOrder::admits(std::int64_t seq, std::int64_t utime_us, std::int64_t arrival_ns, bool* restarted) const {
  // A new stream (a restarted sender): a stamp well after the last accepted
  // one's, or a long enough quiet spell on the daemon's monotonic clock. The
  // second holds when CLOCK_REALTIME stepped back: a sender restarted after
  // that stamps lower than the last input and would otherwise be out of
  // order until its seq passed the old one. (Stamps are checked for
  // staleness first: both near now, no overflow.)
  const bool restart = utime_us > last_utime_us_ + restart_us_ || arrival_ns - last_arrival_ns_ > restart_us_ * 1000;
  if (restarted) *restarted = restart;
  return !any_ || seq > last_seq_ || restart;
}

void SeqOrder::accept(std::int64_t seq, std::int64_t utime_us, std::int64_t arrival_ns) {
  any_ = true;
  last_seq_ = seq;
  last_utime_us_ = utime_us;
  last_arrival_ns_ = arrival_ns;
}

bool poseFromWire(const double* position, const double* orientation, double quaternion_tolerance, Pose<double>* out,
                  TargetStatus* reason) {
  if (!allFinite(position, 3) || !allFinite(orientation, 4)) return *reason = TargetStatus::kInvalidNumber, false;
  Eigen::Quaterniond q(orientation[0], orientation[1], orientation[2], orientation[3]);
  const double n = q.norm();
  if (!(std::abs(n - 1.0) <= quaternion_tolerance)) return *reason = TargetStatus::kInvalidQuaternion, false;
  q.coeffs() /= n;
  out->R = q.toRotationMatrix();
  out->p = Eigen::Vector3d(position[0], position[1], position[2]);
  return true;
}

bool TargetGate::admit(const void* data, int size, std::int64_t now_realtime_us, std::int64_t arrival_ns,
                       TargetFrame* out, TargetStatus* reason) {
  auto reject = [&](TargetStatus s) {
    *reason = s;
    return false;
  };
  TcpTargetsWire m;
  switch (decodeTcpTargets(data, size, &m)) {
    case WireResult::kOk: break;
    case WireResult::kForeign: return reject(size < 8 ? TargetStatus::kMalformed : TargetStatus::kForeign);
    case WireResult::kMalformed: return reject(TargetStatus::kMalformed);
  }
  if (m.num_arms > model_.num_arms) return reject(TargetStatus::kUnknownArm);

  TargetFrame f;
  std::array<bool, kMaxArms> listed{};
  for (int i = 0; i < m.num_arms; ++i) {
    const int a = model_.findArm(m.arm_name[i]);
    if (a < 0 || listed[a]) return reject(TargetStatus::kUnknownArm);
    listed[a] = true;
    if (!m.active[i]) continue;
    if (!poseFromWire(m.position[i].data(), m.orientation[i].data(), checks_.quaternion_tolerance, &f.pose[a], reason))
      return false;
    f.active[a] = true;
  }
  if (isStale(m.utime, now_realtime_us, checks_.max_age_us)) return reject(TargetStatus::kStale);
  bool restarted = false;
  if (!order_.admits(m.seq, m.utime, arrival_ns, &restarted)) return reject(TargetStatus::kOutOfOrder);

  // Seq numbers skipped since the last accepted target of the stream: lost
  // on the way or rejected here. A jump too large to be loss is a new stream.
  last_seq_gap_ = 0;
  const std::int64_t last_seq = order_.lastSeq();
  if (order_.any() && !restarted && m.seq > last_seq + 1) {
    const std::uint64_t skipped = static_cast<std::uint64_t>(m.seq) - static_cast<std::uint64_t>(last_seq) - 1;
    if (skipped <= static_cast<std::uint64_t>(kMaxSeqGap)) last_seq_gap_ = static_cast<std::int64_t>(skipped);
  }
  order_.accept(m.seq, m.utime, arrival_ns);
  f.seq = m.seq;
  f.utime_us = m.utime;
  f.arrival_ns = arrival_ns;
  f.max_iterations = m.max_iterations;
  f.restarts = m.restarts;
  *out = f;
  return true;
}

PathGate::PathGate(const Model& model, const TargetChecks& checks, int capacity, std::int64_t period_us)
    : model_(model),
      checks_(checks),
      capacity_(std::clamp(capacity, 0, kMaxPathTargets)),
      period_us_(period_us),
      order_(checks.stream_restart_us),
      position_(static_cast<std::size_t>(capacity_) * TcpPathWire::kArmCapacity * 3),
      orientation_(static_cast<std::size_t>(capacity_) * TcpPathWire::kArmCapacity * 4) {}

bool PathGate::admit(const void* data, int size, std::int64_t now_realtime_us, std::int64_t arrival_ns, PathFrame* out,
                     TargetStatus* reason) {
  auto reject = [&](TargetStatus s) {
    *reason = s;
    return false;
  };
  TcpPathWire m;
  m.target_capacity = capacity_;
  m.position = position_.data();
  m.orientation = orientation_.data();
  switch (decodeTcpPath(data, size, &m)) {
    case WireResult::kOk: break;
    case WireResult::kForeign: return reject(size < 8 ? TargetStatus::kMalformed : TargetStatus::kForeign);
    case WireResult::kMalformed: return reject(TargetStatus::kMalformed);
  }
  if (m.num_arms > model_.num_arms) return reject(TargetStatus::kUnknownArm);
  // Where each listed arm goes in the model's order.
  std::array<int, kMaxArms> arm_of{};
  std::array<bool, kMaxArms> listed{};
  for (int i = 0; i < m.num_arms; ++i) {
    const int a = model_.findArm(m.arm_name[i]);
    if (a < 0 || listed[a]) return reject(TargetStatus::kUnknownArm);
    listed[a] = true;
    arm_of[i] = a;
  }
  if (m.num_arms != model_.num_arms || m.num_targets < 1 || m.num_targets > capacity_ ||
      m.num_targets > out->capacity(model_) || m.period_us != period_us_)
    return reject(TargetStatus::kUnplayablePath);
  const int na = model_.num_arms;
  for (int t = 0; t < m.num_targets; ++t)
    for (int i = 0; i < na; ++i) {
      const std::size_t k = static_cast<std::size_t>(t) * TcpPathWire::kArmCapacity + i;
      if (!poseFromWire(&position_[k * 3], &orientation_[k * 4], checks_.quaternion_tolerance,
                        &out->pose[static_cast<std::size_t>(t) * na + arm_of[i]], reason))
        return false;
    }
  if (isStale(m.utime, now_realtime_us, checks_.max_age_us)) return reject(TargetStatus::kStale);
  // Paths come seconds apart, so nearly every one looks like a restarted
  // sender's; the same seq again is a path sent twice all the same.
  if (!order_.admits(m.seq, m.utime, arrival_ns) || (order_.any() && m.seq == order_.lastSeq()))
    return reject(TargetStatus::kOutOfOrder);
  order_.accept(m.seq, m.utime, arrival_ns);
  out->seq = m.seq;
  out->utime_us = m.utime;
  out->arrival_ns = arrival_ns;
  out->n = m.num_targets;
  return true;
}

JointStateVerdict admitJointState(const Model& model, const void* data, int size, std::int64_t now_realtime_us,
                                  std::int64_t max_age_us, std::int64_t arrival_ns, JointStateFrame* out,
                                  double limit_tolerance) {
  JointStateWire m;
  if (decodeJointState(data, size, &m) != WireResult::kOk || m.num_joints > model.num_joints)
    return JointStateVerdict::kRejected;
  JointStateFrame f;
  std::array<bool, kMaxJoints> seen{};
  for (int i = 0; i < m.num_joints; ++i) {
    const int j = model.findJoint(m.joint_name[i]);
    // Velocities are not used yet; a frame with a non-finite one is broken all the same.
    if (j < 0 || seen[j] || !std::isfinite(m.position[i]) || !std::isfinite(m.velocity[i]))
      return JointStateVerdict::kRejected;
    seen[j] = true;
    f.q[j] = m.position[i];
  }
  for (int j = 0; j < model.num_joints; ++j)
    if (!model.joints[j].passive && !seen[j]) return JointStateVerdict::kRejected;
  applyPassiveCouplings(model, f.q.data());
  if (!(limitViolation(model, f.q.data()) <= limit_tolerance)) return JointStateVerdict::kOutOfLimits;
  if (isStale(m.utime, now_realtime_us, max_age_us)) return JointStateVerdict::kStale;
  // Within the tolerance: into the limits (twice: variable limits follow
  // the joints they depend on), the solve starts from a valid point.
  for (int pass = 0; pass < 2; ++pass) {
    for (int j = 0; j < model.num_joints; ++j) {
      if (model.joints[j].passive) continue;
      const JointRange r = jointLimits(model, j, f.q.data());
      f.q[j] = std::min(std::max(f.q[j], r.lower), r.upper);
    }
    applyPassiveCouplings(model, f.q.data());
  }
  f.arrival_ns = arrival_ns;
  *out = f;
  return JointStateVerdict::kAccepted;
}

}  // namespace hrik::rt
