#include "experiment_options.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <type_traits>

#include "hrik/workloads/hard_targets.h"
#include "options.h"

namespace hrik::experiment {

namespace {

const char* kUsage =
    "usage: hrik_experiment [--model NAME|FILE.yaml] [--targets N] [--target-kind KIND] [--seed S] [--eps LIST]\n"
    "          [--n LIST]"
    " [--iterative-n LIST] [--iterative-restarts LIST] [--kdl-targets M] [--search-levels LIST] [--out DIR]\n"
    "          [--plots] [--quick]\n"
    "  LIST: comma-separated; --eps in degrees, 'none' = uniformly random guess\n"
    "  KIND: stretched-elbows, torso-near-limit, variable-limit, singular-wrists, singular-shoulders, uniform\n";

// A comma-separated list of non-negative numbers (whole ones for budgets),
// 'none' too where allowed.
template <class T>
bool parseList(const std::string& s, std::vector<T>* out, std::string* error, bool allow_none = false) {
  std::vector<T> v;
  for (const std::string& item : tools::splitList(s)) {
    if (allow_none && item == "none") {
      v.push_back(static_cast<T>(kNoGuess));
      continue;
    }
    double d;
    const bool whole = std::is_integral_v<T>;
    if (!tools::parseNumber(item, &d) || d < 0 || d > 1e9 || (whole && d != static_cast<double>(static_cast<long long>(d)))) {
      *error = std::string("a comma-separated list of non-negative ") + (whole ? "whole numbers" : "numbers") +
               (allow_none ? " or 'none'" : "");
      return false;
    }
    v.push_back(static_cast<T>(d));
  }
  *out = v;
  return true;
}

// A bare name (justin, lwr, iiwa14) means the shipped model of that name.
std::string modelPath(const std::string& s) {
  if (s.find('/') != std::string::npos || s.find(".yaml") != std::string::npos) return s;
  return std::string(HRIK_MODEL_DIR) + "/" + s + ".yaml";
}

}  // namespace

Options parseOptions(int argc, char** argv) {
  Options o;
  o.model_path = modelPath("justin");
  tools::Options p("hrik_experiment", kUsage);
  p.custom("--model", [&o](const std::string& v, std::string*) {
    o.model_path = modelPath(v);
    return true;
  });
  p.integer("--targets", &o.targets, 1, 100000000);
  p.custom("--target-kind", [&o](const std::string& v, std::string* error) {
    workloads::HardKind k;
    if (!workloads::hardKindFromName(v, &k) || k == workloads::HardKind::kOutOfReach)
      return *error = "a kind of reachable hard targets (see --help)", false;
    o.target_kind = v;
    return true;
  });
  p.custom("--seed", [&o](const std::string& v, std::string* error) {
    std::int64_t n;
    if (!tools::parseInteger(v, &n) || n < 0) return *error = "a non-negative whole number", false;
    o.seed = static_cast<unsigned long long>(n);
    return true;
  });
  p.custom("--eps", [&o](const std::string& v, std::string* e) { return parseList(v, &o.eps_deg, e, true); });
  p.custom("--n", [&o](const std::string& v, std::string* e) { return parseList(v, &o.n, e); });
  p.custom("--iterative-n", [&o](const std::string& v, std::string* e) { return parseList(v, &o.iterative_n, e); });
  p.custom("--iterative-restarts",
           [&o](const std::string& v, std::string* e) { return parseList(v, &o.iterative_restarts, e); });
  p.integer("--kdl-targets", &o.kdl_targets, -1, 100000000);
  p.custom("--search-levels", [&o](const std::string& v, std::string* e) { return parseList(v, &o.search_levels, e); });
  p.text("--out", &o.out_dir);
  p.flag("--plots", &o.plots);
  p.flag("--quick", &o.quick);
  p.parse(argc, argv);
  for (int n : o.n)
    if (n < 1) p.fail("--n: every budget must be at least 1");
  // Quick: a smoke run of every code path (the test suite's), explicit options win.
  if (o.quick) {
    if (!p.given("--targets")) o.targets = 200;
    if (!p.given("--eps")) o.eps_deg = {0, 10, 90, kNoGuess};
    if (!p.given("--n")) o.n = {5, 20};
    if (!p.given("--kdl-targets")) o.kdl_targets = 10;
  }
  return o;
}

std::string epsLabel(double eps_deg) {
  if (eps_deg < 0) return "none";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", eps_deg);
  return buf;
}

}  // namespace hrik::experiment
