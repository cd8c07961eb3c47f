#include "experiment_options.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace hrik::experiment {

namespace {

[[noreturn]] void usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s [--model NAME|FILE.yaml] [--targets N] [--seed S] [--eps LIST] [--n LIST]\n"
               "          [--iterative-n LIST] [--iterative-restarts LIST] [--kdl-targets M] [--search-levels LIST] [--out DIR] [--plots] [--quick]\n"
               "  LIST: comma-separated; --eps in degrees, 'none' = uniformly random guess\n",
               argv0);
  std::exit(2);
}

template <class T>
std::vector<T> parseList(const std::string& s, const char* argv0, bool allow_none = false) {
  std::vector<T> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (allow_none && item == "none") {
      out.push_back(static_cast<T>(kNoGuess));
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || v < 0) usage(argv0);
    out.push_back(static_cast<T>(v));
  }
  if (out.empty()) usage(argv0);
  return out;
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
  bool targets_set = false, eps_set = false, n_set = false, kdl_set = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--model" && has_value) o.model_path = modelPath(argv[++i]);
    else if (a == "--targets" && has_value) o.targets = std::max(1, std::atoi(argv[++i])), targets_set = true;
    else if (a == "--seed" && has_value) o.seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--eps" && has_value) o.eps_deg = parseList<double>(argv[++i], argv[0], true), eps_set = true;
    else if (a == "--n" && has_value) o.n = parseList<int>(argv[++i], argv[0]), n_set = true;
    else if (a == "--iterative-n" && has_value) o.iterative_n = parseList<int>(argv[++i], argv[0]);
    else if (a == "--iterative-restarts" && has_value) o.iterative_restarts = parseList<int>(argv[++i], argv[0]);
    else if (a == "--kdl-targets" && has_value) o.kdl_targets = std::atoi(argv[++i]), kdl_set = true;
    else if (a == "--search-levels" && has_value) o.search_levels = parseList<int>(argv[++i], argv[0]);
    else if (a == "--out" && has_value) o.out_dir = argv[++i];
    else if (a == "--plots") o.plots = true;
    else if (a == "--quick") o.quick = true;
    else usage(argv[0]);
  }
  for (int n : o.n)
    if (n < 1) usage(argv[0]);
  // Quick: a smoke run of every code path (the test suite's), explicit options win.
  if (o.quick) {
    if (!targets_set) o.targets = 200;
    if (!eps_set) o.eps_deg = {0, 10, 90, kNoGuess};
    if (!n_set) o.n = {5, 20};
    if (!kdl_set) o.kdl_targets = 10;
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
