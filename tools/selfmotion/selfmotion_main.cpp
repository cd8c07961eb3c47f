// hrik_selfmotion: the self-motion of one S-R-S arm for the TCP target of a
// configuration, and where each fixed-joint closed form has a solution.
//
// Writes OUT/selfmotion.csv (all 7 joints over the arm angle psi),
// OUT/fixed_joint_sweep.csv (k and status over each fixed joint's value) and
// OUT/feasible_intervals.csv (the closed-form feasible sets). It doubles as a
// consistency check: the sign of k over the sweep must agree with
// hrik::feasibleSet, and every self-motion pose must reach the target.
// Exit codes: 0 consistent, 1 inconsistent, 2 bad input.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "hrik/model/kinematics.h"
#include "hrik/srs/analysis.h"
#include "main_guard.h"
#include "hrik/loader/model_loader.h"
#include "options.h"

namespace {

using namespace hrik;

constexpr double kEdgeTolerance = 1e-6;  // rad: sign of k undefined this close to an edge
constexpr double kTcpTolerance = 1e-9;   // m and rad: "reaches the target"
constexpr double kDeg = 180.0 / kPi;

// Default arm joints: elbow bent (q4), shoulder and wrist off their
// singularities (q2, q6 != 0). q2 < 0 tilts the upper arm so that the wrist
// centre lies near axis 1: joint 3 then spans only a narrow interval over the
// self-motion (with q2 > 0 it would span the circle).
constexpr std::array<double, kArmJoints> kDefaultArm = {0.3, -0.8, 0.2, 1.2, 0.3, -0.6, 0.2};

constexpr std::array<ArmAlgorithm, 3> kFixedAlgorithms = {
    ArmAlgorithm::kFixedJoint1, ArmAlgorithm::kFixedJoint2, ArmAlgorithm::kFixedJoint3};

struct Options {
  std::string model, arm, config, out = "selfmotion";
  int samples = 721;
};

const char* kUsage =
    "usage: hrik_selfmotion --model PATH.yaml [--arm NAME] [--config q1,q2,...]\n"
    "                       [--samples N] [--out DIR]\n"
    "  --model    robot sidecar (YAML) to load (required)\n"
    "  --arm      S-R-S arm to analyse (default: the model's first arm)\n"
    "  --config   joint vector defining the target: all joints, or the active ones\n"
    "             (passive joints then follow their couplings); default: zeros with\n"
    "             the arm at [0.3, -0.8, 0.2, 1.2, 0.3, -0.6, 0.2] rad\n"
    "  --samples  samples over [-pi, pi] of each sweep (default 721: 0.5 deg)\n"
    "  --out      output directory (default: selfmotion)\n";

[[noreturn]] void fail(int code, const std::string& message) {
  std::cerr << "hrik_selfmotion: " << message << "\n";
  std::exit(code);
}
[[noreturn]] void badInput(const std::string& message) {
  std::cerr << "hrik_selfmotion: " << message << "\n(hrik_selfmotion --help lists the options)\n";
  std::exit(2);
}

Options parseOptions(int argc, char** argv) {
  Options o;
  tools::Options p("hrik_selfmotion", kUsage);
  p.text("--model", &o.model);
  p.text("--arm", &o.arm);
  p.text("--config", &o.config);
  p.text("--out", &o.out);
  p.integer("--samples", &o.samples, 3, 10000000);
  p.parse(argc, argv);
  if (!p.given("--model")) p.fail("--model is required");
  return o;
}

std::vector<double> parseNumbers(const std::string& text) {
  std::vector<double> x;
  if (!tools::parseNumberList(text, &x)) badInput("--config: '" + text + "' is not a comma-separated list of numbers");
  return x;
}

// The full joint vector: from --config (all joints, or the active ones), or
// the default; passive joints always from their couplings.
JointVector<double> configuration(const Model& m, const Arm& arm, const std::string& text) {
  JointVector<double> q{};
  if (text.empty()) {
    for (int k = 0; k < kArmJoints; ++k) q[arm.joint[k]] = kDefaultArm[k];
  } else {
    const std::vector<double> x = parseNumbers(text);
    const int n = static_cast<int>(x.size());
    if (n == m.num_joints) {
      std::copy(x.begin(), x.end(), q.begin());
    } else if (n == m.numActiveJoints()) {
      for (int j = 0, i = 0; j < m.num_joints; ++j)
        if (!m.joints[j].passive) q[j] = x[i++];
    } else {
      std::string order;
      for (int j = 0; j < m.num_joints; ++j)
        order += std::string(j ? ", " : "") + m.joints[j].name.c_str() + (m.joints[j].passive ? " (passive)" : "");
      badInput("--config has " + std::to_string(n) + " values; model '" + m.name.c_str() + "' needs " +
               std::to_string(m.numActiveJoints()) + " (active joints) or " + std::to_string(m.num_joints) +
               " (all joints), in this order: " + order);
    }
  }
  applyPassiveCouplings(m, q.data());
  return q;
}

// What a joint covers over the closed self-motion loop: lift the samples to a
// continuous curve; a non-zero winding covers the whole circle, otherwise the
// covered set is the arc [lo, hi] of the lift (lo shifted into (-pi, pi]).
struct Span {
  double lo, hi;
  bool whole_circle;
};
Span spanOf(const std::vector<double>& a) {
  double x = a[0], lo = x, hi = x;
  for (size_t i = 1; i < a.size(); ++i) {
    x += wrapAngle(a[i] - a[i - 1]);
    lo = std::min(lo, x), hi = std::max(hi, x);
  }
  const double shift = wrapAngle(lo) - lo;
  return {lo + shift, hi + shift, std::abs(x - a[0]) > kPi};
}

double sweepValue(int i, int n) { return -kPi + 2.0 * kPi * i / (n - 1); }

double tcpError(const SrsGeometry& g, const double* q, const Pose<double>& target) {
  const Pose<double> p = armForwardKinematics(g, q);
  return std::max((p.p - target.p).norm(), rotationDistance(p.R, target.R));
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

std::string degrees(double lo, double hi) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%.2f, %.2f] deg", lo * kDeg, hi * kDeg);
  return buf;
}

