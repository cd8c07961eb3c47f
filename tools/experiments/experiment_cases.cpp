#include "experiment_cases.h"

#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeiksolverpos_nr_jl.hpp>
#include <kdl/treeiksolvervel_wdls.hpp>

#include <chrono>

#include "hrik/solve/solver.h"
#include "kdl_from_model.h"
#include "parametrisation_search.h"

namespace hrik::experiment {

namespace {

using Clock = std::chrono::steady_clock;

double microseconds(Clock::time_point t0, Clock::time_point t1) {
  return std::chrono::duration<double, std::micro>(t1 - t0).count();
}

class OurCase : public Case {
 public:
  OurCase(const Model& m, const std::string& name, int n, const SolverSettings& s)
      : Case(name, n), m_(m), solver_(m, s) {}
  bool ready() const override { return solver_.valid(); }
  Attempt solve(const Targets& targets, const JointVector<double>& q_init) override {
    std::array<const Pose<double>*, kMaxArms> t{};
    for (int a = 0; a < m_.num_arms; ++a) t[a] = &targets[a];
    const auto t0 = Clock::now();
    const SolveResult& r = solver_.solve(t.data(), q_init.data());
    const auto t1 = Clock::now();
    return {r.q, microseconds(t0, t1), r.iterations, r.restarts};
  }

 private:
  const Model& m_;
  Solver solver_;
};

// KDL knows neither the passive coupling nor variable limits: its result is
// recoupled (as the robot would do) before the common check.
class KdlTreeCase : public Case {
 public:
  explicit KdlTreeCase(const Model& m)
      : Case("KDL TreeIkSolverPos_NR_JL", -1), m_(m), tree_(kdlTree(m)), fk_(tree_) {
    for (const auto& [name, element] : tree_.getSegments())
      if (element.segment.getJoint().getType() != KDL::Joint::None) {
        if (static_cast<int>(to_ours_.size()) <= static_cast<int>(element.q_nr)) to_ours_.resize(element.q_nr + 1, -1);
        to_ours_[element.q_nr] = m.links[m.findLink(name)].joint;
      }
    const unsigned nj = tree_.getNrOfJoints();
    KDL::JntArray lo(nj), hi(nj);
    for (unsigned k = 0; k < nj; ++k) lo(k) = m.joints[to_ours_[k]].lower, hi(k) = m.joints[to_ours_[k]].upper;
    for (int a = 0; a < m.num_arms; ++a) endpoints_.push_back(m.links[m.arms[a].tcp_link].name.c_str());
    vel_ = std::make_unique<KDL::TreeIkSolverVel_wdls>(tree_, endpoints_);
    ik_ = std::make_unique<KDL::TreeIkSolverPos_NR_JL>(tree_, endpoints_, lo, hi, fk_, *vel_, 100, 1e-6);  // its defaults
    q_init_.resize(nj);
    q_out_.resize(nj);
  }
  bool isKdl() const override { return true; }
  Attempt solve(const Targets& targets, const JointVector<double>& q_init) override {
    for (unsigned k = 0; k < q_init_.rows(); ++k) q_init_(k) = q_init[to_ours_[k]];
    KDL::Frames goal;
    for (int a = 0; a < m_.num_arms; ++a) goal[endpoints_[a]] = toKdl(targets[a]);
    const auto t0 = Clock::now();
    ik_->CartToJnt(q_init_, goal, q_out_);
    const auto t1 = Clock::now();
    Attempt r;
    r.q = q_init;
    for (unsigned k = 0; k < q_out_.rows(); ++k) r.q[to_ours_[k]] = q_out_(k);
    applyPassiveCouplings(m_, r.q.data());
    r.time_us = microseconds(t0, t1);
    return r;
  }

 private:
  const Model& m_;
  KDL::Tree tree_;
  KDL::TreeFkSolverPos_recursive fk_;
  std::vector<int> to_ours_;
  std::vector<std::string> endpoints_;
  std::unique_ptr<KDL::TreeIkSolverVel_wdls> vel_;
  std::unique_ptr<KDL::TreeIkSolverPos_NR_JL> ik_;
  KDL::JntArray q_init_, q_out_;
};

class KdlChainCase : public Case {
 public:
  explicit KdlChainCase(const Model& m)
      : Case("KDL ChainIkSolverPos_LMA", -1), m_(m), chain_(kdlChain(m, 0, m.arms[0].tcp_link, &joints_)),
        lma_(chain_, 1e-9, 500, 1e-15),  // as in the single-arm bench
        q_init_(chain_.getNrOfJoints()), q_out_(chain_.getNrOfJoints()) {}
  bool isKdl() const override { return true; }
  Attempt solve(const Targets& targets, const JointVector<double>& q_init) override {
    for (unsigned k = 0; k < q_init_.rows(); ++k) q_init_(k) = q_init[joints_[k]];
    const KDL::Frame goal = toKdl(targets[0]);
    const auto t0 = Clock::now();
    lma_.CartToJnt(q_init_, goal, q_out_);
    const auto t1 = Clock::now();
    Attempt r;
    r.q = q_init;
    for (unsigned k = 0; k < q_out_.rows(); ++k) r.q[joints_[k]] = q_out_(k);
    applyPassiveCouplings(m_, r.q.data());
    r.time_us = microseconds(t0, t1);
    r.iterations = lma_.lastNrOfIter;
    return r;
  }

