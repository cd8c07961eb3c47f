#pragma once
// Turns the 100 Hz IK solutions into smooth 1 kHz joint commands. Every tick,
// every joint: within its position limits (variable limits and passive joints
// included), within its velocity limit, within its acceleration limit, never
// NaN. Non-finite goals are refused by setGoal.
//
// How (one tick of dt, v the commanded velocity, q_next = q + v dt):
// - Each active joint aims at its goal with the fastest velocity from which
//   it can still stop there, braking at its acceleration limit, and the same
//   toward each of its static position limits; the change of v per tick is at
//   most a dt. A joint on its own (no passive coupling, no variable limit
//   involves it) is safe by that alone, per joint, with no effect on others.
// - The "coupled" joints (passive joints, joints with variable limits, and
//   the active joints those depend on: Justin's torso) move together along
//   the straight joint-space line to their goals (one path parameter; the
//   valid set of the shipped couplings and tables is convex, so the line
//   stays valid). Their step is accepted only if the whole braking sequence
//   after it (every coupled joint decelerating at its limit to rest) stays
//   within every limit, passive velocities included, simulated tick by tick
//   in the same arithmetic as the real steps. Otherwise the step is blended
//   toward that braking step, which is always safe: it is the verified
//   sequence of the tick before; then each coupled joint is tried on its own
//   at its wanted velocity, so a limit that holds some of them back does not
//   slow the rest. So limits never need a step to be cut, and acceleration
//   never jumps.
// - The acceleration limit of a joint that drives passive joints is divided by
//   the sum of |coefficients| of its coupling, so the passive joint's own
//   acceleration is within the limit too.
// - chaseGoal(): as setGoal, toward a goal that moves; each active joint as
//   followGoal's below, relative to the moving point, until it arrives.
// - brake(): every joint decelerates at its limit to rest, then holds there
//   (the goal becomes the rest position) until the next setGoal.
// - followGoal(): tracking. The goal continues the ones before it (an IK
//   solution within the step bound of the last), so the command follows the
//   joint-space path through them with every joint in step: a setpoint moves
//   from where it is, at its velocity, to the goal at the segment's mean
//   velocity (a cubic), over the IK period, or longer where a joint's
//   velocity limit needs it (every joint slowed together, so the path is
//   kept). Each active joint moves at the setpoint's velocity plus the
//   approach to the rest of the gap that can still close at its
//   acceleration limit without passing the setpoint (on the setpoint: its
//   next position, reached in one tick), so a command behind a moving
//   setpoint catches up instead of swinging about it; the limits
//   above still apply. Once the setpoint has arrived and no new goal came,
//   the goal is approached as by setGoal and reached exactly.
// Allocation-free, bounded work per tick.
#include "hrik/model/kinematics.h"

namespace hrik::rt {

struct InterpolatorOptions {
  double velocity_scale = 1.0;   // fraction of each joint's velocity limit used
  double default_velocity = 1.0; // rad/s where the model gives none
  double acceleration = 8.0;     // rad/s^2, every joint (see the passive rule above)
};

class JointInterpolator {
 public:
  JointInterpolator(const Model& model, const InterpolatorOptions& options);

  // Starts at q (clamped into the limits, passive joints recoupled), at rest.
  // False when that start still breaks a limit (a passive joint's, through
  // its coupling): the caller must not command it.
  bool reset(const double* q);
  // False (goal unchanged) when q has a non-finite value. Ends a brake()
  // and a followGoal() segment: the command moves to q point to point.
  bool setGoal(const double* q);
  // As setGoal, but q continues the path of goals (see above), reached
  // `period` seconds from now or later.
  bool followGoal(const double* q, double period);
  // Decelerate every joint to rest within its acceleration limit, then hold.
  void brake();
  // As setGoal, but the goal moves: it is where goals moving at v (rad/s,
  // every joint) arrive `period` seconds from now. The command approaches
  // that moving point (q - v (period - t) at time t) as followGoal's command
  // approaches its setpoint, at the point's velocity plus the approach to
  // what is left of the gap, never passing it; once the point has arrived
  // it reaches q as setGoal does. A move onto goals that move comes
  // alongside them rather than stopping at each. False (goal unchanged)
  // when q or v has a non-finite value.
  bool chaseGoal(const double* q, const double* v, double period);
  // One cycle of dt seconds (the same dt every call).
  void step(double dt);

  const JointVector<double>& position() const { return q_; }
  // (q_k - q_{k-1}) / dt of the last step, every joint.
  const JointVector<double>& velocity() const { return v_out_; }
  const JointVector<double>& goal() const { return goal_; }
  double velocityLimit(int j) const { return vmax_[j]; }
  double accelerationLimit(int j) const { return amax_[j]; }
  // Every joint's (what a path's retiming must keep to: hrik/plan/path_retiming.h).
  const JointVector<double>& velocityLimits() const { return vmax_; }
  const JointVector<double>& accelerationLimits() const { return amax_; }
  bool braking() const { return braking_; }
  // A followGoal() segment is being played.
  bool following() const { return following_; }
  // A chaseGoal() point is being approached.
  bool chasing() const { return chasing_; }
  // Where that segment's setpoint, or that point, is (valid while following()
  // or chasing()).
  const JointVector<double>& setpoint() const { return sp_; }
  const JointVector<double>& setpointVelocity() const { return sv_; }
  // Every joint at rest (the last step moved nothing).
  bool atRest() const;

 private:
  // The braking velocity of each active joint after v: one tick of its
  // maximum deceleration toward 0.
  void brakeVelocities(const JointVector<double>& v, double dt, JointVector<double>* out) const;
  // q + v dt for the active joints in `which` (others copied), then couplings.
  void advance(const JointVector<double>& q, const JointVector<double>& v, double dt, bool coupled_only,
               JointVector<double>* out) const;
  // Whether stepping the coupled joints with v, then braking them to rest,
  // keeps every coupled joint within its limits at every tick.
  bool coupledSequenceSafe(const JointVector<double>& v, double dt) const;
  void commit(const JointVector<double>& q_next, const JointVector<double>& v, double dt);
  // The coupled joints' velocities v_next, blended toward their braking
  // velocities until the braking sequence after them is safe, then each
  // raised back on its own where that stays safe.
  void blendCoupled(const JointVector<double>& brake_v, double dt, JointVector<double>* v_next) const;

  const Model& model_;
  InterpolatorOptions options_;
  JointVector<double> q_{}, v_{}, v_out_{}, goal_{}, vmax_{}, amax_{};
  std::array<bool, kMaxJoints> coupled_{};
  bool any_coupled_ = false;
  bool braking_ = false;
  // The followGoal() segment: a cubic from (p0, v0) to (p1, v1) over
  // duration, at time t into it; the setpoint (sp_, sv_) there.
  struct Segment {
    JointVector<double> p0{}, v0{}, p1{}, v1{};
    double duration = 0, t = 0;
  };
  void setpointAt(double t, JointVector<double>* p, JointVector<double>* v) const;
  Segment segment_;
  bool following_ = false;
  // The chaseGoal() point: at goal_ - chase_v_ (chase_duration_ - chase_t_).
  bool chasing_ = false;
  JointVector<double> chase_v_{};
  double chase_duration_ = 0, chase_t_ = 0;
  JointVector<double> sp_{}, sv_{};
  int max_brake_ticks_ = 0;  // bound of the braking simulation, set on the first step
  double dt_ = 0;
};

}  // namespace hrik::rt