// Interval i of a feasible set as [lo, hi]: the full circle as [-pi, pi],
// otherwise lo in (-pi, pi] and hi = lo + width (which may pass pi).
Span arcOf(const FeasibleSet& f, int i) {
  if (f.full()) return {-kPi, kPi, true};
  const double lo = wrapAngle(f.interval[i].centre - f.interval[i].half_width);
  return {lo, lo + 2.0 * f.interval[i].half_width, false};
}

std::string describe(const FeasibleSet& f) {
  if (f.count == 0) return "none";
  if (f.full()) return "the whole circle";
  std::string s;
  for (int i = 0; i < f.count; ++i) s += (i ? " and " : "") + degrees(arcOf(f, i).lo, arcOf(f, i).hi);
  return s;
}

std::ofstream openCsv(const std::filesystem::path& path) {
  std::ofstream f(path);
  if (!f) fail(2, "cannot write " + path.string());
  f.precision(12);
  return f;
}

}  // namespace

int run(int argc, char** argv) {
  const Options opt = parseOptions(argc, argv);
  LoadError err;
  const std::unique_ptr<Model> model = loadModel(opt.model, &err);
  if (!model) fail(2, "cannot load model: " + err.what());
  if (model->num_arms == 0) fail(2, "model '" + std::string(model->name.c_str()) + "' has no S-R-S arm");
  const int arm_index = opt.arm.empty() ? 0 : model->findArm(opt.arm);
  if (arm_index < 0) {
    std::string names;
    for (int i = 0; i < model->num_arms; ++i) names += (i ? ", " : "") + std::string(model->arms[i].name.c_str());
    fail(2, "unknown arm '" + opt.arm + "'; model '" + model->name.c_str() + "' has: " + names);
  }
  const Arm& arm = model->arms[arm_index];
  const SrsGeometry& g = arm.geometry;
  const JointVector<double> q = configuration(*model, arm, opt.config);
  std::array<double, kArmJoints> qa;
  for (int k = 0; k < kArmJoints; ++k) qa[k] = q[arm.joint[k]];

  // The target in the arm base frame, from the tree FK; the product of
  // exponentials must agree (an independent path).
  LinkFrames<double> frames;
  forwardKinematics(*model, q.data(), frames.data());
  const Pose<double> target = frames[arm.base_link].inverse() * frames[arm.tcp_link];
  int failures = 0;
  auto check = [&failures](bool ok, const std::string& what) {
    if (ok) return;
    std::cerr << "INCONSISTENT: " << what << "\n";
    ++failures;
  };
  check(tcpError(g, qa.data(), target) < kTcpTolerance, "tree FK and armForwardKinematics disagree");
  const Pose<double> base;  // everything below is in the arm base frame
  const ArmTarget<double> t = prepareArmTarget(g, base, target);

  std::error_code ec;
  std::filesystem::create_directories(opt.out, ec);
  if (ec) fail(2, "cannot create output directory '" + opt.out + "': " + ec.message());
  const std::filesystem::path out(opt.out);
  const int n = opt.samples;

  // (a) The full self-motion: arm angle over the circle, on q's own branch.
  // Both -pi and pi are sampled (the same pose) so the loop closes.
  const ArmBranch branch = branchOf(g, ArmAlgorithm::kArmAngle, qa.data());
  const double psi0 = armAngleOf(g, qa.data());
  {
    const ArmSolution<double> s = solveArm(g, base, target, ArmAlgorithm::kArmAngle, psi0, branch);
    // At a singular pose the arm angle (and so the self-motion) degenerates.
    if (s.status != ArmStatus::kSolved)
      fail(2, std::string("the configuration is ") + toString(s.status) + " for the arm angle (singularity distance " +
                  number(s.singularity_distance) + "); choose one with the elbow bent, away from the shoulder "
                  "and wrist singularities");
    double dq = 0.0;
    for (int k = 0; k < kArmJoints; ++k) dq = std::max(dq, std::abs(wrapAngle(s.q[k] - qa[k])));
    check(dq < 1e-9, "arm angle of the configuration on its own branch does not give back its joints");
  }
  std::array<std::vector<double>, kArmJoints> motion;  // joints of every pose reaching the target
  std::array<int, 5> status_count{};
  {
    std::ofstream f = openCsv(out / "selfmotion.csv");
    f << "psi_rad,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad,status\n";
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
      const double psi = sweepValue(i, n);
      const ArmSolution<double> s = solveArm(g, base, target, ArmAlgorithm::kArmAngle, psi, branch);
      ++status_count[static_cast<int>(s.status)];
      f << psi;
      for (double x : s.q) f << ',' << x;
      f << ',' << toString(s.status) << '\n';
      if (!reachesTarget(s.status)) continue;
      worst = std::max(worst, tcpError(g, s.q.data(), target));
      for (int k = 0; k < kArmJoints; ++k) motion[k].push_back(s.q[k]);
    }
    check(worst < kTcpTolerance, "a self-motion pose misses the target by " + number(worst));
    check(motion[0].size() == static_cast<size_t>(n), "the arm angle has no solution somewhere on the circle");
  }

  // (b) k of each fixed-joint closed form over its fixed value, on q's branch
  // for that algorithm, and (c) the closed-form feasible sets: the sign of k
  // must agree with them, and a status that claims the target must reach it.
  std::array<FeasibleSet, 3> sets;
  {
    std::ofstream f = openCsv(out / "fixed_joint_sweep.csv");
    f << "value_rad,k_joint1,status_joint1,k_joint2,status_joint2,k_joint3,status_joint3\n";
    std::array<ArmBranch, 3> branches;
    for (int j = 0; j < 3; ++j) {
      branches[j] = branchOf(g, kFixedAlgorithms[j], qa.data());
      sets[j] = feasibleSet(g, t, branches[j].elbow, kFixedAlgorithms[j]);
    }
    std::array<int, 3> sign_mismatch{}, false_reach{};
    for (int i = 0; i < n; ++i) {
      const double x = sweepValue(i, n);
      f << x;
      for (int j = 0; j < 3; ++j) {
        const ArmSolution<double> s = solveArm(g, base, target, kFixedAlgorithms[j], x, branches[j]);
        f << ',' << s.feasibility << ',' << toString(s.status);
        const std::string where = "fixed joint " + std::to_string(j + 1) + " at " + number(x) + " rad: ";
        if (std::abs(sets[j].margin(x)) > kEdgeTolerance && (s.feasibility >= 0.0) != sets[j].contains(x) &&
            sign_mismatch[j]++ == 0)
          std::cerr << where << "k = " << number(s.feasibility) << " but the feasibleSet margin is "
                    << number(sets[j].margin(x)) << " rad\n";
        const double miss = tcpError(g, s.q.data(), target);
        if (reachesTarget(s.status) && miss > kTcpTolerance && false_reach[j]++ == 0)
          std::cerr << where << "status " << toString(s.status) << " but the TCP misses by " << number(miss) << "\n";
      }
      f << '\n';
    }
    for (int j = 0; j < 3; ++j) {
      const std::string name = "fixed joint " + std::to_string(j + 1) + ": ";
      auto of = [n](int count) { return " at " + std::to_string(count) + " of " + std::to_string(n) + " samples"; };
      check(sign_mismatch[j] == 0, name + "the sign of k disagrees with feasibleSet" + of(sign_mismatch[j]));
      check(false_reach[j] == 0, name + "a status that reaches the target misses it" + of(false_reach[j]));
    }
  }
  {
    std::ofstream f = openCsv(out / "feasible_intervals.csv");
    f << "joint,interval,lower_rad,upper_rad,lower_deg,upper_deg\n";
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < sets[j].count; ++i) {
        const Span a = arcOf(sets[j], i);
        f << j + 1 << ',' << i + 1 << ',' << a.lo << ',' << a.hi << ',' << a.lo * kDeg << ',' << a.hi * kDeg << '\n';
      }
  }
  // The self-motion may only pass through feasible fixed values.
  for (int j = 0; j < 3; ++j) {
    double worst = kPi;
    for (double x : motion[j]) worst = std::min(worst, sets[j].margin(x));
    check(worst > -kEdgeTolerance, "self-motion joint " + std::to_string(j + 1) + " leaves its feasible set by " +
                                       number(-worst) + " rad");
  }

  // Summary.
  std::printf("model %s, arm %s, arm joints [", model->name.c_str(), arm.name.c_str());
  for (int k = 0; k < kArmJoints; ++k) std::printf("%s%.4g", k ? ", " : "", qa[k]);
  std::printf("] rad: arm angle %.2f deg; %d samples per sweep\n", psi0 * kDeg, n);
  std::printf("branch (shoulder, elbow, wrist) = (%+d, %+d, %+d); statuses:", branch.shoulder, branch.elbow,
              branch.wrist);
  for (int s = 0; s < 5; ++s)
    if (status_count[s]) std::printf(" %s %d", toString(static_cast<ArmStatus>(s)), status_count[s]);
  std::printf("\nclosed-form feasible set of each fixed joint (k >= 0, elbow sign %+d):\n", branch.elbow);
  for (int j = 0; j < 3; ++j) std::printf("  joint %d: %s\n", j + 1, describe(sets[j]).c_str());
  // The spans need the whole closed loop (the check above reported a gap).
  if (motion[0].size() == static_cast<size_t>(n)) {
    std::printf("range of each joint over the self-motion:\n");
    std::array<Span, kArmJoints> span;
    for (int k = 0; k < kArmJoints; ++k) {
      span[k] = spanOf(motion[k]);
      if (span[k].whole_circle) std::printf("  q%d: the whole circle\n", k + 1);
      else std::printf("  q%d: %s (%.2f deg wide)\n", k + 1, degrees(span[k].lo, span[k].hi).c_str(),
                       (span[k].hi - span[k].lo) * kDeg);
    }
    std::printf("joint 3 over the self-motion: %s (a published LWR example spans [68.76, 111.24] deg)\n",
                span[2].whole_circle ? "the whole circle" : degrees(span[2].lo, span[2].hi).c_str());
  }
  std::printf("wrote %s/{selfmotion,fixed_joint_sweep,feasible_intervals}.csv\n", opt.out.c_str());
  if (failures) fail(1, std::to_string(failures) + " consistency check(s) failed");
  return 0;
}

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_selfmotion", argc, argv, run); }
