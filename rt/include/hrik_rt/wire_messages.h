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

// A path (tcp_path_t). Its targets are stored in the caller's arrays, for
// targets below target_capacity and arms below kArmCapacity, target t of arm
// a at position[(t * kArmCapacity + a) * 3] and orientation[(t *
// kArmCapacity + a) * 4]; the rest is walked over. The arrays' counts are
// checked against the bytes left before they are walked, so an empty
// dimension cannot make a loop of 2^31 turns.
struct TcpPathWire {
  static constexpr int kArmCapacity = kMaxArms;
  std::int64_t utime = 0, seq = 0;
  int period_us = 0;
  int num_arms = 0;     // as sent
  std::array<std::string_view, kArmCapacity> arm_name{};
  int num_targets = 0;  // as sent
  int target_capacity = 0;
  double* position = nullptr;     // target_capacity * kArmCapacity * 3, the caller's
  double* orientation = nullptr;  // target_capacity * kArmCapacity * 4
};

WireResult decodeTcpTargets(const void* data, int size, TcpTargetsWire* out);
WireResult decodeJointState(const void* data, int size, JointStateWire* out);
// out's arrays and target_capacity are the caller's; the rest is written
// only when the result is kOk (the arrays may be written either way).
WireResult decodeTcpPath(const void* data, int size, TcpPathWire* out);

}  // namespace hrik::rt
