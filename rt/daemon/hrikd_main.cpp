// hrikd: the real-time IK daemon. Receives TCP targets over LCM, solves them
// in a 100 Hz IK task inside a 1 kHz loop, publishes joint commands and
// latency statistics. --demo adds the built-in target stream (the tray held
// while the base drives a circle), published over LCM like any sender.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "hrik/model/model.h"
#include "hrik_lcm/rt_stats_t.hpp"
#include "hrik_lcm/tcp_targets_t.hpp"
#include "hrik_rt/clock.h"
#include "hrik_rt/demo_targets.h"
#include "hrik_rt/latency_table.h"
#include "hrik_rt/lcm_bridge.h"
#include "hrik_rt/target_message.h"
#include "hrik/loader/model_loader.h"
#include "hrik/loader/solver_config.h"

namespace {

using namespace hrik;
using namespace hrik::rt;

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) { g_stop.store(true); }

struct Options {
  std::string model = std::string(HRIK_MODEL_DIR) + "/justin.yaml";
  std::string url = kDefaultLcmUrl;
  Channels channels;
  RuntimeOptions runtime;
  std::string config;            // solver configuration (YAML); empty: the defaults
  TargetChecks checks;
  bool demo = false;
  double duration_s = 0;         // 0: until SIGINT/SIGTERM
  double print_period_s = 1.0;   // status line; 0: none
  double demo_rate_hz = 100;
  ThreadSetup lcm_thread{0, -1, 0};  // the LCM I/O thread: normal scheduling by default
};