 private:
  const Model& m_;
  std::vector<int> joints_;
  KDL::Chain chain_;
  KDL::ChainIkSolverPos_LMA lma_;
  KDL::JntArray q_init_, q_out_;
};

// One arm, one parametrisation, a bounded search (no criteria, no LM): the
// arm base and limits come from q_init outside the timed call, the search
// inside it, timed warm (see below).
class SearchCase : public Case {
 public:
  SearchCase(const Model& m, ArmAlgorithm algorithm, int levels)
      : Case(std::string("search ") + toString(algorithm), 1 << levels), m_(m), algorithm_(algorithm), levels_(levels) {}
  Attempt solve(const Targets& targets, const JointVector<double>& q_init) override {
    const Arm& arm = m_.arms[0];
    LinkFrames<double> frames;
    forwardKinematics(m_, q_init.data(), frames.data());
    ArmLimits limits;
    double qa[kArmJoints];
    for (int k = 0; k < kArmJoints; ++k) {
      const JointRange lim = jointLimits(m_, arm.joint[k], q_init.data());
      limits.lower[k] = lim.lower, limits.upper[k] = lim.upper;
      qa[k] = q_init[arm.joint[k]];
    }
    // One untimed call first: whichever search followed a solver found its
    // code cold (twice the time in trials), so all are timed warm.
    searchParametrisation(arm.geometry, frames[arm.base_link], targets[0], limits, algorithm_, qa, levels_);
    const auto t0 = Clock::now();
    const ParametrisationSearch s =
        searchParametrisation(arm.geometry, frames[arm.base_link], targets[0], limits, algorithm_, qa, levels_);
    const auto t1 = Clock::now();
    Attempt r;
    r.q = q_init;
    if (s.found)
      for (int k = 0; k < kArmJoints; ++k) r.q[arm.joint[k]] = s.solution.q[k];
    r.time_us = microseconds(t0, t1);
    r.iterations = s.samples;
    return r;
  }

 private:
  const Model& m_;
  ArmAlgorithm algorithm_;
  int levels_;
};

}  // namespace

std::vector<std::unique_ptr<Case>> makeCases(const Model& m, const std::vector<int>& n,
                                             const std::vector<int>& iterative_n,
                                             const std::vector<int>& iterative_restarts,
                                             const std::vector<int>& search_levels) {
  std::vector<std::unique_ptr<Case>> cases;
  const bool one_arm = Solver(m).singleArm();
  for (int budget : n) {
    SolverSettings s;
    s.variant = SolverVariant::kSubchains;
    s.whole_body.max_iterations = budget;
    s.whole_body.max_recovery_rounds = 0;  // else up to 6 x n iterations
    s.whole_body.cost_change_tolerance = 1e-10;  // n iterations mean n (docs/experiments.md: "What n means")
    s.arm.max_iterations = budget;         // one arm: the warm start's LM (the search follows regardless)
    cases.push_back(std::make_unique<OurCase>(m, "subchains", budget, s));
  }
  if (!one_arm) {
    SolverSettings s;
    s.variant = SolverVariant::kSubchainsIterative;
    cases.push_back(std::make_unique<OurCase>(m, "subchains-iterative", -1, s));
    for (int budget : iterative_n) {
      s.whole_body.max_iterations = budget;
      s.whole_body.max_recovery_rounds = 0;
      s.whole_body.cost_change_tolerance = 1e-10;
      if (iterative_restarts.empty()) cases.push_back(std::make_unique<OurCase>(m, "subchains-iterative", budget, s));
      for (int restarts : iterative_restarts) {
        s.whole_body.restarts = restarts;
        const std::string name = "subchains-iterative " + std::to_string(restarts) + " restarts";
        cases.push_back(std::make_unique<OurCase>(m, name, budget, s));
      }
    }
  }
  // The sub-microsecond searches run right after the small subchains
  // solver, not after the nonlinear one or KDL, whose larger working sets
  // leave the caches cold for whatever follows.
  if (one_arm)
    for (ArmAlgorithm a : {ArmAlgorithm::kFixedJoint1, ArmAlgorithm::kFixedJoint3, ArmAlgorithm::kArmAngle})
      for (int levels : search_levels) cases.push_back(std::make_unique<SearchCase>(m, a, levels));
  SolverSettings s;
  s.variant = SolverVariant::kNonlinear;
  cases.push_back(std::make_unique<OurCase>(m, "nonlinear", -1, s));
  if (one_arm) cases.push_back(std::make_unique<KdlChainCase>(m));
  else cases.push_back(std::make_unique<KdlTreeCase>(m));
  return cases;
}

}  // namespace hrik::experiment
