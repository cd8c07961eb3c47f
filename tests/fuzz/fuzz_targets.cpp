#include "fuzz_targets.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "hrik/model/kinematics.h"
#include "hrik_lcm/joint_state_t.hpp"
#include "hrik_lcm/tcp_path_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/message_checks.h"
#include "hrik_rt/wire_messages.h"
#include "hrik/loader/model_loader.h"
#include "hrik/loader/solver_config.h"
#include "target_line.h"

namespace hrik::fuzz {

namespace {

namespace fs = std::filesystem;

// A broken promise: abort, so the fuzzer (or the replay test) reports it.
void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz target: broken promise: %s\n", what);
  std::abort();
}

const Model& shipped(const char* name) {
  static std::unique_ptr<Model> justin, lwr;
  std::unique_ptr<Model>& m = std::string(name) == "justin" ? justin : lwr;
  if (!m) {
    LoadError e;
    m = loadModel(std::string(HRIK_MODEL_DIR) + "/" + name + ".yaml", &e);
    if (!m) std::fprintf(stderr, "%s\n", e.what().c_str()), std::abort();
  }
  return *m;
}

// A scratch directory with Justin's URDF and sidecar; removed at exit.
const fs::path& scratch() {
  static fs::path dir;
  if (dir.empty()) {
    // In memory when there is a tmpfs: a file is written per input.
    char shm[] = "/dev/shm/hrik_fuzz_XXXXXX", tmp[] = "/tmp/hrik_fuzz_XXXXXX";
    char* t = ::mkdtemp(shm);
    if (t == nullptr) t = ::mkdtemp(tmp);
    if (t == nullptr) std::abort();
    dir = t;
    fs::copy_file(fs::path(HRIK_MODEL_DIR) / "justin.urdf", dir / "justin.urdf");
    fs::copy_file(fs::path(HRIK_MODEL_DIR) / "justin.yaml", dir / "justin.yaml");
    std::atexit([] { fs::remove_all(dir); });
  }
  return dir;
}

std::string writeScratch(const char* name, const std::uint8_t* data, std::size_t size) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return p.string();
}

bool finite(const Pose<double>& p) { return p.p.allFinite() && p.R.allFinite(); }

// What every loaded model promises the solvers.
void checkModel(const Model& m) {
  require(m.num_joints >= 0 && m.num_joints <= kMaxJoints, "joint count within capacity");
  require(m.num_links >= 1 && m.num_links <= kMaxLinks, "link count within capacity");
  require(m.num_arms >= 0 && m.num_arms <= kMaxArms, "arm count within capacity");
  for (int j = 0; j < m.num_joints; ++j) require(!(m.joints[j].lower > m.joints[j].upper), "lower <= upper");
  for (int l = 1; l < m.num_links; ++l) require(m.links[l].parent >= 0 && m.links[l].parent < l, "parents first");
}

}  // namespace

