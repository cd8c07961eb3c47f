#pragma once
// Start-up only: the solver configuration file (YAML; docs/solver_config.md,
// models/solver.yaml). Every key is optional and keeps its default when
// missing; an unknown key, a wrong type or a value out of range fails with
// the file, the key (and its line) and what is wrong, like the model loader.
#include <string>
#include <vector>

#include "hrik/solve/solver.h"
#include "hrik/loader/model_loader.h"

namespace hrik {

// An elbow preference point (criterion c1) of the arm named `arm`, resolved
// against a model by toSolverSettings.
struct ElbowPointConfig {
  std::string arm;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // root frame, metres
  std::string element;                              // "criteria.elbow_points.right (line 9)"
};

struct SolverConfig {
  SolverVariant variant = SolverVariant::kSubchains;
  Criteria criteria;                          // elbow points: see below
  WholeBodyOptions whole_body = defaultWholeBodySettings();  // tolerances: see below
  ArmIkOptions arm;
  ValidityTolerances tolerances;             // for every solver
  Continuity tracking;                       // the step bound (its period: the IK task's, or 0.01 s)
  std::vector<ElbowPointConfig> elbow_points;  // by arm name
  std::string elbow_weight_element;           // where c1_elbow was set, for toSolverSettings's messages
  std::string file;                          // where it was read from ("" for the defaults)
};

// Reads the file at path into *out (defaults first). Returns false and fills
// *error on failure.
bool loadSolverConfig(const std::string& path, SolverConfig* out, LoadError* error);

// The core's settings for one model: tolerances copied into every solver's
// options, elbow points placed by arm index. Fails, naming the key, for an
// arm name the model does not have, or for an elbow weight without a point
// for every arm.
bool toSolverSettings(const SolverConfig& config, const Model& model, SolverSettings* out, LoadError* error);

}  // namespace hrik
