// hrik_batch: solves a file of TCP targets, one per line, and writes one
// result line per target (docs/batch.md). With --make-targets it writes
// reachable targets instead (forward kinematics of random valid
// configurations), so there is always input to try.
// Exit codes: 0 every line solved, 1 a line failed or was malformed,
// 2 start-up errors (options, model or config file, unreadable files).
#include <sys/stat.h>

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "hrik/loader/model_loader.h"
#include "hrik/loader/solver_config.h"
#include "hrik/solve/solver.h"
#include "hrik/workloads/configurations.h"
#include "main_guard.h"
#include "options.h"
#include "parallel_for.h"
#include "target_line.h"
#include "batch_plan.h"
#include "hrik/loader/text_file.h"

namespace {

using namespace hrik;

const char* kUsage =
    "usage: hrik_batch --model MODEL.yaml [--config SOLVER.yaml] [--in FILE|-] [--out FILE|-] [--threads N]\n"
    "                  [--no-times]\n"
    "       hrik_batch --model MODEL.yaml --make-targets N [--seed S] [--init-noise RAD] [--out FILE|-]\n"
    "       hrik_batch --model MODEL.yaml --plan | --plan-arm ARM [--config SOLVER.yaml] [--in FILE|-] [--out FILE|-]\n"
    "       hrik_batch --model MODEL.yaml --make-path SECONDS [--plan | --plan-arm ARM] [--seed S] [--out FILE|-]\n"
    "  --model         robot sidecar (YAML) to load (required)\n"
    "  --config        solver configuration (default: the built-in defaults, as in models/solver.yaml)\n"
    "  --in            targets, one per line (default -: standard input)\n"
    "  --out           results (default -: standard output)\n"
    "  --threads       solve on N threads, one solver each (default: every core); the results, their\n"
    "                  order and the messages are the same for any N, except the measured times\n"
    "  --no-times      write nan for the solve times: then the whole output is the same for any N\n"
    "  --make-targets  write N reachable targets instead of solving (FK of random valid configurations)\n"
    "  --seed          seed of --make-targets (default 1)\n"
    "  --init-noise    with --make-targets: also write 'init', the generating configuration plus\n"
    "                  uniform noise in [-RAD, RAD] per active joint (as the experiment's guesses)\n"
    "  --plan          plan the whole robot along the targets as one path, one target per 10 ms,\n"
    "                  instead of solving each: every arm's pose on every line, the fewest steps\n"
    "                  beyond the step bound (status reconfiguration), 'init' only on the first\n"
    "                  line (the start; without, the plan starts where it suits the path); at\n"
    "                  most 20000 targets; not a real-time step (docs/batch.md)\n"
    "  --plan-arm      the same for this arm (name) alone: the other arms '-' and held\n"
    "  --make-path     write a tame path of SECONDS: every joint moving (--plan), or the arm's\n"
    "                  alone (--plan-arm, or the model's only arm), the other joints held; its\n"
    "                  first configuration as the first 'init'\n"
    "\n"
    "Input line: per arm, in the model's arm order, either 'x y z qw qx qy qz' (position in metres\n"
    "in the root frame, unit quaternion to 1e-6) or '-' for an inactive arm (it holds its joints);\n"
    "then optionally 'init' and one value per joint (all joints in model order, passive included)\n"
    "as the initial configuration. Without 'init' the solve starts from the middle of every active\n"
    "joint's limits (0 for unlimited joints), passive joints coupled. '#' starts a comment; blank\n"
    "lines are skipped.\n"
    "Output line: input line number, status (solved, no-valid-solution, out-of-reach,\n"
    "invalid-input, malformed), iterations, restarts, solve time in microseconds, TCP position error\n"
    "(m) and rotation error (rad), then every joint value (%.17g). Malformed lines are reported on\n"
    "standard error with the file and line, get a 'malformed' line with nan values, and the batch\n"
    "goes on.\n"
    "Exit codes: 0 every line solved, 1 some line failed or was malformed, 2 start-up error.\n";

struct Options {
  std::string model, config, in = "-", out = "-";
  std::int64_t make_targets = -1;  // -1: solve
  std::uint64_t seed = 1;
  double init_noise = -1;  // radians; < 0: no 'init' written
  int threads = 0;         // 0: every core
  bool no_times = false;
  bool plan = false;       // plan the whole robot along the targets
  std::string plan_arm;    // non-empty: plan this arm along the targets
  double make_path = -1;   // seconds; < 0: no path written
};

[[noreturn]] void startupError(const std::string& message) {
  std::cerr << "hrik_batch: " << message << "\n";
  std::exit(2);
}

// Targets files may be far larger than a robot description.
constexpr std::int64_t kMaxTargetsFileBytes = std::int64_t{1} << 40;

Options parseOptions(int argc, char** argv) {
  Options o;
  tools::Options p("hrik_batch", kUsage);
  p.text("--model", &o.model);
  p.text("--config", &o.config);
  p.text("--in", &o.in);
  p.text("--out", &o.out);
  p.integer("--make-targets", &o.make_targets, 0, 100000000);
  p.unsignedInteger("--seed", &o.seed);
  p.number("--init-noise", &o.init_noise, 0.0, 10.0);
  p.integer("--threads", &o.threads, 1, 1024);
  p.flag("--no-times", &o.no_times);
  p.flag("--plan", &o.plan);
  p.text("--plan-arm", &o.plan_arm);
  // At most 20,000 targets are planned at once: 199 s at 100 Hz.
  p.number("--make-path", &o.make_path, 0.0, 199.0);
  p.parse(argc, argv);
  if (p.given("--plan-arm") && o.plan_arm.empty()) p.fail("--plan-arm: an arm's name");
  if (o.plan && p.given("--plan-arm")) p.fail("--plan plans every arm, --plan-arm one: give one of them");
  if (o.model.empty()) p.fail("--model is required");
  if (o.make_targets >= 0 && !o.config.empty()) p.fail("--config does not apply to --make-targets");
  if (o.make_targets >= 0 && o.in != "-") p.fail("--in does not apply to --make-targets");
  if (o.make_targets < 0 && o.init_noise >= 0) p.fail("--init-noise needs --make-targets");
  if (o.make_targets >= 0 && (o.threads > 0 || o.no_times)) p.fail("--threads and --no-times do not apply to --make-targets");
  if (o.make_path >= 0 && (o.make_targets >= 0 || !o.config.empty() || o.in != "-" || o.threads > 0 || o.no_times ||
                           o.init_noise >= 0))
    p.fail("--make-path takes only --plan or --plan-arm, --seed and --out");
  if ((o.plan || !o.plan_arm.empty()) && o.make_path < 0 && (o.make_targets >= 0 || o.threads > 0 || o.no_times))
    p.fail("a plan is one path on one thread: --make-targets, --threads and --no-times do not apply");
  return o;
}

// Standard output for "-", else the file (a start-up error if it cannot be created).
// Standard output for "-", else the file (a start-up error if it cannot be
// created, or if it is the input file: writing it would empty the input).
FILE* openOutput(const std::string& path, const std::string& in = "-") {
  if (path == "-") return stdout;
  struct stat a, b;
  if (in != "-" && ::stat(path.c_str(), &a) == 0 && ::stat(in.c_str(), &b) == 0 && a.st_dev == b.st_dev &&
      a.st_ino == b.st_ino)
    startupError(path + ": the output file is the input file");
  FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) startupError(path + ": cannot create the output file: " + std::strerror(errno));
  return f;
}

