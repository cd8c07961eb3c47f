#pragma once
// The whole-body residual vector's layout and the c2 form, shared by the
// evaluation (whole_body_solver.cpp) and its Jacobians (whole_body_jacobian.cpp).
#include "hrik/model/kinematics.h"
#include "hrik/solve/whole_body_solver.h"

namespace hrik::whole_body {

// reach per arm | limits per joint | motion per joint | singularity per arm |
// elbow (3) per arm | zeros.
struct Layout {
  int arms, joints;
  int reach(int a) const { return a; }
  int limit(int j) const { return arms + j; }
  int motion(int j) const { return arms + joints + j; }
  int singular(int a) const { return arms + 2 * joints + a; }
  int elbow(int a) const { return 2 * arms + 2 * joints + 3 * a; }
};


}  // namespace hrik::whole_body
