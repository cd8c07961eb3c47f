// Every kind of bad input on the targets and path channels gets its own
// status, and a good target or path comes through with its poses intact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "../test_support.h"
#include "hrik_lcm/joint_command_t.hpp"
#include "hrik_lcm/joint_state_t.hpp"
#include "hrik_lcm/tcp_path_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/lcm_bridge.h"
#include "hrik_rt/message_checks.h"
#include "hrik_rt/target_message.h"

namespace hrik::rt {
namespace {

constexpr std::int64_t kNow = 1700000000000000;
const std::int64_t kMaxAge = TargetChecks().max_age_us;

hrik_lcm::tcp_targets_t goodTargets(const Model& m, std::int64_t seq) {
  hrik_lcm::tcp_targets_t t{};
  t.utime = kNow - 1000;
  t.seq = seq;
  t.num_arms = static_cast<int8_t>(m.num_arms);
  for (int a = 0; a < m.num_arms; ++a) {
    t.arm_name.push_back(std::string(m.arms[a].name.view()));
    t.active.push_back(true);
    t.position.push_back({0.5, 0.1 * a, 0.3});
    t.orientation.push_back({std::cos(0.2), std::sin(0.2), 0.0, 0.0});
  }
  t.max_iterations = 0;
  t.restarts = 0;
  return t;
}

template <class M>
std::vector<unsigned char> encode(const M& m) {
  std::vector<unsigned char> b(m.getEncodedSize());
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}

class Gate : public ::testing::Test {
 protected:
  void SetUp() override { model = test::loadShipped("justin"); }
  TargetStatus check(TargetGate& g, const std::vector<unsigned char>& b, bool* ok = nullptr) {
    TargetFrame f;
    TargetStatus s = TargetStatus::kNoTarget;
    const bool admitted = g.admit(b.data(), static_cast<int>(b.size()), kNow, 42, &f, &s);
    if (ok) *ok = admitted;
    if (admitted) last = f;
    return admitted ? TargetStatus::kSolved : s;
  }
  // At a given realtime clock (us) and arrival (monotonic ns).
  TargetStatus checkAt(TargetGate& g, const hrik_lcm::tcp_targets_t& t, std::int64_t now_us, std::int64_t arrival_ns) {
    const auto b = encode(t);
    TargetFrame f;
    TargetStatus s = TargetStatus::kNoTarget;
    return g.admit(b.data(), static_cast<int>(b.size()), now_us, arrival_ns, &f, &s) ? TargetStatus::kSolved : s;
  }
  std::unique_ptr<Model> model;
  TargetFrame last;
};

TEST_F(Gate, GoodTargetIsAdmittedWithItsPoses) {
  TargetGate g(*model, TargetChecks{});
  EXPECT_EQ(check(g, encode(goodTargets(*model, 1))), TargetStatus::kSolved);
  EXPECT_EQ(last.seq, 1);
  EXPECT_EQ(last.arrival_ns, 42);
  for (int a = 0; a < model->num_arms; ++a) {
    EXPECT_TRUE(last.active[a]);
    EXPECT_NEAR(last.pose[a].p.x(), 0.5, 0);
    EXPECT_NEAR((last.pose[a].R * last.pose[a].R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-15);
    EXPECT_NEAR(last.pose[a].R(1, 1), std::cos(0.4), 1e-15);
  }
}

TEST_F(Gate, EachBadInputHasItsStatus) {
  TargetGate g(*model, TargetChecks{});
  ASSERT_EQ(check(g, encode(goodTargets(*model, 10))), TargetStatus::kSolved);

  auto t = goodTargets(*model, 11);
  t.position[0][1] = std::nan("");
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kInvalidNumber);
  t = goodTargets(*model, 11);
  t.orientation[1][0] = INFINITY;
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kInvalidNumber);
  t = goodTargets(*model, 11);
  t.orientation[0] = {1.0, 0.1, 0.0, 0.0};  // norm 1.005
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kInvalidQuaternion);
  t.orientation[0] = {0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kInvalidQuaternion);
  t = goodTargets(*model, 11);
  t.arm_name[0] = "tail";
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kUnknownArm);
  t = goodTargets(*model, 11);
  t.arm_name[1] = t.arm_name[0];
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kUnknownArm);
  t = goodTargets(*model, 11);
  t.utime = kNow - 500000;
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kStale);
  t.utime = kNow + 500000;  // from the future: a sender's clock is off
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kStale);
  EXPECT_EQ(check(g, encode(goodTargets(*model, 10))), TargetStatus::kOutOfOrder);
  EXPECT_EQ(check(g, encode(goodTargets(*model, 3))), TargetStatus::kOutOfOrder);

  std::vector<unsigned char> b = encode(goodTargets(*model, 11));
  b.resize(b.size() - 5);
  EXPECT_EQ(check(g, b), TargetStatus::kMalformed);
  EXPECT_EQ(check(g, std::vector<unsigned char>(3, 0)), TargetStatus::kMalformed);
  EXPECT_EQ(check(g, std::vector<unsigned char>()), TargetStatus::kMalformed);
  b = encode(goodTargets(*model, 11));
  b.push_back(0);  // trailing bytes: not one whole message
  EXPECT_EQ(check(g, b), TargetStatus::kMalformed);
  // A hostile count: num_arms = -1 makes the generated decoder size a
  // vector to 2^64 - 1.
  b = encode(goodTargets(*model, 11));
  b[8 + 16] = 0xff;
  EXPECT_EQ(check(g, b), TargetStatus::kMalformed);
  hrik_lcm::joint_command_t other{};
  EXPECT_EQ(check(g, encode(other)), TargetStatus::kForeign);

  // After all that, the next good target still comes through.
  EXPECT_EQ(check(g, encode(goodTargets(*model, 11))), TargetStatus::kSolved);
  EXPECT_EQ(last.seq, 11);
}