// Flushes or closes out; a start-up error naming the file if that fails.
void finishOutput(FILE* out, const std::string& path) {
  if ((out == stdout ? std::fflush(out) : std::fclose(out)) != 0) startupError(path + ": write error");
}

void printPose(FILE* out, const Pose<double>& p) {
  const Eigen::Quaterniond q(p.R);
  std::fprintf(out, " %.17g %.17g %.17g %.17g %.17g %.17g %.17g", p.p.x(), p.p.y(), p.p.z(), q.w(), q.x(), q.y(),
               q.z());
}

int makeTargets(const Model& m, const Options& o) {
  FILE* out = openOutput(o.out);
  std::mt19937_64 rng(o.seed);
  std::fprintf(out, "# hrik_batch --make-targets %lld --seed %" PRIu64 " for model %s\n# per arm:",
               static_cast<long long>(o.make_targets), o.seed, m.name.c_str());
  for (int a = 0; a < m.num_arms; ++a) std::fprintf(out, " %s: x y z qw qx qy qz", m.arms[a].name.c_str());
  if (o.init_noise >= 0) std::fprintf(out, " init (%d joints, +-%g rad from the target's own)", m.num_joints, o.init_noise);
  std::fprintf(out, "\n");
  LinkFrames<double> frames;
  for (std::int64_t n = 0; n < o.make_targets; ++n) {
    JointVector<double> q{};
    if (!workloads::validConfiguration(m, rng, 100000, &q))
      startupError("model '" + std::string(m.name.view()) + "': no configuration within the limits found");
    forwardKinematics(m, q.data(), frames.data());
    for (int a = 0; a < m.num_arms; ++a) printPose(out, frames[m.arms[a].tcp_link]);
    if (o.init_noise >= 0) {
      std::fprintf(out, " init");
      const JointVector<double> init = workloads::perturbedActiveJoints(m, q, o.init_noise, rng);
      for (int j = 0; j < m.num_joints; ++j) std::fprintf(out, " %.17g", init[j]);
    }
    std::fprintf(out, "\n");
  }
  finishOutput(out, o.out);
  return 0;
}

