#pragma once
// How our solvers run ceres::TinySolver, and what they rely on in it.
//
// TinySolver's evaluation sequence (Ceres 2.1; tests/test_tiny_solver_contract.cpp
// pins it, so an upgrade that changes it fails there first):
//   1. Solve() evaluates x0 with its Jacobian, then every iteration the
//      residuals alone at one trial point; an accepted trial point is
//      evaluated again, now with the Jacobian, unless its cost change ended
//      the run. A rejected one is never asked for again.
//   2. max_num_iterations counts the evaluation of x0: n allows at most
//      n - 1 trial points, and the Jacobian at the last of them can only
//      serve the stop test (a zero one stops the run just the same).
//   3. function_tolerance is compared with twice the cost change: TinySolver's
//      cost is |r|^2 / 2 and the change it tests is 2 cost - |r_new|^2.
//
// LmFunction<Problem, P, R> is TinySolver's Function over a Problem with
//   bool residuals(const double* x, double* r);  // R values, zeros past its own count
//   void jacobian(const double* x, const double* r, double* J, int rows);  // column-major
// that evaluates each point once (the Jacobian request of an accepted point
// reuses the residuals of its trial) and, if asked, skips the Jacobian that
// can only end the run. The cached point is kept from one run to the next
// (a run from the best point may start where the last one ended): forget()
// it whenever the problem changes. One per solver and thread.
#include <ceres/tiny_solver.h>

#include <algorithm>
#include <array>

namespace hrik {

// The stop rules of one LM run in our terms.
struct LmStopRule {
  int max_iterations;           // TinySolver's count: the first evaluation is iteration 1
  double cost_change;           // stop when an accepted step lowers |r|^2 / 2 by less than this
  double step;                  // ... or moves x by less than this times |x|
  double gradient = 1e-10;
};

template <class Options>
void applyStopRule(const LmStopRule& rule, Options& o) {
  o.max_num_iterations = rule.max_iterations;
  o.gradient_tolerance = rule.gradient;
  o.parameter_tolerance = rule.step;
  o.function_tolerance = 2.0 * rule.cost_change;  // point 3 above
}

// Whether the Jacobian after the last allowed trial point is computed.
enum class LastJacobian : bool { kCompute, kSkip };

template <class Problem, int P, int R>
class LmFunction {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = R, NUM_PARAMETERS = P };

  LmFunction(Problem& problem, LastJacobian last) : problem_(&problem), last_(last) {}

  // Before each Solve(), with the run's max_num_iterations.
  void start(int max_iterations) {
    trials_ = 0;
    max_iterations_ = max_iterations;
  }
  // The problem changed: the cached point's residuals no longer hold.
  void forget() { cached_ = false; }

  bool operator()(const double* x, double* r, double* jacobian) const {
    if (!cached_ || !std::equal(x, x + P, x_.begin())) {
      problem_->residuals(x, r_.data());
      std::copy(x, x + P, x_.begin());
      cached_ = true;
    }
    std::copy(r_.begin(), r_.end(), r);
    if (jacobian == nullptr) {
      ++trials_;  // point 1: a trial point
      return true;
    }
    std::fill(jacobian, jacobian + R * P, 0.0);
    if (last_ == LastJacobian::kSkip && trials_ + 1 >= max_iterations_) return true;  // point 2
    problem_->jacobian(x, r_.data(), jacobian, R);
    return true;
  }

 private:
  Problem* problem_;
  LastJacobian last_;
  int max_iterations_ = 0;
  mutable bool cached_ = false;
  mutable int trials_ = 0;
  mutable std::array<double, P> x_{};
  mutable std::array<double, R> r_{};  // past the problem's own count: zeros, never written
};

// One run of lm from x through f; returns TinySolver's iteration count.
template <class Function, class X>
int runLm(ceres::TinySolver<Function>& lm, Function& f, X& x) {
  f.start(lm.options.max_num_iterations);
  return lm.Solve(f, &x).iterations;
}

}  // namespace hrik