// A path of n targets, arm a's target t at x = 0.5 + 0.01 t, y = 0.1 a, the
// arms listed in the model's order or reversed.
hrik_lcm::tcp_path_t goodPath(const Model& m, std::int64_t seq, int n, bool reversed = false) {
  std::vector<Pose<double>> poses(static_cast<std::size_t>(n) * m.num_arms);
  for (int t = 0; t < n; ++t)
    for (int a = 0; a < m.num_arms; ++a) {
      Pose<double>& p = poses[static_cast<std::size_t>(t) * m.num_arms + a];
      p.p = Eigen::Vector3d(0.5 + 0.01 * t, 0.1 * a, 0.3);
      p.R = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
    }
  hrik_lcm::tcp_path_t msg;
  encodePath(m, poses.data(), n, seq, kNow - 1000, 10000, msg);
  if (reversed) {
    std::reverse(msg.arm_name.begin(), msg.arm_name.end());
    for (auto& row : msg.position) std::reverse(row.begin(), row.end());
    for (auto& row : msg.orientation) std::reverse(row.begin(), row.end());
  }
  return msg;
}

class PathGateTest : public Gate {
 protected:
  static constexpr int kCapacity = 50;
  TargetStatus check(PathGate& g, const std::vector<unsigned char>& b, std::int64_t arrival_ns = 42) {
    TargetStatus s = TargetStatus::kNoTarget;
    return g.admit(b.data(), static_cast<int>(b.size()), kNow, arrival_ns, &frame, &s) ? TargetStatus::kSolved : s;
  }
  PathFrame frame;
  void SetUp() override {
    Gate::SetUp();
    frame.reserve(*model, kCapacity);
  }
};

TEST_F(PathGateTest, AGoodPathIsAdmittedWithItsPosesInTheModelsArmOrder) {
  PathGate g(*model, TargetChecks{}, kCapacity, 10000);
  for (const bool reversed : {false, true}) {
    ASSERT_EQ(check(g, encode(goodPath(*model, reversed ? 2 : 1, 30, reversed))), TargetStatus::kSolved);
    EXPECT_EQ(frame.n, 30);
    EXPECT_EQ(frame.seq, reversed ? 2 : 1);
    EXPECT_EQ(frame.arrival_ns, 42);
    for (int t = 0; t < frame.n; ++t)
      for (int a = 0; a < model->num_arms; ++a) {
        const Pose<double>& p = frame.pose[static_cast<std::size_t>(t) * model->num_arms + a];
        EXPECT_NEAR(p.p.x(), 0.5 + 0.01 * t, 1e-15);
        EXPECT_NEAR(p.p.y(), 0.1 * a, 1e-15);
        EXPECT_NEAR(p.R(1, 1), std::cos(0.4), 1e-15);
      }
  }
}

