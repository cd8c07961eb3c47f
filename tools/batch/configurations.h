#pragma once
// Joint configurations hrik_batch needs: the default initial one, and random
// valid ones whose forward kinematics give reachable targets.
#include <cstdint>
#include <random>

#include "hrik/model/kinematics.h"

namespace hrik::batch {

// The middle of each active joint's limits (0 for an unlimited joint), in
// joint order so a variable limit sees the joint it depends on already set;
// passive joints from their couplings.
JointVector<double> midConfiguration(const Model& m);

// Uniform within the limits (variable ones too; unlimited joints in
// [-pi, pi]), passive joints coupled, redrawn until every joint, passive
// included, is within its limits. False if 1000 draws found none.
bool randomValidConfiguration(const Model& m, std::mt19937_64& rng, JointVector<double>* q);

}  // namespace hrik::batch
