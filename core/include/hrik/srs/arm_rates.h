#pragma once
// First derivatives of the arm-angle closed form without running it again.
// The closed form returns joints q with FK(q) = target (arm base frame) and
// armAngleOf(q) = psi, so by the implicit function theorem its joint rates
// follow from a linear system at q: wrist-centre velocity and arm-angle rate
// fix joints 1-4 (a 4 x 4 solve; joints 5-7 do not move the wrist centre),
// the angular velocity then fixes joints 5-7 (the 3 x 3 wrist Jacobian).
// One factorisation per solution serves any number of right-hand sides
// (each torso variable, the arm angle): far cheaper than one closed form per
// finite-difference column. Exact where the closed form is smooth; prepare()
// refuses near its singularities, where the caller differentiates otherwise.
#include <Eigen/Core>

#include "hrik/srs/geometry.h"

namespace hrik {

struct ArmRates {
  Eigen::Vector3d omega[kArmJoints];  // joint axes at q, arm base frame
  Eigen::Vector3d d;                  // wrist centre minus shoulder centre
  Eigen::Vector3d es;                 // elbow point minus shoulder centre
  Eigen::Matrix4d position_inverse;   // [d(wrist)/dq1..4; d(psi)/dq1..4]^-1
  Eigen::Matrix3d wrist_inverse;      // [omega5 omega6 omega7]^-1
};

// Factorises the system at joints q. False (rates unusable) where either
// block is singular to within `min_sine` (a sine-like measure of how far
// its columns are from dependent).
bool prepareArmRates(const SrsGeometry& g, const double* q, ArmRates& out, double min_sine = 1e-6);
// The same from the joints' cosines and sines (ArmSolution::cos_q, sin_q).
bool prepareArmRates(const SrsGeometry& g, const double* cos_q, const double* sin_q, ArmRates& out,
                     double min_sine = 1e-6);

// Joint rates dq (7) for a motion of the target relative to the arm base
// (base frame): wrist-centre velocity, angular velocity, arm-angle rate.
void armJointRates(const ArmRates& r, const Eigen::Vector3d& wrist_velocity, const Eigen::Vector3d& angular_velocity,
                   double psi_rate, double* dq);

}  // namespace hrik