TEST_F(PathGateTest, EachBadPathHasItsStatus) {
  PathGate g(*model, TargetChecks{}, kCapacity, 10000);
  ASSERT_EQ(check(g, encode(goodPath(*model, 10, 5))), TargetStatus::kSolved);
  auto t = goodPath(*model, 11, 5);
  t.position[3][1][2] = std::nan("");
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kInvalidNumber);
  t = goodPath(*model, 11, 5);
  t.orientation[4][0] = {1.0, 0.1, 0.0, 0.0};
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kInvalidQuaternion);
  t = goodPath(*model, 11, 5);
  t.arm_name[1] = "tail";
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kUnknownArm);
  t.arm_name[1] = t.arm_name[0];
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kUnknownArm);
  // Not every arm, no target, too many, another period: not playable.
  t = goodPath(*model, 11, 5);
  t.num_arms = 1;
  t.arm_name.resize(1);
  for (auto& row : t.position) row.resize(1);
  for (auto& row : t.orientation) row.resize(1);
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kUnplayablePath);
  EXPECT_EQ(check(g, encode(goodPath(*model, 11, 0))), TargetStatus::kUnplayablePath);
  EXPECT_EQ(check(g, encode(goodPath(*model, 11, kCapacity + 1))), TargetStatus::kUnplayablePath);
  EXPECT_EQ(check(g, encode(goodPath(*model, 11, kCapacity))), TargetStatus::kSolved);
  t = goodPath(*model, 12, 5);
  t.period_us = 5000;
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kUnplayablePath);
  t = goodPath(*model, 12, 5);
  t.utime = kNow - 500000;
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kStale);
  EXPECT_EQ(check(g, encode(goodPath(*model, 11, 5))), TargetStatus::kOutOfOrder);
  // The same seq again, however much later it comes (paths come seconds apart).
  EXPECT_EQ(check(g, encode(goodPath(*model, 11, 5)), 42 + 5000000000LL), TargetStatus::kOutOfOrder);
  // More arms than the model has, or than any model may.
  t = goodPath(*model, 12, 5);
  t.num_arms = 3;
  t.arm_name.push_back("third");
  for (auto& row : t.position) row.push_back({0.0, 0.0, 0.0});
  for (auto& row : t.orientation) row.push_back({1.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kUnknownArm);
  t.num_arms = 7;
  for (int k = 3; k < 7; ++k) {
    t.arm_name.push_back("arm" + std::to_string(k));
    for (auto& row : t.position) row.push_back({0.0, 0.0, 0.0});
    for (auto& row : t.orientation) row.push_back({1.0, 0.0, 0.0, 0.0});
  }
  t.arm_name.resize(7);
  EXPECT_EQ(check(g, encode(t)), TargetStatus::kUnknownArm);
  std::vector<unsigned char> b = encode(goodPath(*model, 12, 5));
  b.resize(b.size() - 5);
  EXPECT_EQ(check(g, b), TargetStatus::kMalformed);
  b = encode(goodPath(*model, 12, 5));
  b.push_back(0);
  EXPECT_EQ(check(g, b), TargetStatus::kMalformed);
  EXPECT_EQ(check(g, encode(goodTargets(*model, 12))), TargetStatus::kForeign);
  EXPECT_EQ(check(g, std::vector<unsigned char>(3, 0)), TargetStatus::kMalformed);
  // After all that, the next good path still comes through.
  EXPECT_EQ(check(g, encode(goodPath(*model, 12, 5))), TargetStatus::kSolved);
  EXPECT_EQ(frame.seq, 12);
  EXPECT_EQ(counterFor(TargetStatus::kUnplayablePath), Counter::kPathsUnplayable);
}

TEST_F(Gate, SmallQuaternionErrorIsNormalisedAndInactiveArmsHold) {
  TargetGate g(*model, TargetChecks{});
  auto t = goodTargets(*model, 1);
  t.orientation[0] = {1.0004, 0.0, 0.0, 0.0};
  t.active[1] = false;
  t.position[1] = {NAN, NAN, NAN};  // ignored: the arm is inactive
  ASSERT_EQ(check(g, encode(t)), TargetStatus::kSolved);
  EXPECT_TRUE(last.active[0]);
  EXPECT_FALSE(last.active[1]);
  EXPECT_NEAR((last.pose[0].R - Eigen::Matrix3d::Identity()).norm(), 0, 1e-15);
}

