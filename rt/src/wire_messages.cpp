#include "hrik_rt/wire_messages.h"

#include "hrik_lcm/joint_state_t.hpp"
#include "hrik_lcm/tcp_path_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/wire_reader.h"

namespace hrik::rt {

namespace {

// The fingerprint LCM puts in front of every encoded message. The generated
// types give it (computed once, from the type's definition).
template <class Message>
bool readFingerprint(WireReader& r) {
  const std::uint64_t h = r.u64();
  return r.ok() && h == static_cast<std::uint64_t>(Message::getHash());
}

// Reads `count` elements with `read(i)`, storing only those below `capacity`
// (`read` gets the index and whether to store).
template <class Read>
void readArray(WireReader& r, int count, int capacity, Read read) {
  for (int i = 0; i < count && r.ok(); ++i) read(i, i < capacity);
}

}  // namespace

WireResult decodeTcpTargets(const void* data, int size, TcpTargetsWire* out) {
  WireReader r(data, size);
  if (!readFingerprint<hrik_lcm::tcp_targets_t>(r)) return WireResult::kForeign;
  TcpTargetsWire m;
  m.utime = r.i64();
  m.seq = r.i64();
  m.num_arms = r.i8();
  if (m.num_arms < 0) return WireResult::kMalformed;
  const int n = m.num_arms, cap = TcpTargetsWire::kCapacity;
  readArray(r, n, cap, [&](int i, bool keep) {
    const std::string_view s = r.string();
    if (keep) m.arm_name[i] = s;
  });
  readArray(r, n, cap, [&](int i, bool keep) {
    const bool b = r.boolean();
    if (keep) m.active[i] = b;
  });
  readArray(r, n, cap, [&](int i, bool keep) {
    for (int k = 0; k < 3; ++k) {
      const double v = r.f64();
      if (keep) m.position[i][k] = v;
    }
  });
  readArray(r, n, cap, [&](int i, bool keep) {
    for (int k = 0; k < 4; ++k) {
      const double v = r.f64();
      if (keep) m.orientation[i][k] = v;
    }
  });
  m.max_iterations = r.i16();
  m.restarts = r.i16();
  if (!r.done()) return WireResult::kMalformed;
  *out = m;
  return WireResult::kOk;
}

WireResult decodeJointState(const void* data, int size, JointStateWire* out) {
  WireReader r(data, size);
  if (!readFingerprint<hrik_lcm::joint_state_t>(r)) return WireResult::kForeign;
  JointStateWire m;
  m.utime = r.i64();
  m.num_joints = r.i16();
  if (m.num_joints < 0) return WireResult::kMalformed;
  const int n = m.num_joints, cap = JointStateWire::kCapacity;
  readArray(r, n, cap, [&](int i, bool keep) {
    const std::string_view s = r.string();
    if (keep) m.joint_name[i] = s;
  });
  readArray(r, n, cap, [&](int i, bool keep) {
    const double v = r.f64();
    if (keep) m.position[i] = v;
  });
  readArray(r, n, cap, [&](int i, bool keep) {
    const double v = r.f64();
    if (keep) m.velocity[i] = v;
  });
  if (!r.done()) return WireResult::kMalformed;
  *out = m;
  return WireResult::kOk;
}

WireResult decodeTcpPath(const void* data, int size, TcpPathWire* out) {
  WireReader r(data, size);
  if (!readFingerprint<hrik_lcm::tcp_path_t>(r)) return WireResult::kForeign;
  TcpPathWire m = *out;
  m.utime = r.i64();
  m.seq = r.i64();
  m.period_us = r.i32();
  m.num_arms = r.i8();
  if (m.num_arms < 0) return WireResult::kMalformed;
  readArray(r, m.num_arms, TcpPathWire::kArmCapacity, [&](int i, bool keep) {
    const std::string_view s = r.string();
    if (keep) m.arm_name[i] = s;
  });
  m.num_targets = r.i32();
  // Both arrays, whole, must fit in what is left: 7 doubles per target and arm.
  const std::int64_t poses = static_cast<std::int64_t>(m.num_targets) * m.num_arms;
  if (m.num_targets < 0 || !r.holds(poses * 7 * 8)) return WireResult::kMalformed;
  const auto readPoses = [&](int k_per_pose, double* into) {
    if (m.num_arms == 0) return;  // an empty array, however many targets it claims
    for (int t = 0; t < m.num_targets; ++t)
      for (int a = 0; a < m.num_arms; ++a)
        for (int k = 0; k < k_per_pose; ++k) {
          const double v = r.f64();
          if (t < m.target_capacity && a < TcpPathWire::kArmCapacity && into != nullptr)
            into[(static_cast<std::size_t>(t) * TcpPathWire::kArmCapacity + a) * k_per_pose + k] = v;
        }
  };
  readPoses(3, m.position);
  readPoses(4, m.orientation);
  if (!r.done()) return WireResult::kMalformed;
  *out = m;
  return WireResult::kOk;
}

}  // namespace hrik::rt
