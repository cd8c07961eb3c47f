#pragma once
// Our own decoders of the two messages the daemon receives (tcp_targets_t,
// joint_state_t), over WireReader: every count and string length is checked
// against the bytes left before anything is read, so no packet can make them
// read out of bounds, allocate or throw. The generated decoders trust the
// packet's string lengths (a negative one copies gigabytes) and size vectors
// from its counts; they are never run on received data.
//
// The decoded values hold fixed-capacity arrays; names are views into the
// packet and live as long as its buffer. Counts above the capacity are
// walked over (the packet is still checked to its end) and reported as sent,
// with only the first `capacity` entries stored.
#include <array>
#include <cstdint>
#include <string_view>

#include "hrik/model/capacity.h"

namespace hrik::rt {

enum class WireResult : std::int8_t {
  kOk,
  kForeign,    // another type's fingerprint (or too short to hold one)
  kMalformed,  // the fingerprint is ours, the rest is not one whole message of the type
};

struct TcpTargetsWire {
  static constexpr int kCapacity = kMaxArms;
  std::int64_t utime = 0, seq = 0;
  int num_arms = 0;  // as sent: may be negative (malformed) or above kCapacity
  std::array<std::string_view, kCapacity> arm_name{};
  std::array<bool, kCapacity> active{};
  std::array<std::array<double, 3>, kCapacity> position{};
  std::array<std::array<double, 4>, kCapacity> orientation{};
  int max_iterations = 0, restarts = 0;
};

struct JointStateWire {
  static constexpr int kCapacity = kMaxJoints;
  std::int64_t utime = 0;
  int num_joints = 0;  // as sent (above kCapacity: only the first kCapacity stored)
  std::array<std::string_view, kCapacity> joint_name{};
  std::array<double, kCapacity> position{}, velocity{};
};

WireResult decodeTcpTargets(const void* data, int size, TcpTargetsWire* out);
WireResult decodeJointState(const void* data, int size, JointStateWire* out);

}  // namespace hrik::rt
