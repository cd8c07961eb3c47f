// hrik_target_sender: publishes TCP targets over LCM, as a robot program
// would. Modes:
//   tray    the daemon's demo: the hands hold a tray fixed in the world while
//           the base drives a circle (default)
//   random  reachable targets: the TCPs of a random walk through valid joint
//           configurations (--step radians per target; large steps make
//           independent random targets)
//   replay  lines of a file: "t  <arm 0>  <arm 1> ...", t in seconds from
//           the start, each arm "x y z qw qx qy qz" or "-" (inactive)
//
//   hrik_target_sender [--mode tray|random|replay] [--file F] [--model M]
//       [--rate HZ] [--count N] [--duration S] [--step RAD] [--seed S]
//       [--lcm-url URL] [--channel NAME]
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/clock.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/lcm_bridge.h"
#include "hrik_rt/target_message.h"
#include "hrik/workloads/configurations.h"
#include "hrik/workloads/targets.h"
#include "hrik/loader/model_loader.h"

namespace {

using namespace hrik;
using namespace hrik::rt;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onSignal(int) { g_stop = 1; }

struct Options {
  std::string mode = "tray", file, model = std::string(HRIK_MODEL_DIR) + "/justin.yaml";
  std::string url = kDefaultLcmUrl, channel = "HRIK_TCP_TARGETS";
  double rate = 100, duration = 0, step = 0.02;
  long count = 0;
  unsigned seed = 1;
};

struct Timed {
  double t = 0;
  std::array<bool, kMaxArms> active{};
  std::array<Pose<double>, kMaxArms> pose{};
};

bool readReplay(const std::string& path, const Model& m, std::vector<Timed>* out) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "hrik_target_sender: %s: cannot open\n", path.c_str());
    return false;
  }
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    std::istringstream s(line);
    Timed t;
    bool ok = static_cast<bool>(s >> t.t);
    for (int a = 0; a < m.num_arms && ok; ++a) {
      std::string first;
      ok = static_cast<bool>(s >> first);
      if (!ok || first == "-") continue;
      double v[7];
      v[0] = std::strtod(first.c_str(), nullptr);
      for (int k = 1; k < 7 && ok; ++k) ok = static_cast<bool>(s >> v[k]);
      if (!ok) break;
      t.active[a] = true;
      t.pose[a].p = Eigen::Vector3d(v[0], v[1], v[2]);
      // Sent as written (unnormalised): the daemon judges the quaternion.
      const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
      t.pose[a].R = q.norm() > 0 ? q.normalized().toRotationMatrix() : Eigen::Matrix3d::Identity();
    }
    if (!ok) {
      std::fprintf(stderr, "hrik_target_sender: %s:%d: expected 't' then %d arms of 'x y z qw qx qy qz' or '-'\n",
                   path.c_str(), n, m.num_arms);
      return false;
    }
    out->push_back(t);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      std::printf("usage: hrik_target_sender [--mode tray|random|replay] [--file F] [--model M] [--rate HZ]\n"
                  "       [--count N] [--duration S] [--step RAD] [--seed S] [--lcm-url URL] [--channel NAME]\n");
      return 0;
    } else if (a == "--mode" && has) o.mode = argv[++i];
    else if (a == "--file" && has) o.file = argv[++i];
    else if (a == "--model" && has) o.model = argv[++i];
    else if (a == "--rate" && has) o.rate = std::atof(argv[++i]);
    else if (a == "--count" && has) o.count = std::atol(argv[++i]);
    else if (a == "--duration" && has) o.duration = std::atof(argv[++i]);
    else if (a == "--step" && has) o.step = std::atof(argv[++i]);
    else if (a == "--seed" && has) o.seed = static_cast<unsigned>(std::atol(argv[++i]));
    else if (a == "--lcm-url" && has) o.url = argv[++i];
    else if (a == "--channel" && has) o.channel = argv[++i];
    else {
      std::fprintf(stderr, "hrik_target_sender: bad option '%s' (--help lists them)\n", a.c_str());
      return 2;
    }
  }
  if (!(o.rate > 0) || (o.mode != "tray" && o.mode != "random" && o.mode != "replay") ||
      (o.mode == "replay" && o.file.empty())) {
    std::fprintf(stderr, "hrik_target_sender: need --rate > 0 and --mode tray, random or replay (with --file)\n");
    return 2;
  }
  LoadError error;
  const auto model = loadModel(o.model, &error);
  if (!model) {
    std::fprintf(stderr, "hrik_target_sender: %s\n", error.what().c_str());
    return 2;
  }
  const Model& m = *model;
  std::vector<Timed> replay;
  if (o.mode == "replay" && !readReplay(o.file, m, &replay)) return 2;
  lcm::LCM lcm(o.url);
  if (!lcm.good()) {
    std::fprintf(stderr, "hrik_target_sender: LCM: cannot open '%s'\n", o.url.c_str());
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  const TrayDemo demo(m);
  std::mt19937_64 rng(o.seed);
  JointVector<double> walk = demo.home();
  hrik_lcm::tcp_targets_t msg{};

  const std::int64_t period = static_cast<std::int64_t>(1e9 / o.rate);
  const std::int64_t t0 = monotonicNs();
  long sent = 0;
  for (std::int64_t k = 0; !g_stop; ++k) {
    const std::int64_t due = t0 + k * period;
    const double t = (due - t0) * 1e-9;
    if (o.count > 0 && sent >= o.count) break;
    if (o.duration > 0 && t >= o.duration) break;
    Timed target;
    if (o.mode == "replay") {
      if (static_cast<std::size_t>(sent) >= replay.size()) break;
      target = replay[sent];
      sleepUntil(t0 + static_cast<std::int64_t>(target.t * 1e9));
    } else {
      sleepUntil(due);
      if (o.mode == "tray") {
        demo.targetsAt(t, target.pose.data());
      } else {
        workloads::randomWalkStep(m, o.step, rng, walk);
        target.pose = workloads::tcpTargets(m, walk).pose;
      }
      target.active.fill(true);
    }
    encodeTargets(m, target.pose.data(), target.active.data(), ++sent, realtimeUs(), msg);
    lcm.publish(o.channel, &msg);
  }
  std::fprintf(stderr, "hrik_target_sender: sent %ld targets on %s\n", sent, o.channel.c_str());
  return 0;
}