TEST_F(Gate, RestartedSenderIsAcceptedAgain) {
  TargetGate g(*model, TargetChecks{});
  auto t = goodTargets(*model, 500);
  t.utime = kNow - 3000000 + 50000;
  TargetChecks loose;
  loose.max_age_us = 4000000;
  TargetGate g2(*model, loose);
  ASSERT_EQ(check(g2, encode(t)), TargetStatus::kSolved);
  auto restarted = goodTargets(*model, 1);  // seq from 1 again, 3 s later
  EXPECT_EQ(check(g2, encode(restarted)), TargetStatus::kSolved);
}

// Skipped seq numbers between accepted targets are counted; a jump too large
// to be loss, a restarted stream and rejected packets are not.
TEST_F(Gate, SequenceGapsAreCounted) {
  TargetGate g(*model, TargetChecks{});
  std::int64_t gaps = 0;
  const auto send = [&](std::int64_t seq, std::int64_t arrival_ms) {
    auto t = goodTargets(*model, seq);
    const TargetStatus s = checkAt(g, t, kNow, arrival_ms * 1000000);
    if (s == TargetStatus::kSolved) gaps += g.lastSeqGap();
    return s;
  };
  EXPECT_EQ(send(1, 0), TargetStatus::kSolved);
  EXPECT_EQ(send(2, 10), TargetStatus::kSolved);
  EXPECT_EQ(send(5, 20), TargetStatus::kSolved);  // 3 and 4 lost
  EXPECT_EQ(gaps, 2);
  EXPECT_EQ(send(4, 30), TargetStatus::kOutOfOrder);  // late: rejected, no gap
  EXPECT_EQ(send(6, 40), TargetStatus::kSolved);
  EXPECT_EQ(gaps, 2);
  EXPECT_EQ(send(6 + kMaxSeqGap + 2, 50), TargetStatus::kSolved);  // a new numbering, not a million lost
  EXPECT_EQ(gaps, 2);
  EXPECT_EQ(send(3, 2000), TargetStatus::kSolved);  // a restarted sender (2 s quiet): no gap
  EXPECT_EQ(send(9, 2010), TargetStatus::kSolved);
  EXPECT_EQ(gaps, 2 + 5);
}

// CLOCK_REALTIME stepped (NTP) on the machine of both sender and daemon:
// the stream goes on; stamps from before a step are stale after it; a sender
// restarted after a backward step is accepted once the stream was quiet for
// stream_restart (1 s), not only when its seq passes the old one.
TEST_F(Gate, ClockStepsNeitherRejectEverythingNorAcceptStaleTargets) {
  const TargetChecks checks;
  const std::int64_t hour = 3600000000;
  for (const std::int64_t step : {-hour, hour, std::int64_t{-2000000}, std::int64_t{2000000}}) {
    TargetGate g(*model, checks);
    std::int64_t now = kNow, arrival = 0;
    auto t = goodTargets(*model, 1000);
    t.utime = now;
    ASSERT_EQ(checkAt(g, t, now, arrival), TargetStatus::kSolved);
    const auto before = t;  // stamped before the step
    now += step, arrival += 10000000;
    t.seq = 1001, t.utime = now;  // the same sender, after the step
    EXPECT_EQ(checkAt(g, t, now, arrival), TargetStatus::kSolved) << step;
    auto replay = before;
    replay.seq = 1002;
    EXPECT_EQ(checkAt(g, replay, now, arrival + 10000000), TargetStatus::kStale) << step;
    // The sender restarts (seq from 1) 0.5 s later: out of order if its stamps
    // are not newer, until 1 s of quiet has passed.
    auto restarted = goodTargets(*model, 1);
    restarted.utime = now + 500000;
    EXPECT_EQ(checkAt(g, restarted, now + 500000, arrival + 500000000), TargetStatus::kOutOfOrder) << step;
    restarted.seq = 2, restarted.utime = now + 1100000;
    EXPECT_EQ(checkAt(g, restarted, now + 1100000, arrival + 1100000000), TargetStatus::kSolved) << step;
  }
  // The sender killed as the clock steps back an hour, restarted at once:
  // its stamps are an hour below the last accepted one's. Accepted after
  // 1 s of quiet (it used to be out of order for the hour).
  TargetGate g(*model, checks);
  auto t = goodTargets(*model, 5000);
  t.utime = kNow;
  ASSERT_EQ(checkAt(g, t, kNow, 0), TargetStatus::kSolved);
  std::int64_t accepted_at_ms = -1;
  for (std::int64_t ms = 100, seq = 1; ms <= 3000 && accepted_at_ms < 0; ms += 100, ++seq) {
    auto r = goodTargets(*model, seq);
    r.utime = kNow - hour + ms * 1000;
    if (checkAt(g, r, r.utime, ms * 1000000) == TargetStatus::kSolved) accepted_at_ms = ms;
  }
  EXPECT_EQ(accepted_at_ms, 1100);
}