int tcpTargets(const std::uint8_t* data, std::size_t size) {
  const Model& m = shipped("justin");
  if (size > 1 << 20) return 0;
  rt::TcpTargetsWire w;
  const rt::WireResult r = rt::decodeTcpTargets(data, static_cast<int>(size), &w);
  if (r == rt::WireResult::kOk && w.num_arms <= rt::TcpTargetsWire::kCapacity) {
    // Differential: lcm-gen's encoder writes exactly the bytes we decoded.
    hrik_lcm::tcp_targets_t t;
    t.utime = w.utime, t.seq = w.seq, t.num_arms = static_cast<int8_t>(w.num_arms);
    for (int i = 0; i < w.num_arms; ++i) {
      t.arm_name.push_back(std::string(w.arm_name[i]));
      t.active.push_back(w.active[i]);
      t.position.push_back({w.position[i][0], w.position[i][1], w.position[i][2]});
      t.orientation.push_back({w.orientation[i][0], w.orientation[i][1], w.orientation[i][2], w.orientation[i][3]});
    }
    t.max_iterations = static_cast<int16_t>(w.max_iterations), t.restarts = static_cast<int16_t>(w.restarts);
    std::string bytes(t.getEncodedSize(), '\0');
    require(t.encode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(size), "re-encoded size");
    require(bytes.compare(0, size, reinterpret_cast<const char*>(data), size) == 0, "re-encoded bytes");
  }
  // Twice through one gate: the second sees the first's sequence state.
  rt::TargetGate gate(m, rt::TargetChecks{});
  for (int k = 0; k < 2; ++k) {
    rt::TargetFrame f;
    rt::TargetStatus reason = rt::TargetStatus::kNoTarget;
    // "Now" at the packet's stamp, so that decodable packets can pass the
    // staleness check; within the clock's real range (no overflow there).
    const std::int64_t now = std::min<std::int64_t>(std::max<std::int64_t>(w.utime, 0), 4000000000000000);
    if (gate.admit(data, static_cast<int>(size), now, 1, &f, &reason)) {
      require(r == rt::WireResult::kOk, "admitted only what decodes");
      for (int a = 0; a < m.num_arms; ++a) {
        if (!f.active[a]) continue;
        require(finite(f.pose[a]), "admitted poses finite");
        require((f.pose[a].R * f.pose[a].R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-9,
                "admitted rotations orthonormal");
      }
    } else {
      require(reason != rt::TargetStatus::kNoTarget && reason != rt::TargetStatus::kSolved, "a rejection status");
    }
  }
  return 0;
}

int tcpPath(const std::uint8_t* data, std::size_t size) {
  const Model& m = shipped("justin");
  if (size > 1 << 20) return 0;
  constexpr int kCapacity = 64;
  constexpr std::int64_t kPeriodUs = 10000;
  std::vector<double> position(kCapacity * rt::TcpPathWire::kArmCapacity * 3),
      orientation(kCapacity * rt::TcpPathWire::kArmCapacity * 4);
  rt::TcpPathWire w;
  w.target_capacity = kCapacity, w.position = position.data(), w.orientation = orientation.data();
  const rt::WireResult r = rt::decodeTcpPath(data, static_cast<int>(size), &w);
  if (r == rt::WireResult::kOk && w.num_arms <= rt::TcpPathWire::kArmCapacity && w.num_targets <= kCapacity) {
    // Differential: lcm-gen's encoder writes exactly the bytes we decoded.
    hrik_lcm::tcp_path_t t;
    t.utime = w.utime, t.seq = w.seq, t.period_us = w.period_us, t.num_arms = static_cast<int8_t>(w.num_arms);
    for (int i = 0; i < w.num_arms; ++i) t.arm_name.push_back(std::string(w.arm_name[i]));
    t.num_targets = w.num_targets;
    t.position.assign(w.num_targets, std::vector<std::vector<double>>(w.num_arms, std::vector<double>(3)));
    t.orientation.assign(w.num_targets, std::vector<std::vector<double>>(w.num_arms, std::vector<double>(4)));
    for (int k = 0; k < w.num_targets; ++k)
      for (int i = 0; i < w.num_arms; ++i) {
        const std::size_t at = static_cast<std::size_t>(k) * rt::TcpPathWire::kArmCapacity + i;
        for (int c = 0; c < 3; ++c) t.position[k][i][c] = position[at * 3 + c];
        for (int c = 0; c < 4; ++c) t.orientation[k][i][c] = orientation[at * 4 + c];
      }
    std::string bytes(t.getEncodedSize(), '\0');
    require(t.encode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(size), "re-encoded size");
    require(bytes.compare(0, size, reinterpret_cast<const char*>(data), size) == 0, "re-encoded bytes");
  }
  // Twice through one gate: the second sees the first's sequence state.
  rt::PathGate gate(m, rt::TargetChecks{}, kCapacity, kPeriodUs);
  rt::PathFrame f;
  f.reserve(m, kCapacity);
  for (int k = 0; k < 2; ++k) {
    rt::TargetStatus reason = rt::TargetStatus::kNoTarget;
    const std::int64_t now = std::min<std::int64_t>(std::max<std::int64_t>(w.utime, 0), 4000000000000000);
    if (gate.admit(data, static_cast<int>(size), now, 1, &f, &reason)) {
      require(r == rt::WireResult::kOk, "admitted only what decodes");
      require(f.n >= 1 && f.n <= kCapacity && w.period_us == kPeriodUs, "admitted paths playable");
      for (int i = 0; i < f.n * m.num_arms; ++i) {
        require(finite(f.pose[i]), "admitted poses finite");
        require((f.pose[i].R * f.pose[i].R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-9,
                "admitted rotations orthonormal");
      }
    } else {
      require(reason != rt::TargetStatus::kNoTarget && reason != rt::TargetStatus::kSolved, "a rejection status");
    }
  }
  return 0;
}

int jointState(const std::uint8_t* data, std::size_t size) {
  const Model& m = shipped("justin");
  if (size > 1 << 20) return 0;
  rt::JointStateFrame f;
  f.arrival_ns = -7;
  // "Now" at the packet's stamp where it decodes, so that states can pass
  // the staleness check to the others; within the clock's real range.
  rt::JointStateWire w;
  const std::int64_t stamp = rt::decodeJointState(data, static_cast<int>(size), &w) == rt::WireResult::kOk ? w.utime : 0;
  const std::int64_t now = std::min<std::int64_t>(std::max<std::int64_t>(stamp, 0), 4000000000000000);
  const rt::JointStateVerdict v =
      rt::admitJointState(m, data, static_cast<int>(size), now, rt::TargetChecks().max_age_us, 1, &f);
  if (v == rt::JointStateVerdict::kAccepted) {
    require(f.arrival_ns == 1, "accepted frame written");
    require(limitViolation(m, f.q.data()) <= 0.0, "accepted joints within the limits");
    for (int j = 0; j < m.num_joints; ++j) require(std::isfinite(f.q[j]), "accepted joints finite");
  } else {
    require(f.arrival_ns == -7, "a rejected state leaves the frame alone");
  }
  return 0;
}

int batchLine(const std::uint8_t* data, std::size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);
  for (const char* name : {"justin", "lwr"}) {
    const Model& m = shipped(name);
    batch::TargetLine t;
    std::string error;
    if (batch::isBlankOrComment(line)) continue;
    if (batch::parseTargetLine(m, line, &t, &error)) {
      for (int a = 0; a < m.num_arms; ++a)
        if (t.active[a]) require(finite(t.target[a]), "parsed poses finite");
      if (t.has_init)
        for (int j = 0; j < m.num_joints; ++j) require(std::isfinite(t.q_init[j]), "parsed init finite");
    } else {
      require(!error.empty(), "a failure says why");
    }
  }
  return 0;
}

int urdf(const std::uint8_t* data, std::size_t size) {
  writeScratch("justin.urdf", data, size);
  LoadError e;
  const auto m = loadModel((scratch() / "justin.yaml").string(), &e);
  if (m) checkModel(*m);
  else require(!e.file.empty() && !e.message.empty(), "an error names the file and the problem");
  return 0;
}

int sidecar(const std::uint8_t* data, std::size_t size) {
  const std::string path = writeScratch("fuzzed.yaml", data, size);
  LoadError e;
  const auto m = loadModel(path, &e);
  if (m) checkModel(*m);
  else require(!e.file.empty() && !e.message.empty(), "an error names the file and the problem");
  return 0;
}

int solverConfig(const std::uint8_t* data, std::size_t size) {
  const std::string path = writeScratch("solver.yaml", data, size);
  SolverConfig c;
  LoadError e;
  if (loadSolverConfig(path, &c, &e)) {
    SolverSettings s;
    if (!toSolverSettings(c, shipped("justin"), &s, &e)) require(!e.message.empty(), "an error says why");
  } else {
    require(!e.file.empty() && !e.message.empty(), "an error names the file and the problem");
  }
  return 0;
}

}  // namespace hrik::fuzz
