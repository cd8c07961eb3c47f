#pragma once
// Internal to the whole-body problem: the Jacobian as TinySolver stores it.
#include "hrik/solve/whole_body_problem.h"

namespace hrik {

// Column-major, `rows` per column.
struct WholeBodyProblem::JacobianView {
  double* data;
  int rows;
  double& operator()(int k, int c) const { return data[c * rows + k]; }
};

}  // namespace hrik
