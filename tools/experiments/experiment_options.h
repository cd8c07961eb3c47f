#pragma once
// The experiment's command line: which model, how many targets, which
// deviations eps of the initial guess, which iteration budgets n.
#include <string>
#include <vector>

namespace hrik::experiment {

// An eps of kNoGuess means "no guess": a uniformly random configuration
// within the limits instead of a perturbation of the valid one.
constexpr double kNoGuess = -1.0;

struct Options {
  std::string model_path;              // YAML model
  int targets = 5000;                  // reachable TCP frames
  // One of the hard kinds of hrik/workloads/hard_targets.h for the targets
  // (not out-of-reach: nothing to solve); empty: uniform valid configurations.
  std::string target_kind;
  unsigned long long seed = 1;         // targets and guesses; fixed by default
  std::vector<double> eps_deg{0, 2, 5, 10, 20, 45, 90, 180, kNoGuess};
  std::vector<int> n{5, 10, 20, 50, 150};  // subchains iteration budgets
  std::vector<int> iterative_n;        // also run subchains-iterative with these budgets per restart
  std::vector<int> iterative_restarts; // ... and with these restart counts (empty: the configured count)
  int kdl_targets = -1;                // KDL on the first this many targets per eps (-1: all)
  std::vector<int> search_levels{0, 1, 2, 4, 8};  // single arm: parametrisation searches, 2^levels samples
  std::string out_dir = "experiment_out";
  bool plots = false;                  // run plot_experiment.py at the end
  bool quick = false;
};

// Exits 2 with a usage message on a bad option.
Options parseOptions(int argc, char** argv);

// "none" for kNoGuess, else the number of degrees as written.
std::string epsLabel(double eps_deg);

}  // namespace hrik::experiment