void usage(FILE* f) {
  std::fprintf(f,
               "usage: hrikd [options]\n"
               "  --model FILE          robot sidecar YAML (default: the shipped justin)\n"
               "  --lcm-url URL         LCM provider (default %s: this machine only)\n"
               "  --demo                publish the built-in tray demo target stream\n"
               "  --demo-rate HZ        demo target rate (default 100)\n"
               "  --duration S          stop after S seconds (default: run until SIGINT/SIGTERM)\n"
               "  --print-period S      status line every S seconds (default 1, 0: none)\n"
               "  --loop-hz N           loop rate (default 1000)\n"
               "  --ik-divider N        IK every N loop cycles (default 10: 100 Hz)\n"
               "  --ik-lead-us US       IK starts this long before its loop cycle (default 500)\n"
               "  --ik-warmup-us US     and wakes this much earlier for a warm-up solve, 0 = none (default 300)\n"
               "  --watchdog-ms MS      hold the command after MS without targets (default 200)\n"
               "  --stale-ms MS         reject targets older than MS (sender utime, default 100)\n"
               "  --loop-priority P     SCHED_FIFO priority of the loop (default 80, 0: normal)\n"
               "  --ik-priority P       SCHED_FIFO priority of the IK task (default 70, 0: normal)\n"
               "  --loop-cpu N, --ik-cpu N   pin the threads (default: not pinned)\n"
               "  --loop-spin-us US, --ik-spin-us US   poll the clock this long before each deadline\n"
               "                        (default 200: late timer wake-ups on virtual machines; 0: sleep only)\n"
               "  --lcm-priority P, --lcm-cpu N   the LCM I/O thread (default: normal scheduling, not pinned)\n"
               "  --no-mlock            do not lock memory\n"
               "  --config FILE         solver configuration (docs/solver_config.md; default: built-in defaults)\n"
               "  --targets-channel, --joint-state-channel, --command-channel, --stats-channel NAME\n",
               kDefaultLcmUrl);
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hrikd: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    // A number in [lo, hi]; anything else is a start-up error naming the option.
    auto number = [&](const char* name, double lo = 0.0, double hi = 1e9) {
      const char* v = value(name);
      char* end = nullptr;
      const double d = std::strtod(v, &end);
      if (end == v || *end != '\0' || !(d >= lo && d <= hi)) {
        std::fprintf(stderr, "hrikd: %s: '%s' is not a number in [%g, %g]\n", name, v, lo, hi);
        std::exit(2);
      }
      return d;
    };
    if (a == "--help" || a == "-h") {
      usage(stdout);
      std::exit(0);
    } else if (a == "--model") o.model = value("--model");
    else if (a == "--lcm-url") o.url = value("--lcm-url");
    else if (a == "--demo") o.demo = true;
    else if (a == "--demo-rate") o.demo_rate_hz = number("--demo-rate", 0.1, 10000);
    else if (a == "--duration") o.duration_s = number("--duration", 0, 1e7);
    else if (a == "--print-period") o.print_period_s = number("--print-period", 0, 1e6);
    else if (a == "--loop-hz") o.runtime.loop_hz = static_cast<int>(number("--loop-hz", 1, 20000));
    else if (a == "--ik-divider") o.runtime.ik_divider = static_cast<int>(number("--ik-divider", 1, 1000));
    else if (a == "--ik-lead-us") o.runtime.ik_lead_ns = static_cast<std::int64_t>(number("--ik-lead-us", 0, 1e6) * 1e3);
    else if (a == "--ik-warmup-us") o.runtime.ik_warmup_ns = static_cast<std::int64_t>(number("--ik-warmup-us", 0, 5e3) * 1e3);
    else if (a == "--watchdog-ms") o.runtime.watchdog_ns = static_cast<std::int64_t>(number("--watchdog-ms", 1, 1e6) * 1e6);
    else if (a == "--stale-ms") o.checks.max_age_us = static_cast<std::int64_t>(number("--stale-ms", 1, 1e6) * 1e3);
    else if (a == "--loop-priority") o.runtime.loop_thread.priority = static_cast<int>(number("--loop-priority", 0, 99));
    else if (a == "--ik-priority") o.runtime.ik_thread.priority = static_cast<int>(number("--ik-priority", 0, 99));
    else if (a == "--loop-cpu") o.runtime.loop_thread.cpu = static_cast<int>(number("--loop-cpu", 0, 1023));
    else if (a == "--ik-cpu") o.runtime.ik_thread.cpu = static_cast<int>(number("--ik-cpu", 0, 1023));
    else if (a == "--loop-spin-us") o.runtime.loop_thread.spin_ns = static_cast<std::int64_t>(number("--loop-spin-us", 0, 1000) * 1e3);
    else if (a == "--ik-spin-us") o.runtime.ik_thread.spin_ns = static_cast<std::int64_t>(number("--ik-spin-us", 0, 10000) * 1e3);
    else if (a == "--lcm-priority") o.lcm_thread.priority = static_cast<int>(number("--lcm-priority", 0, 99));
    else if (a == "--lcm-cpu") o.lcm_thread.cpu = static_cast<int>(number("--lcm-cpu", 0, 1023));
    else if (a == "--no-mlock") o.runtime.lock_memory = false;
    else if (a == "--config") o.config = value("--config");
    else if (a == "--targets-channel") o.channels.targets = value("--targets-channel");
    else if (a == "--joint-state-channel") o.channels.joint_state = value("--joint-state-channel");
    else if (a == "--command-channel") o.channels.command = value("--command-channel");
    else if (a == "--stats-channel") o.channels.stats = value("--stats-channel");
    else {
      std::fprintf(stderr, "hrikd: unknown option '%s' (--help lists them)\n", a.c_str());
      return false;
    }
  }
  return true;
}