TEST_F(Gate, JointStateNeedsEveryActiveJointAndFiniteValues) {
  hrik_lcm::joint_state_t s{};
  s.utime = kNow;
  for (int j = 0; j < model->num_joints; ++j) {
    if (model->joints[j].passive) continue;
    s.joint_name.push_back(std::string(model->joints[j].name.view()));
    s.joint_position.push_back(0.01 * j);
    s.joint_velocity.push_back(0.0);
  }
  s.num_joints = static_cast<int16_t>(s.joint_name.size());
  JointStateFrame f;
  ASSERT_EQ(admitJointState(*model, encode(s).data(), s.getEncodedSize(), kNow, kMaxAge, 7, &f),
            JointStateVerdict::kAccepted);
  JointVector<double> coupled = f.q;
  applyPassiveCouplings(*model, coupled.data());
  EXPECT_EQ(coupled, f.q);
  EXPECT_EQ(f.q[model->findJoint("torso_2")], 0.01 * model->findJoint("torso_2"));
  auto bad = s;
  bad.joint_position[2] = NAN;
  EXPECT_EQ(JointStateVerdict::kRejected, admitJointState(*model, encode(bad).data(), bad.getEncodedSize(), kNow, kMaxAge, 7, &f));
  for (const double v : {double(NAN), double(INFINITY), -double(INFINITY)}) {  // velocities are not used yet, but
    bad = s;                                                                  // a frame carrying these is broken
    bad.joint_velocity[3] = v;
    EXPECT_EQ(JointStateVerdict::kRejected,
              admitJointState(*model, encode(bad).data(), bad.getEncodedSize(), kNow, kMaxAge, 7, &f));
  }
  bad = s;
  bad.joint_name[0] = "nope";
  EXPECT_EQ(JointStateVerdict::kRejected, admitJointState(*model, encode(bad).data(), bad.getEncodedSize(), kNow, kMaxAge, 7, &f));
  bad = s;
  bad.num_joints -= 1;
  bad.joint_name.pop_back(), bad.joint_position.pop_back(), bad.joint_velocity.pop_back();
  EXPECT_EQ(JointStateVerdict::kRejected, admitJointState(*model, encode(bad).data(), bad.getEncodedSize(), kNow, kMaxAge, 7, &f));
  EXPECT_EQ(JointStateVerdict::kRejected, admitJointState(*model, encode(goodTargets(*model, 1)).data(), 40, kNow, kMaxAge, 7, &f));
}

// A measurement stamped beyond the targets' staleness limit, either way, is
// stale (a replayed log, a clock far off), hostile stamps included; at the
// limit it is accepted. A stale state leaves *out alone.
TEST_F(Gate, JointStateStampedBeyondTheStalenessLimitIsStale) {
  hrik_lcm::joint_state_t s{};
  for (int j = 0; j < model->num_joints; ++j) {
    if (model->joints[j].passive) continue;
    s.joint_name.push_back(std::string(model->joints[j].name.view()));
    s.joint_position.push_back(0.0);
    s.joint_velocity.push_back(0.0);
  }
  s.num_joints = static_cast<int16_t>(s.joint_name.size());
  const auto verdict = [&](std::int64_t utime, JointStateFrame* f) {
    s.utime = utime;
    return admitJointState(*model, encode(s).data(), s.getEncodedSize(), kNow, kMaxAge, 7, f);
  };
  JointStateFrame f;
  f.arrival_ns = -1;
  for (const std::int64_t utime : {kNow - kMaxAge - 1, kNow + kMaxAge + 1, std::int64_t{0}, std::int64_t{1},
                                   std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max()})
    EXPECT_EQ(verdict(utime, &f), JointStateVerdict::kStale) << utime;
  EXPECT_EQ(f.arrival_ns, -1);
  for (const std::int64_t utime : {kNow - kMaxAge, kNow, kNow + kMaxAge}) {
    EXPECT_EQ(verdict(utime, &f), JointStateVerdict::kAccepted) << utime;
    EXPECT_EQ(f.arrival_ns, 7);
  }
}

