#pragma once
// Joint configurations for tests, benchmarks, the experiment and the tools:
// the one home of every random draw outside the solvers. (The restart
// variant's torso poses are the solver's own, in core: restarts.cpp.)
// Seeded std::mt19937_64 streams: the same seed gives the same
// configurations on every run, so figures regenerate bit for bit.
#include <random>

#include "hrik/model/kinematics.h"

namespace hrik::workloads {

using Random = std::mt19937_64;

// Uniform within the static limits (at most [-pi, pi]), one draw per joint
// in joint order (passive ones too), passive joints then recoupled. May
// break a variable limit or a passive joint's limits.
JointVector<double> randomConfiguration(const Model& m, Random& rng);

// Uniform over the configurations within every limit (variable and passive
// ones too): randomConfiguration until one is, at most max_draws times.
// False if none was.
bool validConfiguration(const Model& m, Random& rng, int max_draws, JointVector<double>* q);
// The same for a model known to have valid configurations (every shipped
// one: about a third of the draws are); loops on a model without.
JointVector<double> validConfiguration(const Model& m, Random& rng);

// The middle of each active joint's limits (0 for an unlimited joint), in
// joint order so a variable limit sees the joint it depends on; passive
// joints from their couplings.
JointVector<double> midConfiguration(const Model& m);

// An initial guess near q: every joint moved by U[-eps, eps], passive ones
// too (the solvers recouple them). What the tests and benchmarks call a
// guess within eps.
JointVector<double> nearbyGuess(const Model& m, const JointVector<double>& q, double eps, Random& rng);
// The experiment's initial guess: every active joint moved by eps * U[-1, 1],
// passive ones recoupled, not clamped to the limits.
JointVector<double> perturbedActiveJoints(const Model& m, const JointVector<double>& q, double eps, Random& rng);

// One step of a random walk that stays within every limit: every joint moved
// by U[-step, step] and the passive ones recoupled, drawn again (at most
// max_tries times) until the step is within the limits; q unchanged if none was.
void randomWalkStep(const Model& m, double step, Random& rng, JointVector<double>& q, int max_tries = 100);

}  // namespace hrik::workloads