// Standard input for "-", else the checked file opened into `file` (a
// start-up error if it is not a readable regular file).
std::istream& openTargets(const Options& o, std::ifstream& file) {
  if (o.in == "-") return std::cin;
  LoadError error;
  if (!loader::checkInputFile(o.in, "targets file", kMaxTargetsFileBytes, &error)) startupError(error.what());
  file.open(o.in);
  if (!file) startupError(o.in + ": cannot open the targets file");
  return file;
}

SolverSettings settingsFor(const Model& m, const Options& o) {
  SolverConfig config;
  LoadError err;
  if (!o.config.empty() && !loadSolverConfig(o.config, &config, &err)) startupError(err.what());
  SolverSettings s;
  if (!toSolverSettings(config, m, &s, &err)) startupError(err.what());
  return s;
}

void printResult(FILE* out, long line, const char* status, const SolveResult* r, int num_joints, bool times) {
  if (r == nullptr) {  // malformed: the columns stay, filled with nan
    std::fprintf(out, "%ld %s 0 0 %s nan nan", line, status, times ? "0" : "nan");
    for (int j = 0; j < num_joints + 5; ++j) std::fprintf(out, " nan");  // joints, then the criteria
  } else {
    std::fprintf(out, "%ld %s %d %d", line, status, r->iterations, r->restarts);
    if (times) {
      std::fprintf(out, " %.3f", static_cast<double>(r->solve_time.count()) * 1e-3);
    } else {
      std::fprintf(out, " nan");
    }
    std::fprintf(out, " %.17g %.17g", r->report.position_error, r->report.rotation_error);
    for (int j = 0; j < num_joints; ++j) std::fprintf(out, " %.17g", r->q[j]);
    const CriteriaValues& c = r->criteria;
    std::fprintf(out, " %.6g %.6g %.6g %.6g %.6g", c.reach, c.elbow, c.limits, c.motion, c.singular);
  }
  std::fprintf(out, "\n");
}

// A chunk of input lines, solved in parallel and written in input order.
struct BatchLine {
  long line = 0;
  std::string text;
  std::string error;  // non-empty: malformed
  SolveResult result;
};
// Lines read before a chunk is solved: enough to keep every thread busy,
// bounded so a file of any size streams through fixed memory.
constexpr std::size_t kLinesPerThread = 256;

