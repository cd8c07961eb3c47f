// hrikd: the real-time IK daemon. Receives TCP targets over LCM, solves them
// in a 100 Hz IK task inside a 1 kHz loop, publishes joint commands and
// latency statistics. --demo adds the built-in target stream (the tray held
// while the base drives a circle), published over LCM like any sender. Paths
// known ahead (tcp_path_t) are planned in a thread of their own, at normal
// scheduling, and played by the IK task.
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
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
#include "hrik_rt/path_planning.h"
#include "hrik_rt/target_message.h"
#include "hrik/loader/model_loader.h"
#include "hrik/loader/solver_config.h"
#include "main_guard.h"
#include "model_dir.h"
#include "options.h"

namespace {

using namespace hrik;
using namespace hrik::rt;

std::atomic<bool> g_stop{false};
std::atomic<bool> g_thread_failed{false};
extern "C" void onSignal(int) { g_stop.store(true); }

// A helper thread's body: what it throws is reported and shuts the daemon
// down as SIGTERM would (latency table printed), with exit code 2, instead
// of std::terminate.
template <class Body>
void guardedThread(const char* name, Body body) {
  try {
    body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hrikd: %s: error: %s; stopping\n", name, e.what());
    g_thread_failed = true;
    g_stop = true;
  } catch (...) {
    std::fprintf(stderr, "hrikd: %s: an unknown exception; stopping\n", name);
    g_thread_failed = true;
    g_stop = true;
  }
}

struct Options {
  std::string model = tools::shippedModelDir() + "/justin.yaml";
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
  int receive_buffer_bytes = kDefaultReceiveBufferBytes;
  std::string clock_offset_file;  // tests only: CLOCK_REALTIME steps, read every 20 ms
  double path_seconds = 20;       // capacity of a path known ahead, at the IK rate; 0: no paths
};

std::string usage() {
  return std::string(
             "usage: hrikd [options]\n"
             "  --options-file FILE   these options from FILE, one a line as `name = value` (or `name` for a\n"
             "                        flag), without the dashes; the command line overrides it (docs/deployment.md)\n"
             "  --model FILE          robot sidecar YAML (default: the shipped justin)\n"
             "  --lcm-url URL         LCM provider (default ") +
         kDefaultLcmUrl +
         ": this machine only)\n"
         "  --demo                publish the built-in tray demo target stream\n"
         "  --demo-rate HZ        demo target rate (default 100)\n"
         "  --duration S          stop after S seconds (default: run until SIGINT/SIGTERM)\n"
         "  --print-period S      status line every S seconds (default 1, 0: none)\n"
         "  --loop-hz N           loop rate (default 1000)\n"
         "  --ik-divider N        IK every N loop cycles (default 10: 100 Hz)\n"
         "  --ik-lead-us US       IK starts this long before its loop cycle (default 500)\n"
         "  --ik-warmup-us US     and wakes this much earlier for a warm-up solve, 0 = none (default 300)\n"
         "  --ik-deadline-us US   every solve stops searching US after its IK cycle's start (default 2000;\n"
         "                        at most the IK period minus the warm-up)\n"
         "  --on-reconfiguration hold|move   no solution within one IK period's step of the last goal:\n"
         "                        hold the last goal (default) or move to the new one, flagged\n"
         "  --hold-seconds S      hold: a target in step with the held goal resumes tracking; after S\n"
         "                        (default 0.5; 0: at once) a solution found is moved to, flagged\n"
         "  --hold-end nearest|roomiest   where a hold moves to: the nearest solution found, or the\n"
         "                        acquisition's where it has more room to the joint limits (default roomiest)\n"
         "  --follow-steps N      a reconfiguration within N step bounds of the last goal is a near miss:\n"
         "                        followed (slowed to the velocity limits), flagged, not held or moved to\n"
         "                        (1 to 2, default 2; 1: none is)\n"
         "  --watchdog-ms MS      brake to rest and hold after MS without targets (default 200)\n"
         "  --stale-ms MS         reject targets older than MS (sender utime, default 100)\n"
         "  --loop-priority P     SCHED_FIFO priority of the loop (default 80, 0: normal)\n"
         "  --ik-priority P       SCHED_FIFO priority of the IK task (default 70, 0: normal)\n"
         "  --loop-cpu N, --ik-cpu N   pin the threads (default: not pinned)\n"
         "  --loop-spin-us US, --ik-spin-us US   poll the clock this long before each deadline\n"
         "                        (default 200: late timer wake-ups on virtual machines; 0: sleep only)\n"
         "  --lcm-priority P, --lcm-cpu N   the LCM I/O thread (default: normal scheduling, not pinned)\n"
         "  --receive-buffer-kb KB  kernel receive buffer of the LCM socket (default 16384: a burst of\n"
         "                        10,000 targets; 0: the system's default)\n"
         "  --path-seconds S      longest path known ahead (tcp_path_t) the daemon plans and plays, in\n"
         "                        seconds at the IK rate (default 20: 2001 targets; at most 60 at 100 Hz;\n"
         "                        the planner's storage is about 90 KB a target; 0: the path channel is not read)\n"
         "  --no-mlock            do not lock memory\n"
         "  --config FILE         solver configuration (docs/solver_config.md; default: built-in defaults)\n"
         "  --targets-channel, --path-channel, --joint-state-channel, --command-channel, --stats-channel NAME\n"
         "  --clock-offset-file F for tests: microseconds added to CLOCK_REALTIME, read from F every 20 ms\n";
}

void parse(int argc, char** argv, Options& o) {
  tools::Options p("hrikd", usage());
  // Durations given in ms or us, kept in ns.
  const auto duration = [&p](const char* name, std::int64_t* out, double unit_ns, double lo, double hi) {
    p.custom(name, [=](const std::string& v, std::string* error) {
      double d;
      if (!tools::parseNumber(v, &d) || !(d >= lo && d <= hi)) {
        char range[96];
        std::snprintf(range, sizeof range, "a number in [%.10g, %.10g]", lo, hi);
        *error = range;
        return false;
      }
      *out = static_cast<std::int64_t>(d * unit_ns);
      return true;
    });
  };
  p.optionsFile("--options-file");
  p.text("--model", &o.model);
  p.text("--lcm-url", &o.url);
  p.flag("--demo", &o.demo);
  p.number("--demo-rate", &o.demo_rate_hz, 0.1, 10000);
  p.number("--duration", &o.duration_s, 0, 1e7);
  p.number("--print-period", &o.print_period_s, 0, 1e6);
  p.integer("--loop-hz", &o.runtime.loop_hz, 1, 20000);
  p.integer("--ik-divider", &o.runtime.ik_divider, 1, 1000);
  duration("--ik-lead-us", &o.runtime.ik_lead_ns, 1e3, 0, 1e6);
  duration("--ik-warmup-us", &o.runtime.ik_warmup_ns, 1e3, 0, 5e3);
  duration("--ik-deadline-us", &o.runtime.ik_deadline_ns, 1e3, 0, 1e6);
  p.custom("--on-reconfiguration", [&o](const std::string& v, std::string* error) {
    if (reconfigurationPolicyFromName(v.c_str(), &o.runtime.on_reconfiguration)) return true;
    *error = "hold or move";
    return false;
  });
  duration("--hold-seconds", &o.runtime.hold_ns, 1e9, 0, 1e6);
  p.custom("--hold-end", [&o](const std::string& v, std::string* error) {
    if (holdEndFromName(v.c_str(), &o.runtime.hold_end)) return true;
    *error = "nearest or roomiest";
    return false;
  });
  p.number("--follow-steps", &o.runtime.follow_steps, 1, hrik::rt::kMaxFollowSteps);
  duration("--watchdog-ms", &o.runtime.watchdog_ns, 1e6, 1, 1e6);
  p.custom("--stale-ms", [&o](const std::string& v, std::string* error) {
    double d;
    if (!tools::parseNumber(v, &d) || !(d >= 1 && d <= 1e6)) return *error = "a number in [1, 1000000]", false;
    o.checks.max_age_us = static_cast<std::int64_t>(d * 1e3);
    return true;
  });
  p.integer("--loop-priority", &o.runtime.loop_thread.priority, 0, 99);
  p.integer("--ik-priority", &o.runtime.ik_thread.priority, 0, 99);
  p.integer("--loop-cpu", &o.runtime.loop_thread.cpu, 0, 1023);
  p.integer("--ik-cpu", &o.runtime.ik_thread.cpu, 0, 1023);
  duration("--loop-spin-us", &o.runtime.loop_thread.spin_ns, 1e3, 0, 1000);
  duration("--ik-spin-us", &o.runtime.ik_thread.spin_ns, 1e3, 0, 10000);
  p.integer("--lcm-priority", &o.lcm_thread.priority, 0, 99);
  p.integer("--lcm-cpu", &o.lcm_thread.cpu, 0, 1023);
  p.custom("--receive-buffer-kb", [&o](const std::string& v, std::string* error) {
    std::int64_t kb;
    if (!tools::parseInteger(v, &kb) || kb < 0 || kb > 1024 * 1024) return *error = "a whole number in [0, 1048576]", false;
    o.receive_buffer_bytes = static_cast<int>(kb * 1024);
    return true;
  });
  bool no_mlock = false;
  p.flag("--no-mlock", &no_mlock);
  p.text("--config", &o.config);
  p.text("--clock-offset-file", &o.clock_offset_file);
  p.text("--targets-channel", &o.channels.targets);
  p.text("--path-channel", &o.channels.path);
  p.number("--path-seconds", &o.path_seconds, 0, 60);
  p.text("--joint-state-channel", &o.channels.joint_state);
  p.text("--command-channel", &o.channels.command);
  p.text("--stats-channel", &o.channels.stats);
  p.parse(argc, argv);
  if (const std::string problem = channelsProblem(o.channels); !problem.empty()) p.fail(problem);
  if (no_mlock) o.runtime.lock_memory = false;
  // The solve must end before the next IK cycle's warm-up.
  const std::int64_t ik_period_ns = 1000000000LL / o.runtime.loop_hz * o.runtime.ik_divider;
  const std::int64_t room_ns = ik_period_ns - std::min(o.runtime.ik_warmup_ns, ik_period_ns / 2);
  if (o.runtime.ik_deadline_ns > room_ns)
    p.fail("--ik-deadline-us " + std::to_string(o.runtime.ik_deadline_ns / 1000) +
           ": must be at most the IK period minus the warm-up (" + std::to_string(room_ns / 1000) + " us)");
  // An answer reaches the loop up to an IK period (waiting for its cycle),
  // the deadline and a loop period after its target: a shorter watchdog would
  // refuse answers to a live stream as late.
  const std::int64_t answer_delay_ns = ik_period_ns + o.runtime.ik_deadline_ns + 1000000000LL / o.runtime.loop_hz;
  if (o.runtime.watchdog_ns <= answer_delay_ns)
    p.fail("--watchdog-ms " + std::to_string(o.runtime.watchdog_ns / 1000000) +
           ": must be more than an answer's longest delay, the IK period plus the IK deadline plus a loop period (" +
           std::to_string(answer_delay_ns / 1000000) + " ms)");
  // S seconds of path: a target at each end, one every IK period between.
  o.runtime.path_capacity =
      o.path_seconds > 0 ? static_cast<int>(std::floor(o.path_seconds * 1e9 / ik_period_ns + 1e-9)) + 1 : 0;
  if (o.runtime.path_capacity > kMaxPathTargets)
    p.fail("--path-seconds: at most " + std::to_string(kMaxPathTargets) + " targets at the IK rate (" +
           std::to_string(kMaxPathTargets * ik_period_ns / 1000000000LL) + " s at this one)");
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

int run(int argc, char** argv) {
  Options o;
  parse(argc, argv, o);
  if (!o.clock_offset_file.empty()) readRealtimeOffsetFile(o.clock_offset_file.c_str());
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
  if (model->num_arms == 0) {
    std::fprintf(stderr, "hrikd: %s: arms: the model has no arm, nothing to solve\n", o.model.c_str());
    return 2;
  }
  const TrayDemo demo(*model);
  Runtime runtime(*model, settings, o.runtime, demo.home().data());
  if (!runtime.solverValid()) {
    std::fprintf(stderr, "hrikd: %s: the solver does not cover this model (too many variables)\n", o.model.c_str());
    return 2;
  }
  if (!runtime.valid()) {
    // The start clamped as the interpolator clamps it (variable limits
    // included): the joint still outside is a passive one its coupling puts
    // there, or one whose variable limit leaves no room.
    const JointVector<double>& start = runtime.interpolator().position();
    std::string which = "a joint";
    for (int j = 0; j < model->num_joints; ++j) {
      const Joint& joint = model->joints[j];
      const JointRange r = jointLimits(*model, j, start.data());
      if (start[j] >= r.lower && start[j] <= r.upper) continue;
      const bool variable = r.lower != joint.lower || r.upper != joint.upper;
      char text[320];
      std::snprintf(text, sizeof text, "joint '%s' at %g, outside [%g, %g]: %s", joint.name.c_str(), start[j], r.lower,
                    r.upper,
                    joint.passive ? "a passive joint, where its coupling puts it"
                    : variable    ? "its variable limit there leaves no room"
                                  : "its limits");
      which = text;
      break;
    }
    std::fprintf(stderr, "hrikd: %s: the start configuration breaks a joint limit even clamped (%s)\n",
                 o.model.c_str(), which.c_str());
    return 2;
  }
  // The planner's storage is made here, before the memory is locked.
  std::unique_ptr<PathPlanning> paths;
  if (runtime.pathCapacity() > 0) paths = std::make_unique<PathPlanning>(runtime);
  LcmBridge bridge(runtime, o.url, o.channels, o.checks, o.receive_buffer_bytes, paths.get());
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
  std::printf("hrikd: IK deadline %.0f us after each cycle's start, on reconfiguration: %s", runtime.ikDeadlineNs() * 1e-3,
              toString(o.runtime.on_reconfiguration));
  if (o.runtime.on_reconfiguration == ReconfigurationPolicy::kHold)
    std::printf(" for %g s, then acquire", o.runtime.hold_ns * 1e-9);
  std::printf("\n");
  if (paths)
    std::printf("hrikd: paths on %s, up to %d targets (%g s)\n", o.channels.path.c_str(), paths->capacity(),
                (paths->capacity() - 1) * runtime.ikPeriodNs() * 1e-9);
  std::vector<std::string> report;
  runtime.start(&report);
  for (const std::string& line : report) std::printf("hrikd: %s\n", line.c_str());
  std::printf("hrikd: %s\n", bridge.socketReport().c_str());
  std::fflush(stdout);

  std::thread demo_thread;
  if (o.demo) demo_thread = std::thread([&] { guardedThread("demo", [&] { runDemo(*model, o); }); });
  std::atomic<bool> bridge_stop{false};
  // The LCM thread may run at a (lower) SCHED_FIFO priority too: it only
  // shortens transport latency; it stays out of the real-time guarantees.
  std::string lcm_report;
  std::atomic<bool> lcm_ready{false};
  std::thread bridge_thread([&] {
    bool fifo = false;
    lcm_report = applyThreadSetup("hrik-lcm", o.lcm_thread, &fifo);
    lcm_ready = true;
    guardedThread("LCM thread", [&] { bridge.run(bridge_stop, 1000000000); });
  });
  while (!lcm_ready) sleepUntil(monotonicNs() + 1000000);
  std::atomic<bool> planning_stop{false}, planning_done{false};
  std::thread planning_thread;
  if (paths)
    planning_thread = std::thread([&] {
      // Below the LCM thread: planning takes seconds and must not delay the I/O.
      setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
      guardedThread("path planning", [&] { paths->run(planning_stop); });
      planning_done = true;
    });
  std::printf("hrikd: %s\n", lcm_report.c_str());
  std::fflush(stdout);

  const std::int64_t start = monotonicNs();
  std::int64_t next_print = start + static_cast<std::int64_t>(o.print_period_s * 1e9);
  while (!g_stop.load()) {
    sleepUntil(monotonicNs() + 20000000);
    if (!o.clock_offset_file.empty()) readRealtimeOffsetFile(o.clock_offset_file.c_str());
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
  planning_stop.store(true);
  hrik_lcm::rt_stats_t s;
  fillStats(runtime, monotonicNs() - start, s);
  std::printf("\n%s", latencyTable(s).c_str());
  if (planning_thread.joinable()) {
    // A plan in progress cannot be interrupted (it may take a minute): the
    // process ends without waiting for it, its path abandoned.
    while (!planning_done.load()) {
      if (paths->busy()) {
        std::printf("hrikd: a path being planned was abandoned\n");
        std::fflush(stdout);
        std::fflush(stderr);
        std::_Exit(g_thread_failed.load() ? 2 : 0);
      }
      sleepUntil(monotonicNs() + 1000000);
    }
    planning_thread.join();
  }
  return g_thread_failed.load() ? 2 : 0;
}

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrikd", argc, argv, run); }
