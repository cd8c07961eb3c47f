# Solver configuration: the defaults, written out (docs/solver_config.md).
# Every key is optional; a missing key keeps the value shown here.

# Whole-body algorithm: subchains (real time, no restarts),
# subchains-iterative (restarts from random torso poses while nothing valid
# was found: planning and reachability checks), or nonlinear (the
# baseline, LM over every joint: for comparison only).
variant: subchains

# The redundancy criteria, for whichever solver runs (the single-arm solver
# uses c2, c3 and c5; the nonlinear baseline c2, c3 and c5 with beyond_limit).
criteria:
  limit_margin_deg: 15      # c2 acts within this of a joint limit
  singular_margin: 0.26     # c5 acts below this singularity distance (a sine: ~ 15 deg)
  reach_margin: 1.0e-4      # metres: aim this far inside an arm's reach
  still_scale: 0.01         # c4: TCP motion (m + rad) at which the extra motion weight halves
  step_margin: 0.4          # c6 (tracking, single arm) acts beyond this fraction of a joint's step bound
  step_margin_whole_body: 0.7  # the same in the whole body
  tilt_margin: 0.5          # c5 while tracking: below this shoulder or wrist tilt
  weights:                  # all >= 0
    reach: 1.0e4            # per metre beyond the reach margin
    beyond_limit: 100       # c2, per radian beyond a limit (whole body, nonlinear)
    c1_elbow: 0             # elbow preference; > 0 needs an elbow point for every arm
    c2_limits: 1            # joint limits
    c3_motion: 0.05         # joint motion from the previous command, per radian
    c4_motion_still: 0.5    # extra motion weight while the targets stand still
    c5_singular: 0.1        # singularity avoidance
    c3_tracking_motion: 1   # c3 while tracking, per step bound of motion
    c6_step: 30             # tracking: per step bound beyond the margin
    c5_tracking_tilt: 30    # c5 while tracking (single arm): shoulder and wrist tilts
    c5_tracking_tilt_whole_body: 3  # the same in the whole body, and the elbow's bend
    c2_tracking_limits_whole_body: 4  # c2 while tracking, whole body
  # c1 targets per arm name, root frame, metres, e.g.
  #   right: [0.3, -0.5, 0.8]
  elbow_points: {}

# Models with a torso or several arms (justin).
whole_body:
  max_iterations: 4         # LM iterations per run (1 to 100)
  max_recovery_rounds: 5    # more runs from the best point while nothing valid was found (0 to 100)
  cost_change_tolerance: 1.0e-4   # stop when a step lowers the cost by less than this
  step_tolerance: 1.0e-6    # ... or moves the variables by less than this times their norm
  restarts: 1000            # subchains-iterative only: restarts at most (at least 1 there)
  seed: 1                   # random torso poses of the restarts, reseeded every solve
  restart_search_levels: 5  # 2^levels arm-angle samples per arm and restart, 0..16
  restart_draws: 16         # random torso poses tried per restart for one that keeps every wrist
                            # in reach and elbow within its limits (cheap test: torso chain only)
  derivatives: implicit     # implicit (the closed forms' joint rates) or finite-differences
  difference_step: 1.0e-7   # radians: differences where the rates do not apply (or everywhere)
  acquisition_levels: 8     # an acquisition: each arm, the torso as found, at its solution with the
                            # most room to the joint limits among 2^levels arm angles; 0: as found
  acquisition_torsos: 8     # ... and where that start has little room (a joint within a tenth of
                            # its range from a limit, an elbow nearly straight), up to this many
                            # other torso poses with their arms at their roomiest; 0: none

# Models that are a single S-R-S arm (lwr, iiwa14).
arm:
  max_iterations: 3                # LM iterations per solve (1 to 100)
  derivatives: finite-differences  # or automatic (Jets through the closed form)
  difference_step: 1.0e-7          # radians
  search_levels: 8                 # complete search: up to 2^levels arm angles, 0..16
  acquisition_levels: 8            # an acquisition: the solution with the most room to the joint
                                   # limits among 2^levels arm angles, 0..16; 0: the cold solve's own

# When a result counts as solved (every solver).
tolerances:
  position: 1.0e-6   # metres, TCP
  rotation: 1.0e-6   # radians, TCP
  limits: 1.0e-12    # radians a joint may sit beyond a limit (rounding)
  coupling: 1.0e-12  # radians a passive joint may differ from its coupling

# Tracking (a solve given the previous command): how far a joint may move in
# one solve, min(max_step, velocity_share * velocity limit * IK period); a
# solve that cannot stay within it is a flagged reconfiguration.
tracking:
  max_step: 0.1         # radians
  velocity_share: 1.0   # of each joint's velocity limit, (0, 1]; below 1 the interpolator
                        # has speed left to catch up (docs/tracking.md: the trade-off)
