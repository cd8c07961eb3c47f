#pragma once
// The weighted criteria at a returned solution, each as the sum of its
// squared residuals (the terms of the cost LM minimised), so a user can see
// what the redundancy resolution traded: 0 where a criterion did not act.
namespace hrik {

struct CriteriaValues {
  double reach = 0;     // whole body: the reach measure (> 0 only within reach_margin of the edge or beyond)
  double elbow = 0;     // c1 elbow preference points
  double limits = 0;    // c2 (variable) joint limits
  double motion = 0;    // c3 low joint speeds and c4 speeds scaled with TCP motion
  double singular = 0;  // c5 singularity avoidance
  double total() const { return reach + elbow + limits + motion + singular; }
};

}  // namespace hrik
