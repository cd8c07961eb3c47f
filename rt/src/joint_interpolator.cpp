#include "hrik_rt/joint_interpolator.h"

#include <algorithm>
#include <cmath>

namespace hrik::rt {

namespace {

// Blends tried between the wanted step of the coupled joints and their
// braking step (which is always safe) before braking: bounded work per tick.
constexpr double kBlends[] = {1.0, 0.5, 0.25, 0.125, 0.0625};

// The fastest speed toward a point d ahead from which a joint braking at a
// per tick of dt stops at or before it, counting this tick's move. The
// braking sequence after speed s moves dt * sum_i max(0, s - i a dt); that
// is at most s^2 / (2a) + s dt / 2 + a dt^2 / 8, which is <= d for
// s <= sqrt(2 a d) - a dt / 2, and the next tick's s - a dt meets the same
// bound for d - s dt, so braking stays possible all the way. Besides, any
// s <= a dt that lands on or before the point can stop at the next tick.
double approachSpeed(double d, double a, double dt) {
  if (!(d > 0.0)) return 0.0;
  return std::max(std::sqrt(2.0 * a * d) - 0.5 * a * dt, std::min(d / dt, a * dt));
}

}  // namespace

JointInterpolator::JointInterpolator(const Model& model, const InterpolatorOptions& options)
    : model_(model), options_(options) {
  const Model& m = model_;
  for (int j = 0; j < m.num_joints; ++j) {
    const double v = m.joints[j].velocity;
    vmax_[j] = options_.velocity_scale * (std::isfinite(v) && v > 0 ? v : options_.default_velocity);
    amax_[j] = options_.acceleration;
  }
  // Which joints move together (see the header), and the acceleration share
  // of a joint that drives passive joints.
  for (int k = 0; k < m.num_passive; ++k) {
    const PassiveCoupling& c = m.passive[k];
    coupled_[c.joint] = true;
    if (c.function != nullptr) {  // depends on anything: every joint is coupled
      for (int j = 0; j < m.num_joints; ++j) coupled_[j] = true;
      continue;
    }
    double sum = 0.0;
    for (int i = 0; i < c.num_terms; ++i) sum += std::abs(c.coeff[i]);
    for (int i = 0; i < c.num_terms; ++i) {
      coupled_[c.source[i]] = true;
      if (sum > 1.0) amax_[c.source[i]] = std::min(amax_[c.source[i]], options_.acceleration / sum);
    }
  }
  for (int k = 0; k < m.num_variable_limits; ++k) {
    coupled_[m.variable_limits[k].joint] = true;
    coupled_[m.variable_limits[k].depends_on] = true;
  }
  for (int j = 0; j < m.num_joints; ++j) any_coupled_ = any_coupled_ || coupled_[j];
}

bool JointInterpolator::reset(const double* q) {
  for (int j = 0; j < model_.num_joints; ++j) q_[j] = std::isfinite(q[j]) ? q[j] : 0.0;
  // Twice: variable limits depend on joints clamped in the first pass.
  // min/max rather than std::clamp: a table may give lower > upper.
  for (int pass = 0; pass < 2; ++pass) {
    for (int j = 0; j < model_.num_joints; ++j) {
      const JointRange r = jointLimits(model_, j, q_.data());
      q_[j] = std::min(std::max(q_[j], r.lower), r.upper);
    }
    applyPassiveCouplings(model_, q_.data());
  }
  v_.fill(0.0);
  v_out_.fill(0.0);
  goal_ = q_;
  braking_ = false;
  return limitViolation(model_, q_.data()) <= 0.0;
}

bool JointInterpolator::setGoal(const double* q) {
  for (int j = 0; j < model_.num_joints; ++j)
    if (!std::isfinite(q[j])) return false;
  std::copy(q, q + model_.num_joints, goal_.begin());
  braking_ = false;
  following_ = false;
  chasing_ = false;
  return true;
}

bool JointInterpolator::followGoal(const double* q, double period) {
  const Model& m = model_;
  for (int j = 0; j < m.num_joints; ++j)
    if (!std::isfinite(q[j])) return false;
  Segment& s = segment_;
  // From the setpoint where it is (a segment still playing), else from the command.
  s.p0 = following_ ? sp_ : q_;
  s.v0 = following_ ? sv_ : v_;
  std::copy(q, q + m.num_joints, s.p1.begin());
  s.duration = period;
  for (int j = 0; j < m.num_joints; ++j)
    if (!m.joints[j].passive) s.duration = std::max(s.duration, std::abs(s.p1[j] - s.p0[j]) / vmax_[j]);
  for (int j = 0; j < m.num_joints; ++j) s.v1[j] = (s.p1[j] - s.p0[j]) / s.duration;
  s.t = 0;
  sp_ = s.p0;
  sv_ = s.v0;
  goal_ = s.p1;
  braking_ = false;
  chasing_ = false;
  following_ = s.duration > 0;
  return true;
}

void JointInterpolator::setpointAt(double t, JointVector<double>* p, JointVector<double>* v) const {
  const Segment& s = segment_;
  const double T = s.duration, u = std::clamp(t / T, 0.0, 1.0), u2 = u * u, u3 = u2 * u;
  // Cubic Hermite basis and its derivative (per unit of u).
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u, d11 = 3 * u2 - 2 * u;
  for (int j = 0; j < model_.num_joints; ++j) {
    (*p)[j] = h00 * s.p0[j] + h10 * T * s.v0[j] + h01 * s.p1[j] + h11 * T * s.v1[j];
    (*v)[j] = (d00 * s.p0[j] + d01 * s.p1[j]) / T + d10 * s.v0[j] + d11 * s.v1[j];
  }
}

void JointInterpolator::brake() {
  braking_ = true;
  following_ = false;
  chasing_ = false;
}

bool JointInterpolator::chaseGoal(const double* q, const double* v, double period) {
  for (int j = 0; j < model_.num_joints; ++j)
    if (!std::isfinite(q[j]) || !std::isfinite(v[j])) return false;
  std::copy(q, q + model_.num_joints, goal_.begin());
  std::copy(v, v + model_.num_joints, chase_v_.begin());
  chase_duration_ = std::max(period, 0.0), chase_t_ = 0;
  braking_ = false;
  following_ = false;
  chasing_ = true;
  return true;
}

bool JointInterpolator::atRest() const {
  for (int j = 0; j < model_.num_joints; ++j)
    if (v_out_[j] != 0.0) return false;
  return true;
}

void JointInterpolator::brakeVelocities(const JointVector<double>& v, double dt, JointVector<double>* out) const {
  for (int j = 0; j < model_.num_joints; ++j) {
    const double dv = amax_[j] * dt;
    (*out)[j] = model_.joints[j].passive ? 0.0 : v[j] > dv ? v[j] - dv : v[j] < -dv ? v[j] + dv : 0.0;
  }
}

void JointInterpolator::advance(const JointVector<double>& q, const JointVector<double>& v, double dt,
                                bool coupled_only, JointVector<double>* out) const {
  *out = q;
  for (int j = 0; j < model_.num_joints; ++j)
    if (!model_.joints[j].passive && (coupled_[j] || !coupled_only)) (*out)[j] = q[j] + v[j] * dt;
  applyPassiveCouplings(model_, out->data());
}

bool JointInterpolator::coupledSequenceSafe(const JointVector<double>& v_first, double dt) const {
  JointVector<double> q = q_, v = v_first, next;
  for (int tick = 0; tick <= max_brake_ticks_; ++tick) {
    advance(q, v, dt, true, &next);
    bool moving = false;
    for (int j = 0; j < model_.num_joints; ++j) {
      if (!coupled_[j]) continue;
      if (!std::isfinite(next[j])) return false;
      const JointRange r = jointLimits(model_, j, next.data());
      if (next[j] < r.lower || next[j] > r.upper) return false;
      if (model_.joints[j].passive && std::abs(next[j] - q[j]) > vmax_[j] * dt) return false;
      moving = moving || v[j] != 0.0;
    }
    if (!moving) return true;  // at rest within every limit: it stays there
    q = next;
    brakeVelocities(v, dt, &v);
  }
  return false;  // not at rest within the bound: cannot happen with finite limits
}

void JointInterpolator::commit(const JointVector<double>& q_next, const JointVector<double>& v, double dt) {
  for (int j = 0; j < model_.num_joints; ++j) v_out_[j] = (q_next[j] - q_[j]) / dt;
  q_ = q_next;
  v_ = v;
}

void JointInterpolator::blendCoupled(const JointVector<double>& brake_v, double dt, JointVector<double>* v_next) const {
  bool safe = false;
  JointVector<double> blended = *v_next;
  for (double w : kBlends) {
    for (int j = 0; j < model_.num_joints; ++j)
      if (coupled_[j]) blended[j] = brake_v[j] + w * ((*v_next)[j] - brake_v[j]);
    if (coupledSequenceSafe(blended, dt)) {
      safe = true;
      break;
    }
  }
  // The braking step continues the sequence the last tick verified.
  if (!safe)
    for (int j = 0; j < model_.num_joints; ++j)
      if (coupled_[j]) blended[j] = brake_v[j];
  // Then each coupled joint on its own at its wanted velocity, where that
  // keeps the sequence safe: a joint that no limit holds back (one driving
  // only a passive joint far from its limits) is not slowed with those
  // that a limit does.
  for (int j = 0; j < model_.num_joints; ++j) {
    if (!coupled_[j] || model_.joints[j].passive || blended[j] == (*v_next)[j]) continue;
    const double held = blended[j];
    blended[j] = (*v_next)[j];
    if (!coupledSequenceSafe(blended, dt)) blended[j] = held;
  }
  for (int j = 0; j < model_.num_joints; ++j)
    if (coupled_[j]) (*v_next)[j] = blended[j];
}

void JointInterpolator::step(double dt) {
  const Model& m = model_;
  if (dt != dt_) {
    dt_ = dt;
    double ticks = 0.0;
    for (int j = 0; j < m.num_joints; ++j)
      if (!m.joints[j].passive) ticks = std::max(ticks, vmax_[j] / (amax_[j] * dt));
    max_brake_ticks_ = static_cast<int>(std::ceil(ticks)) + 3;
  }
  JointVector<double> brake_v{}, v_next{}, q_next{};
  brakeVelocities(v_, dt, &brake_v);

  if (following_) {
    segment_.t += dt;
    // Arrived: approach the goal as setGoal does. Not on the tick it
    // arrives (rounding decides which tick that is): the next goal, due
    // then, continues from the setpoint at its velocity, not from the
    // command, which may lag it.
    if (segment_.t >= segment_.duration + 0.5 * dt) following_ = false;
  }
  if (chasing_) {
    chase_t_ += dt;
    // Arrived (as a followed segment, not on the tick rounding picks): q is
    // approached as by setGoal and reached exactly.
    if (chase_t_ >= chase_duration_ + 0.5 * dt) chasing_ = false;
  }
  if (braking_) {
    v_next = brake_v;
  } else if (following_ || chasing_) {
    if (following_) {
      setpointAt(segment_.t, &sp_, &sv_);
    } else {
      const double left = std::max(0.0, chase_duration_ - chase_t_);
      for (int j = 0; j < m.num_joints; ++j) {
        sp_[j] = goal_[j] - chase_v_[j] * left;
        sv_[j] = left > 0.0 ? chase_v_[j] : 0.0;
      }
    }
    for (int j = 0; j < m.num_joints; ++j) {
      if (m.joints[j].passive) continue;
      const Joint& jt = m.joints[j];
      // The setpoint's velocity, plus the approach to what is left of the
      // gap after it: at most the speed from which the gap can still close
      // without passing the setpoint (relative to it), so a command behind a
      // moving setpoint catches up instead of swinging about it; on the
      // setpoint (a gap that one tick closes) this is reaching it next tick.
      const double gap = sp_[j] - q_[j] - sv_[j] * dt;
      const double approach = std::min(std::abs(gap) / dt, approachSpeed(std::abs(gap), amax_[j], dt));
      double wanted = std::clamp(sv_[j] + std::copysign(approach, gap), -vmax_[j], vmax_[j]);
      wanted = std::min(wanted, approachSpeed(jt.upper - q_[j], amax_[j], dt));
      wanted = std::max(wanted, -approachSpeed(q_[j] - jt.lower, amax_[j], dt));
      const double dv = amax_[j] * dt;
      v_next[j] = std::clamp(std::clamp(wanted, v_[j] - dv, v_[j] + dv), -vmax_[j], vmax_[j]);
    }
    if (any_coupled_) blendCoupled(brake_v, dt, &v_next);
  } else {
    // The coupled joints' path parameter: the largest rates of the straight
    // line to their goals that no coupled joint's limits exceed.
    // A goal beyond a static limit counts as on it: the joint stops there.
    double line_v = INFINITY, line_a = INFINITY;
    for (int j = 0; j < m.num_joints; ++j) {
      const double e = std::abs(std::clamp(goal_[j], m.joints[j].lower, m.joints[j].upper) - q_[j]);
      if (!coupled_[j] || m.joints[j].passive || !(e > 0.0)) continue;
      line_v = std::min(line_v, vmax_[j] / e);
      line_a = std::min(line_a, amax_[j] / e);
    }
    for (int j = 0; j < m.num_joints; ++j) {
      if (m.joints[j].passive) continue;
      const double e = goal_[j] - q_[j];
      const double d = std::abs(e);
      const double line_d = std::abs(std::clamp(goal_[j], m.joints[j].lower, m.joints[j].upper) - q_[j]);
      const double vmax = coupled_[j] ? std::min(vmax_[j], line_v * line_d) : vmax_[j];
      const double a = coupled_[j] ? std::min(amax_[j], line_a * line_d) : amax_[j];
      double wanted = std::min({vmax, d / dt, approachSpeed(d, a, dt)});
      if (e < 0) wanted = -wanted;
      // Never toward a static limit faster than braking allows.
      const Joint& jt = m.joints[j];
      wanted = std::min(wanted, approachSpeed(jt.upper - q_[j], amax_[j], dt));
      wanted = std::max(wanted, -approachSpeed(q_[j] - jt.lower, amax_[j], dt));
      const double dv = amax_[j] * dt;
      v_next[j] = std::clamp(std::clamp(wanted, v_[j] - dv, v_[j] + dv), -vmax_[j], vmax_[j]);
    }
    if (any_coupled_) blendCoupled(brake_v, dt, &v_next);
  }
  advance(q_, v_next, dt, false, &q_next);
  // A joint on its own stops at its static limits by its approach speed;
  // the clamp only takes out rounding.
  for (int j = 0; j < m.num_joints; ++j)
    if (!coupled_[j]) q_next[j] = std::min(std::max(q_next[j], m.joints[j].lower), m.joints[j].upper);
  commit(q_next, v_next, dt);
  if (braking_ && atRest()) goal_ = q_;  // stopped: hold here
}

}  // namespace hrik::rt
