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
    case TargetStatus::kMalformed:
    case TargetStatus::kNoTarget: break;
  }
  return Counter::kMalformed;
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
    if (!allFinite(m.position[i].data(), 3) || !allFinite(m.orientation[i].data(), 4))
      return reject(TargetStatus::kInvalidNumber);
    const std::array<double, 4>& o = m.orientation[i];
    Eigen::Quaterniond q(o[0], o[1], o[2], o[3]);
    const double n = q.norm();
    if (!(std::abs(n - 1.0) <= checks_.quaternion_tolerance)) return reject(TargetStatus::kInvalidQuaternion);
    q.coeffs() /= n;
    f.active[a] = true;
    f.pose[a].R = q.toRotationMatrix();
    f.pose[a].p = Eigen::Vector3d(m.position[i][0], m.position[i][1], m.position[i][2]);
  }
  if (isStale(m.utime, now_realtime_us, checks_.max_age_us)) return reject(TargetStatus::kStale);
  // A new stream (a restarted sender): a stamp well after the last accepted
  // one's, or a long enough quiet spell on the daemon's monotonic clock. The
  // second holds when CLOCK_REALTIME stepped back: a sender restarted after
  // that stamps lower than the last target and would otherwise be out of
  // order until its seq passed the old one.
  const bool restarted = m.utime > last_utime_us_ + checks_.stream_restart_us ||  // both near now: no overflow
                         arrival_ns - last_arrival_ns_ > checks_.stream_restart_us * 1000;
  if (any_ && m.seq <= last_seq_ && !restarted) return reject(TargetStatus::kOutOfOrder);

  // Seq numbers skipped since the last accepted target of the stream: lost
  // on the way or rejected here. A jump too large to be loss is a new stream.
  last_seq_gap_ = 0;
  if (any_ && !restarted && m.seq > last_seq_ + 1) {
    const std::uint64_t skipped = static_cast<std::uint64_t>(m.seq) - static_cast<std::uint64_t>(last_seq_) - 1;
    if (skipped <= static_cast<std::uint64_t>(kMaxSeqGap)) last_seq_gap_ = static_cast<std::int64_t>(skipped);
  }
  any_ = true;
  last_seq_ = m.seq;
  last_utime_us_ = m.utime;
  last_arrival_ns_ = arrival_ns;
  f.seq = m.seq;
  f.utime_us = m.utime;
  f.arrival_ns = arrival_ns;
  f.max_iterations = m.max_iterations;
  f.restarts = m.restarts;
  *out = f;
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
