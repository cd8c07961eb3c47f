#pragma once
// The solvers the experiment compares, behind one interface: each attempt
// times the solve call alone (steady clock) and hands back the joints; the
// caller judges them with checkValidity, the same for every solver.
#include <memory>
#include <string>
#include <vector>

#include "experiment_workload.h"

namespace hrik::experiment {

struct Attempt {
  JointVector<double> q{};  // all joints, passive recoupled
  double time_us = 0;       // the solve call only
  int iterations = -1;      // -1: the solver does not report it
  int restarts = -1;
};

class Case {
 public:
  Case(std::string solver, int n) : solver_(std::move(solver)), n_(n) {}
  virtual ~Case() = default;
  const std::string& solver() const { return solver_; }
  int n() const { return n_; }  // iteration budget, -1 where it is not varied
  virtual bool isKdl() const { return false; }
  virtual bool ready() const { return true; }  // false: the solver does not cover the model
  virtual Attempt solve(const Targets& targets, const JointVector<double>& q_init) = 0;

 private:
  std::string solver_;
  int n_;
};

// Every case for the model: subchains for each n (with
// max_recovery_rounds = 0, so n bounds the LM iterations of the solve),
// subchains-iterative with its default configuration (whole body only; one
// arm has no torso to restart from) and with each of iterative_n per restart
// (times each of iterative_restarts, if given, named "... R restarts"),
// nonlinear, and KDL (TreeIkSolverPos_NR_JL on a tree, ChainIkSolverPos_LMA
// on one arm). One arm also gets the parametrisation searches
// (parametrisation_search.h) for fixed joint 1, fixed joint 3 and the arm
// angle, 2^levels samples for each of search_levels (n = the samples).
std::vector<std::unique_ptr<Case>> makeCases(const Model& m, const std::vector<int>& n,
                                             const std::vector<int>& iterative_n,
                                             const std::vector<int>& iterative_restarts,
                                             const std::vector<int>& search_levels);

}  // namespace hrik::experiment