int solveAll(const Model& m, const Options& o) {
  const SolverSettings settings = settingsFor(m, o);
  const int threads = tools::workerCount(o.threads);
  // One solver per thread; each line is solved from its own initial
  // configuration without tracking, and a solve does not depend on the ones
  // before it, so the results do not depend on which thread solved a line.
  std::vector<std::unique_ptr<Solver>> solvers;
  for (int t = 0; t < threads; ++t) solvers.push_back(std::make_unique<Solver>(m, settings));
  const Solver& solver = *solvers.front();
  if (!solver.valid()) startupError("model '" + std::string(m.name.view()) + "': no solver covers this model");
  std::ifstream file;
  std::istream& in = openTargets(o, file);
  const std::string in_name = o.in == "-" ? "<stdin>" : o.in;
  FILE* out = openOutput(o.out, o.in);

  if (solver.singleArm()) {
    std::fprintf(out, "# hrik_batch: model %s, single-arm solver\n", m.name.c_str());
  } else {
    std::fprintf(out, "# hrik_batch: model %s, whole-body solver, variant %s\n", m.name.c_str(),
                 toString(solver.settings().variant));
  }
  std::fprintf(out, "# line status iterations restarts time_us position_error rotation_error");
  for (int j = 0; j < m.num_joints; ++j) std::fprintf(out, " %s", m.joints[j].name.c_str());
  std::fprintf(out, " reach c1_elbow c2_limits c3_c4_motion c5_singular\n");

  const JointVector<double> mid = workloads::midConfiguration(m);
  const auto solveLine = [&](int worker, BatchLine& b) {
    batch::TargetLine t;
    b.error.clear();
    if (!batch::parseTargetLine(m, b.text, &t, &b.error)) {
      if (b.error.empty()) b.error = "malformed";
      return;
    }
    std::array<const Pose<double>*, kMaxArms> targets{};
    for (int a = 0; a < m.num_arms; ++a) targets[a] = t.active[a] ? &t.target[a] : nullptr;
    b.result = solvers[static_cast<std::size_t>(worker)]->solve(targets.data(), t.has_init ? t.q_init.data() : mid.data());
  };

  bool all_solved = true;
  std::vector<BatchLine> chunk(kLinesPerThread * static_cast<std::size_t>(threads));
  std::size_t filled = 0;
  const auto flush = [&] {
    tools::parallelFor(threads, filled, [&](int worker, std::size_t i) { solveLine(worker, chunk[i]); });
    for (std::size_t i = 0; i < filled; ++i) {
      const BatchLine& b = chunk[i];
      if (!b.error.empty()) {
        std::cerr << "hrik_batch: " << in_name << " line " << b.line << ": " << b.error << "\n";
        printResult(out, b.line, "malformed", nullptr, m.num_joints, !o.no_times);
        all_solved = false;
      } else {
        printResult(out, b.line, toString(b.result.status), &b.result, m.num_joints, !o.no_times);
        all_solved = all_solved && b.result.status == SolveStatus::kSolved;
      }
    }
    filled = 0;
  };
  std::string text;
  for (long line = 1; std::getline(in, text); ++line) {
    if (batch::isBlankOrComment(text)) continue;
    chunk[filled].line = line;
    chunk[filled].text.swap(text);
    if (++filled == chunk.size()) flush();
  }
  flush();
  if (in.bad()) startupError(in_name + ": read error");
  if ((out == stdout ? std::fflush(out) : std::fclose(out)) != 0) startupError(o.out + ": write error");
  return all_solved ? 0 : 1;
}

}  // namespace

// The arm --plan-arm names (or, with none given, the model's only arm);
// -1 with --plan: the whole robot.
int plannedArm(const Model& m, const Options& o) {
  if (o.plan) return -1;
  if (o.plan_arm.empty()) {
    if (m.num_arms != 1) startupError("model '" + std::string(m.name.view()) + "' has several arms: name one with --plan-arm, or plan them all with --plan");
    return 0;
  }
  const int a = m.findArm(o.plan_arm);
  if (a < 0) startupError("--plan-arm: '" + o.plan_arm + "' is not an arm of model '" + std::string(m.name.view()) + "'");
  return a;
}

int planPath(const Model& m, const Options& o) {
  const int arm = plannedArm(m, o);
  const SolverSettings settings = settingsFor(m, o);
  std::ifstream file;
  std::istream& in = openTargets(o, file);
  const std::string in_name = o.in == "-" ? "<stdin>" : o.in;
  FILE* out = nullptr;
  // The output is created once the input is read and taken: a refused path
  // leaves an existing output file as it was.
  const int rc = batch::planPath(m, settings, arm, in, in_name, [&] { return out = openOutput(o.out, o.in); });
  if (in.bad()) startupError(in_name + ": read error");
  if (rc == 2) std::exit(2);
  finishOutput(out, o.out);
  return rc;
}

int makePath(const Model& m, const Options& o) {
  const int arm = plannedArm(m, o);
  FILE* out = openOutput(o.out);
  batch::makePath(m, arm, Continuity(), o.make_path, o.seed, out);
  finishOutput(out, o.out);
  return 0;
}

int run(int argc, char** argv) {
  const Options o = parseOptions(argc, argv);
  LoadError err;
  const std::unique_ptr<Model> model = loadModel(o.model, &err);
  if (!model) startupError(err.what());
  if (o.make_path >= 0) return makePath(*model, o);
  if (o.plan || !o.plan_arm.empty()) return planPath(*model, o);
  return o.make_targets >= 0 ? makeTargets(*model, o) : solveAll(*model, o);
}

int main(int argc, char** argv) { return hrik::tools::guardedMain("hrik_batch", argc, argv, run); }
