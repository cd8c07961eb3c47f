#pragma once
// Compile-time capacities of a Model and its Workspace. Every array in the
// real-time path is sized by these, so memory is fixed once a model is loaded.
namespace hrik {

constexpr int kMaxJoints = 32;        // moving joints (active + passive)
constexpr int kMaxLinks = 64;         // links of the kinematic tree, root included
constexpr int kMaxArms = 4;           // S-R-S sub-chains solved in closed form
constexpr int kMaxPassiveJoints = 4;  // joints driven by a coupling g(q)
constexpr int kMaxVariableLimits = 4; // joints whose limits depend on another joint
constexpr int kMaxLimitTablePoints = 32;
constexpr int kMaxNameLength = 63;    // characters of a link or joint name
constexpr int kArmJoints = 7;         // an S-R-S arm has exactly seven joints

}  // namespace hrik