// The built-in demo sender: a thread with its own LCM instance, so the
// targets take the same path as any other sender's.
void runDemo(const Model& model, const Options& o) {
  lcm::LCM lcm(o.url);
  if (!lcm.good()) return;
  const TrayDemo demo(model);
  hrik_lcm::tcp_targets_t msg;
  const std::int64_t period = static_cast<std::int64_t>(1e9 / o.demo_rate_hz);
  const std::int64_t t0 = monotonicNs();
  std::int64_t deadline = t0;
  for (std::int64_t seq = 1; !g_stop.load(); ++seq) {
    sleepUntil(deadline);
    Pose<double> targets[kMaxArms];
    demo.targetsAt((deadline - t0) * 1e-9, targets);
    encodeTargets(model, targets, nullptr, seq, realtimeUs(), msg);
    lcm.publish(o.channels.targets, &msg);
    deadline += period;
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) return 2;
  LoadError error;
  const std::unique_ptr<Model> model = loadModel(o.model, &error);
  if (!model) {
    std::fprintf(stderr, "hrikd: %s\n", error.what().c_str());
    return 2;
  }
  SolverSettings settings;
  if (!o.config.empty()) {
    SolverConfig config;
    if (!loadSolverConfig(o.config, &config, &error) || !toSolverSettings(config, *model, &settings, &error)) {
      std::fprintf(stderr, "hrikd: %s\n", error.what().c_str());
      return 2;
    }
  }
  const TrayDemo demo(*model);
  Runtime runtime(*model, settings, o.runtime, demo.home().data());
  if (!runtime.solverValid()) {
    std::fprintf(stderr, "hrikd: %s: the solver does not cover this model (too many variables)\n", o.model.c_str());
    return 2;
  }
  if (!runtime.valid()) {
    std::fprintf(stderr, "hrikd: %s: the start configuration breaks a joint limit even clamped (a passive joint)\n",
                 o.model.c_str());
    return 2;
  }
  LcmBridge bridge(runtime, o.url, o.channels, o.checks);
  if (!bridge.good()) {
    std::fprintf(stderr, "hrikd: LCM: cannot open '%s' (is there a multicast route? see docs/runtime.md)\n",
                 o.url.c_str());
    return 2;
  }
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  std::printf("hrikd: model %s (%d joints, %d arms), solver %s, LCM %s\n", o.model.c_str(), model->num_joints,
              model->num_arms, toString(settings.variant), o.url.c_str());
  std::printf("hrikd: loop %d Hz, IK every %d cycles, channels %s -> %s, stats on %s\n", o.runtime.loop_hz,
              o.runtime.ik_divider, o.channels.targets.c_str(), o.channels.command.c_str(), o.channels.stats.c_str());
  std::vector<std::string> report;
  runtime.start(&report);
  for (const std::string& line : report) std::printf("hrikd: %s\n", line.c_str());
  std::fflush(stdout);

  std::thread demo_thread;
  if (o.demo) demo_thread = std::thread([&] { runDemo(*model, o); });
  std::atomic<bool> bridge_stop{false};
  // The LCM thread may run at a (lower) SCHED_FIFO priority too: it only
  // shortens transport latency; it stays out of the real-time guarantees.
  std::string lcm_report;
  std::atomic<bool> lcm_ready{false};
  std::thread bridge_thread([&] {
    bool fifo = false;
    lcm_report = applyThreadSetup("hrik-lcm", o.lcm_thread, &fifo);
    lcm_ready = true;
    bridge.run(bridge_stop, 1000000000);
  });
  while (!lcm_ready) sleepUntil(monotonicNs() + 1000000);
  std::printf("hrikd: %s\n", lcm_report.c_str());
  std::fflush(stdout);

  const std::int64_t start = monotonicNs();
  std::int64_t next_print = start + static_cast<std::int64_t>(o.print_period_s * 1e9);
  while (!g_stop.load()) {
    sleepUntil(monotonicNs() + 20000000);
    const std::int64_t now = monotonicNs();
    if (o.duration_s > 0 && now - start >= static_cast<std::int64_t>(o.duration_s * 1e9)) g_stop.store(true);
    if (o.print_period_s > 0 && now >= next_print) {
      hrik_lcm::rt_stats_t s;
      fillStats(runtime, now - start, s);
      std::printf("%s\n", statusLine(s).c_str());
      std::fflush(stdout);
      next_print += static_cast<std::int64_t>(o.print_period_s * 1e9);
    }
  }
  if (demo_thread.joinable()) demo_thread.join();
  runtime.stop();
  bridge_stop.store(true);
  bridge_thread.join();
  hrik_lcm::rt_stats_t s;
  fillStats(runtime, monotonicNs() - start, s);
  std::printf("\n%s", latencyTable(s).c_str());
  return 0;
}
