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
#include <cstdint>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <random>
#include <string>
#include <vector>

#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/clock.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/lcm_bridge.h"
#include "main_guard.h"
#include "hrik/loader/model_loader.h"
#include "model_dir.h"
#include "options.h"
#include "pose_line.h"
#include "hrik/loader/text_file.h"
#include "hrik_rt/target_message.h"
#include "hrik/workloads/configurations.h"
#include "hrik/workloads/targets.h"

namespace {

using namespace hrik;
using namespace hrik::rt;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onSignal(int) { g_stop = 1; }

struct Options {
  std::string mode = "tray", file, model = tools::shippedModelDir() + "/justin.yaml";
  std::string url = kDefaultLcmUrl, channel = "HRIK_TCP_TARGETS";
  std::string clock_offset_file;  // tests only: CLOCK_REALTIME steps, read before every target
  double rate = 100, duration = 0, step = 0.02;
  std::int64_t count = 0, first_seq = 1;
  std::uint64_t seed = 1;
};

struct Timed {
  double t = 0;
  std::array<bool, kMaxArms> active{};
  std::array<Pose<double>, kMaxArms> pose{};
};

bool readReplay(const std::string& path, const Model& m, std::vector<Timed>* out) {
  LoadError error;
  std::string text;
  if (!loader::readTextFile(path, "replay file", &text, &error)) {
    std::fprintf(stderr, "hrik_target_sender: %s\n", error.what().c_str());
    return false;
  }
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (tools::isBlankOrComment(line)) continue;
    const std::vector<std::string> tokens = tools::lineTokens(line);
    Timed t;
    std::string error;
    std::size_t i = 1;
    tools::ArmPoses arms;
    if (!tools::parseNumberToken(tokens[0], &t.t, &error) || !(t.t >= 0)) {
      if (error.empty()) error = "the time must not be negative";
      error = "time: " + error;
    } else if (tools::parseArmPoses(m, tokens, &i, &arms, &error) && i < tokens.size()) {
      error = "unexpected '" + tokens[i] + "' after the " + std::to_string(m.num_arms) + " arm target(s)";
    }
    if (!error.empty()) {
      std::fprintf(stderr, "hrik_target_sender: %s line %d: %s (expected 't' then per arm 'x y z qw qx qy qz' or '-')\n",
                   path.c_str(), n, error.c_str());
      return false;
    }
    t.active = arms.active;
    t.pose = arms.pose;
    out->push_back(t);
  }
  return true;
}

const char* kUsage =
    "usage: hrik_target_sender [--mode tray|random|replay] [--file F] [--model M] [--rate HZ]\n"
    "       [--count N] [--duration S] [--step RAD] [--seed S] [--lcm-url URL] [--channel NAME]\n"
    "  --mode      tray (default), random or replay (needs --file)\n"
    "  --file      replay file: per line 't' (seconds from the start) then per arm 'x y z qw qx qy qz' or '-'\n"
    "  --model     robot sidecar YAML (default: the shipped justin)\n"
    "  --rate      targets per second (default 100; replay: the file's times)\n"
    "  --count     stop after N targets (default: no limit)\n"
    "  --duration  stop after S seconds (default: no limit)\n"
    "  --step      random mode: radians per joint per target (default 0.02)\n"
    "  --seed      random mode's seed (default 1)\n"
    "  --first-seq first target's seq (default 1: a new stream)\n"
    "  --lcm-url   LCM provider (default: this machine only)\n"
    "  --channel   targets channel (default HRIK_TCP_TARGETS)\n"
    "  --clock-offset-file F  for tests: microseconds added to CLOCK_REALTIME, read from F before each target\n";

void parseOptions(int argc, char** argv, Options& o) {
  tools::Options p("hrik_target_sender", kUsage);
  p.custom("--mode", [&o](const std::string& v, std::string* error) {
    if (v != "tray" && v != "random" && v != "replay") return *error = "one of tray, random, replay", false;
    o.mode = v;
    return true;
  });
  p.text("--file", &o.file);
  p.text("--model", &o.model);
  p.number("--rate", &o.rate, 0.001, 1e6);
  p.integer("--count", &o.count, 0, INT64_MAX);
  p.number("--duration", &o.duration, 0, 1e9);
  p.number("--step", &o.step, 0, 10);
  p.unsignedInteger("--seed", &o.seed);
  p.integer("--first-seq", &o.first_seq, INT64_MIN + 1, INT64_MAX - 1);
  p.text("--lcm-url", &o.url);
  p.text("--channel", &o.channel);
  p.text("--clock-offset-file", &o.clock_offset_file);
  p.parse(argc, argv);
  if (o.mode == "replay" && o.file.empty()) p.fail("--mode replay needs --file");
  if (o.mode != "replay" && !o.file.empty()) p.fail("--file applies to --mode replay only");
}

}  // namespace

int run(int argc, char** argv) {
  Options o;
  parseOptions(argc, argv, o);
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
  std::int64_t sent = 0;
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
    if (!o.clock_offset_file.empty()) readRealtimeOffsetFile(o.clock_offset_file.c_str());
    encodeTargets(m, target.pose.data(), target.active.data(), o.first_seq + sent++, realtimeUs(), msg);
    lcm.publish(o.channel, &msg);
  }
  std::fprintf(stderr, "hrik_target_sender: sent %lld targets on %s\n", static_cast<long long>(sent), o.channel.c_str());
  return 0;
}

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_target_sender", argc, argv, run); }
