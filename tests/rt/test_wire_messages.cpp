// Our decoders of the received messages against LCM's own encoder: every
// message the generated encoder writes decodes to the same values; every
// truncation is malformed; and no mutation of the bytes, however hostile,
// reads out of bounds (ASan/UBSan builds run this too) or is accepted unless
// it re-encodes to exactly the bytes received.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "hrik_lcm/joint_command_t.hpp"
#include "hrik_lcm/joint_state_t.hpp"
#include "hrik_lcm/tcp_path_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/wire_messages.h"

namespace hrik::rt {
namespace {

using Bytes = std::vector<unsigned char>;

template <class M>
Bytes encode(const M& m) {
  Bytes b(m.getEncodedSize());
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}

std::string randomName(std::mt19937_64& rng) {
  std::string s(std::uniform_int_distribution<int>(0, 12)(rng), 'a');
  for (char& c : s) c = static_cast<char>(std::uniform_int_distribution<int>(1, 255)(rng));
  return s;
}

double randomDouble(std::mt19937_64& rng) {
  // Any bit pattern but NaN (NaN != NaN would need bitwise comparison below).
  for (;;) {
    const std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (d == d) return d;
  }
}

hrik_lcm::tcp_targets_t randomTargets(std::mt19937_64& rng) {
  hrik_lcm::tcp_targets_t t{};
  t.utime = static_cast<std::int64_t>(rng());
  t.seq = static_cast<std::int64_t>(rng());
  t.num_arms = static_cast<int8_t>(std::uniform_int_distribution<int>(0, TcpTargetsWire::kCapacity + 2)(rng));
  for (int a = 0; a < t.num_arms; ++a) {
    t.arm_name.push_back(randomName(rng));
    t.active.push_back(rng() & 1);
    t.position.push_back({randomDouble(rng), randomDouble(rng), randomDouble(rng)});
    t.orientation.push_back({randomDouble(rng), randomDouble(rng), randomDouble(rng), randomDouble(rng)});
  }
  t.max_iterations = static_cast<int16_t>(rng());
  t.restarts = static_cast<int16_t>(rng());
  return t;
}

hrik_lcm::joint_state_t randomJointState(std::mt19937_64& rng) {
  hrik_lcm::joint_state_t s{};
  s.utime = static_cast<std::int64_t>(rng());
  s.num_joints = static_cast<int16_t>(std::uniform_int_distribution<int>(0, JointStateWire::kCapacity + 3)(rng));
  for (int j = 0; j < s.num_joints; ++j) {
    s.joint_name.push_back(randomName(rng));
    s.joint_position.push_back(randomDouble(rng));
    s.joint_velocity.push_back(randomDouble(rng));
  }
  return s;
}

// Paths of up to kPathCapacity + 1 targets (above it: walked over, not stored).
constexpr int kPathCapacity = 6;

hrik_lcm::tcp_path_t randomPath(std::mt19937_64& rng) {
  hrik_lcm::tcp_path_t t{};
  t.utime = static_cast<std::int64_t>(rng());
  t.seq = static_cast<std::int64_t>(rng());
  t.period_us = static_cast<std::int32_t>(rng());
  t.num_arms = static_cast<int8_t>(std::uniform_int_distribution<int>(0, TcpPathWire::kArmCapacity + 1)(rng));
  for (int a = 0; a < t.num_arms; ++a) t.arm_name.push_back(randomName(rng));
  t.num_targets = std::uniform_int_distribution<int>(0, kPathCapacity + 1)(rng);
  t.position.resize(t.num_targets);
  t.orientation.resize(t.num_targets);
  for (int k = 0; k < t.num_targets; ++k)
    for (int a = 0; a < t.num_arms; ++a) {
      t.position[k].push_back({randomDouble(rng), randomDouble(rng), randomDouble(rng)});
      t.orientation[k].push_back({randomDouble(rng), randomDouble(rng), randomDouble(rng), randomDouble(rng)});
    }
  return t;
}

// A path's wire view with its own arrays (not to be copied: it points into them).
struct PathWire {
  PathWire() : position(kPathCapacity * TcpPathWire::kArmCapacity * 3), orientation(kPathCapacity * TcpPathWire::kArmCapacity * 4) {}
  PathWire(const PathWire&) = delete;
  TcpPathWire w;
  std::vector<double> position, orientation;
};

// The generated message back from what our decoder stored; only possible
// when every entry fitted the capacity.
bool reencode(const TcpTargetsWire& w, Bytes* out) {
  if (w.num_arms > TcpTargetsWire::kCapacity) return false;
  hrik_lcm::tcp_targets_t t{};
  t.utime = w.utime, t.seq = w.seq, t.num_arms = static_cast<int8_t>(w.num_arms);
  for (int a = 0; a < w.num_arms; ++a) {
    t.arm_name.emplace_back(w.arm_name[a]);
    t.active.push_back(w.active[a]);
    t.position.emplace_back(w.position[a].begin(), w.position[a].end());
    t.orientation.emplace_back(w.orientation[a].begin(), w.orientation[a].end());
  }
  t.max_iterations = static_cast<int16_t>(w.max_iterations), t.restarts = static_cast<int16_t>(w.restarts);
  *out = encode(t);
  return true;
}

bool reencode(const JointStateWire& w, Bytes* out) {
  if (w.num_joints > JointStateWire::kCapacity) return false;
  hrik_lcm::joint_state_t s{};
  s.utime = w.utime, s.num_joints = static_cast<int16_t>(w.num_joints);
  for (int j = 0; j < w.num_joints; ++j) {
    s.joint_name.emplace_back(w.joint_name[j]);
    s.joint_position.push_back(w.position[j]);
    s.joint_velocity.push_back(w.velocity[j]);
  }
  *out = encode(s);
  return true;
}

bool reencode(const PathWire& p, Bytes* out) {
  const TcpPathWire& w = p.w;
  if (w.num_arms > TcpPathWire::kArmCapacity || w.num_targets > kPathCapacity) return false;
  hrik_lcm::tcp_path_t t{};
  t.utime = w.utime, t.seq = w.seq, t.period_us = w.period_us, t.num_arms = static_cast<int8_t>(w.num_arms);
  for (int a = 0; a < w.num_arms; ++a) t.arm_name.emplace_back(w.arm_name[a]);
  t.num_targets = w.num_targets;
  t.position.resize(w.num_targets);
  t.orientation.resize(w.num_targets);
  for (int k = 0; k < w.num_targets; ++k)
    for (int a = 0; a < w.num_arms; ++a) {
      const std::size_t at = static_cast<std::size_t>(k) * TcpPathWire::kArmCapacity + a;
      t.position[k].emplace_back(&p.position[at * 3], &p.position[at * 3 + 3]);
      t.orientation[k].emplace_back(&p.orientation[at * 4], &p.orientation[at * 4 + 4]);
    }
  *out = encode(t);
  return true;
}

WireResult decode(const Bytes& b, TcpTargetsWire* w) { return decodeTcpTargets(b.data(), static_cast<int>(b.size()), w); }
WireResult decode(const Bytes& b, JointStateWire* w) { return decodeJointState(b.data(), static_cast<int>(b.size()), w); }
WireResult decode(const Bytes& b, PathWire* p) {
  p->w.target_capacity = kPathCapacity;
  p->w.position = p->position.data();
  p->w.orientation = p->orientation.data();
  return decodeTcpPath(b.data(), static_cast<int>(b.size()), &p->w);
}

// The properties, for either message type.
template <class Wire, class Random>
void checkDecoder(Random random_message) {
  std::mt19937_64 rng(7);
  int reencoded = 0, mutated_accepted = 0;
  for (int n = 0; n < 3000; ++n) {
    const Bytes b = encode(random_message(rng));
    Wire w;
    ASSERT_EQ(decode(b, &w), WireResult::kOk);
    Bytes again;
    if (reencode(w, &again)) {
      ASSERT_EQ(again, b);
      ++reencoded;
    }
    // Every proper prefix is malformed (or too short for a fingerprint).
    for (std::size_t len = 0; len < b.size(); len += 1 + len / 8) {
      const Bytes prefix(b.begin(), b.begin() + static_cast<long>(len));
      ASSERT_NE(decode(prefix, &w), WireResult::kOk) << len;
    }
    // Mutations: random bytes overwritten, counts and lengths among them.
    for (int k = 0; k < 20; ++k) {
      Bytes m = b;
      const int flips = std::uniform_int_distribution<int>(1, 4)(rng);
      for (int f = 0; f < flips; ++f) {
        const std::size_t at = std::uniform_int_distribution<std::size_t>(8, m.size() - 1)(rng);
        m[at] = static_cast<unsigned char>(k % 2 ? rng() : (k % 4 == 0 ? 0x80 : 0xff));
      }
      if (decode(m, &w) == WireResult::kOk && reencode(w, &again)) {
        ASSERT_EQ(again, m);
        ++mutated_accepted;
      }
    }
  }
  EXPECT_GT(reencoded, 2000);
  EXPECT_GT(mutated_accepted, 0);  // the mutations reach fields that may take any value
}

TEST(WireMessages, TargetsDecodeAsEncodedAndNoMutationEscapes) {
  checkDecoder<TcpTargetsWire>(randomTargets);
}

TEST(WireMessages, JointStatesDecodeAsEncodedAndNoMutationEscapes) {
  checkDecoder<JointStateWire>(randomJointState);
}

TEST(WireMessages, PathsDecodeAsEncodedAndNoMutationEscapes) { checkDecoder<PathWire>(randomPath); }

// A path's counts are checked against the bytes that follow before they are
// walked: more targets than the packet holds is malformed, and no arms
// (an empty array) decodes at once, however many targets it claims.
TEST(WireMessages, APathsCountsAreCheckedBeforeTheyAreWalked) {
  std::mt19937_64 rng(3);
  hrik_lcm::tcp_path_t t = randomPath(rng);
  t.num_arms = 0;
  t.arm_name.clear();
  t.position.clear();
  t.orientation.clear();
  // lcm-gen's encoder walks the rows it is given: encoded with none, then
  // the count written over.
  t.num_targets = 0;
  Bytes b = encode(t);
  const std::size_t count_at = b.size() - 4;
  for (int i = 0; i < 4; ++i) b[count_at + i] = i == 0 ? 0x7f : 0xff;
  PathWire p;
  ASSERT_EQ(decode(b, &p), WireResult::kOk);
  EXPECT_EQ(p.w.num_targets, std::numeric_limits<std::int32_t>::max());
  // With arms: a count beyond what follows is malformed.
  t = randomPath(rng);
  while (t.num_arms == 0 || t.num_targets == 0) t = randomPath(rng);
  Bytes one = encode(t);
  const std::size_t targets_at = one.size() - static_cast<std::size_t>(t.num_targets) * t.num_arms * 7 * 8 - 4;
  one[targets_at] = 0x10;  // 2^28 targets and more
  EXPECT_EQ(decode(one, &p), WireResult::kMalformed);
}

// The packets that crashed the daemon: the first string length 0x80000000
// (INT32_MIN), which the generated decoder's check lets through.
TEST(WireMessages, NegativeStringLengthIsMalformed) {
  hrik_lcm::tcp_targets_t t{};
  t.num_arms = 2;
  t.arm_name = {"right", "left"};
  t.active = {true, true};
  t.position = {{0.5, 0, 0}, {0.5, 0, 0}};
  t.orientation = {{1, 0, 0, 0}, {1, 0, 0, 0}};
  Bytes b = encode(t);
  const std::size_t first_length = 8 + 8 + 8 + 1;
  for (std::uint32_t len : {0x80000000u, 0xffffffffu, 0u, 0x7fffffffu}) {
    for (int i = 0; i < 4; ++i) b[first_length + i] = static_cast<unsigned char>(len >> (24 - 8 * i));
    TcpTargetsWire w;
    EXPECT_EQ(decode(b, &w), WireResult::kMalformed) << std::hex << len;
  }

  hrik_lcm::joint_state_t s{};
  s.num_joints = 1;
  s.joint_name = {"torso_1"};
  s.joint_position = {0.1};
  s.joint_velocity = {0.0};
  Bytes j = encode(s);
  ASSERT_EQ(j.size(), 46u);  // the size of the hostile packet that was sent
  for (int i = 0; i < 4; ++i) j[8 + 8 + 2 + i] = i == 0 ? 0x80 : 0;
  JointStateWire jw;
  EXPECT_EQ(decode(j, &jw), WireResult::kMalformed);
}

TEST(WireMessages, StringsMustEndWhereTheirLengthSaysAndBooleansAreZeroOrOne) {
  hrik_lcm::tcp_targets_t t{};
  t.num_arms = 1;
  t.arm_name = {"right"};
  t.active = {true};
  t.position = {{0.5, 0, 0}};
  t.orientation = {{1, 0, 0, 0}};
  const Bytes good = encode(t);
  TcpTargetsWire w;
  ASSERT_EQ(decode(good, &w), WireResult::kOk);
  EXPECT_EQ(w.arm_name[0], "right");
  const std::size_t name = 8 + 8 + 8 + 1 + 4;
  Bytes b = good;
  b[name + 5] = 'x';  // the NUL overwritten
  EXPECT_EQ(decode(b, &w), WireResult::kMalformed);
  b = good;
  b[name + 2] = '\0';  // a NUL inside the name
  EXPECT_EQ(decode(b, &w), WireResult::kMalformed);
  b = good;
  b[name + 6] = 2;  // active = 2
  EXPECT_EQ(decode(b, &w), WireResult::kMalformed);
  b = good;
  b[8 + 8 + 8] = 0xff;  // num_arms = -1
  EXPECT_EQ(decode(b, &w), WireResult::kMalformed);
  EXPECT_EQ(decode(encode(hrik_lcm::joint_command_t{}), &w), WireResult::kForeign);
  EXPECT_EQ(decodeTcpTargets(nullptr, 0, &w), WireResult::kForeign);
  EXPECT_EQ(decodeTcpTargets(good.data(), -1, &w), WireResult::kForeign);
}

}  // namespace
}  // namespace hrik::rt