// Joint states beyond the limits: within 0.02 rad accepted and clamped into
// them; further out (3 rad beyond, 1e300, a passive joint through its
// coupling, a variable limit) out of limits, and *out untouched.
TEST_F(Gate, JointStateBeyondTheLimitsIsRejectedPastTheTolerance) {
  const auto state = [&](const JointVector<double>& q) {
    hrik_lcm::joint_state_t s{};
    s.utime = kNow;
    for (int j = 0; j < model->num_joints; ++j) {
      if (model->joints[j].passive) continue;
      s.joint_name.push_back(std::string(model->joints[j].name.view()));
      s.joint_position.push_back(q[j]);
      s.joint_velocity.push_back(0.0);
    }
    s.num_joints = static_cast<int16_t>(s.joint_name.size());
    return s;
  };
  const auto verdict = [&](const JointVector<double>& q, JointStateFrame* f) {
    const auto s = state(q);
    return admitJointState(*model, encode(s).data(), s.getEncodedSize(), kNow, kMaxAge, 7, f);
  };
  JointVector<double> valid{};
  applyPassiveCouplings(*model, valid.data());
  ASSERT_LE(limitViolation(*model, valid.data()), 0.0);
  const int r1 = model->findJoint("right_arm_joint_1");
  const double upper = model->joints[r1].upper;
  JointStateFrame f;
  JointVector<double> q = valid;
  q[r1] = upper + 0.015;  // within the tolerance: accepted, clamped
  ASSERT_EQ(verdict(q, &f), JointStateVerdict::kAccepted);
  EXPECT_EQ(f.q[r1], upper);
  EXPECT_LE(limitViolation(*model, f.q.data()), 0.0);
  f.q[0] = 123.0;  // a marker: rejected states leave *out alone
  for (const double beyond : {upper + 0.025, upper + 3.0, 1e300, -1e300}) {
    q = valid;
    q[r1] = beyond;
    EXPECT_EQ(verdict(q, &f), JointStateVerdict::kOutOfLimits) << beyond;
  }
  // Every joint 3 rad beyond its limit (the case).
  for (int j = 0; j < model->num_joints; ++j) q[j] = model->joints[j].upper + 3.0;
  EXPECT_EQ(verdict(q, &f), JointStateVerdict::kOutOfLimits);
  // The passive torso_4 = -(torso_2 + torso_3) beyond its limit, both sources within theirs.
  q = valid;
  q[model->findJoint("torso_2")] = -0.5, q[model->findJoint("torso_3")] = -2.3;  // torso_4 = 2.8 > 2.5
  EXPECT_EQ(verdict(q, &f), JointStateVerdict::kOutOfLimits);
  // torso_2 within its static limits but beyond its variable one (0.6 at torso_1 = 3).
  q = valid;
  q[model->findJoint("torso_1")] = 3.0, q[model->findJoint("torso_2")] = 1.0;
  EXPECT_EQ(verdict(q, &f), JointStateVerdict::kOutOfLimits);
  EXPECT_EQ(f.q[0], 123.0);
}

// The daemon's channel options: names LCM subscribes to exactly, and four
// distinct ones, or start-up fails naming the channel.
TEST(Channels, ArePlainDistinctNames) {
  EXPECT_EQ(channelsProblem(Channels()), "");
  Channels slashes;
  slashes.targets = "robot-1/targets_in";
  EXPECT_EQ(channelsProblem(slashes), "");
  for (const char* bad : {"", ".*", "A.B", "HRIK_TCP_TARGETS|X", "with space", "ÄRM", "[A]"}) {
    Channels c;
    c.targets = bad;
    const std::string problem = channelsProblem(c);
    EXPECT_NE(problem.find("--targets-channel"), std::string::npos) << "'" << bad << "': " << problem;
  }
  Channels too_long;
  too_long.stats = std::string(64, 'S');
  EXPECT_NE(channelsProblem(too_long).find("--stats-channel"), std::string::npos);
  Channels echo;
  echo.targets = echo.command;  // the daemon would read its own commands
  EXPECT_NE(channelsProblem(echo).find("--targets-channel and --command-channel"), std::string::npos);
  Channels path_twice;
  path_twice.path = path_twice.targets;
  EXPECT_NE(channelsProblem(path_twice).find("--targets-channel and --path-channel"), std::string::npos);
  Channels twice;
  twice.joint_state = twice.stats;
  EXPECT_NE(channelsProblem(twice).find("--joint-state-channel and --stats-channel"), std::string::npos);
}

}  // namespace
}  // namespace hrik::rt
