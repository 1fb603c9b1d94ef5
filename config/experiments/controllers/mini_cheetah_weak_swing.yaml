# The Mini Cheetah controller with weak swing-leg gains (a quarter of the shipped ones): the swing-tracking
# error of thesis Fig. 4-15, which makes the feet land off their planned footsteps (docs/adaptation.md).
# Everything else is config/controller/mini_cheetah.yaml.
# Locomotion controller of the Mini Cheetah: one set of gains for every gait and experiment.  Units SI.
stand_up:
  time: 1.0          # [s] joint interpolation to the stance
  handover_tilt: 0.0873  # [rad] (5 deg) a tilt past this ends the stand-up early: balancing levels the body on a slope
  kp: 40.0           # [N m/rad]
  kd: 1.0            # [N m s/rad]
damping:
  kd: 2.0            # [N m s/rad] safe stop: damping only
stance:
  kd: 0.3            # [N m s/rad] joint damping added to J^T f
swing:
  kp: 6.0            # [N m/rad] about a quarter of the shipped 25: the swing foot lags its trajectory (Fig. 4-15)
  kd: 0.2            # [N m s/rad] a quarter of the shipped 0.8
  height: 0.07       # [m] apex above the lift-off/touchdown line
  omega: 0.0         # [rad/s] Cartesian foot feedback (2.23); 0: the joint impedance alone
  zeta: 0.8          # damping ratio of that feedback
  seek_speed: 2.0    # [m/s] late contact: a stance foot not on the ground reaches down at this speed
  seek_depth: 0.12   # [m] at most this far below where it was when its contact was declared late
  min_foot_gap: 0.06  # [m] a swing footstep stays this far outboard of the foot across the body (two foot radii and 2 cm)
tracking:            # feedback on the plan's trajectory between RPC solutions (docs/controller.md)
  kp_position: [0.0, 0.0, 50.0]    # [1/s^2]
  kd_velocity: [2.0, 2.0, 20.0]    # [1/s]
  kp_orientation: [400.0, 400.0, 0.0]  # [1/s^2] roll, pitch, yaw
  kd_rate: [40.0, 40.0, 5.0]       # [1/s]
  max_correction: 100.0            # [N] per foot; 0: off
command:
  max_accel: 1.0     # [m/s^2] ramp of the velocity command
  max_yaw_accel: 4.0 # [rad/s^2]
  max_speed: 3.5     # [m/s] the thesis validation range (4.17)
  max_yaw_rate: 4.5  # [rad/s] the thesis validation range (4.19)
  hold_radius: 0.1   # [m] at a zero command the CoM is held within this of where it stopped (0: no hold) ...
  hold_leak: 2.0     # [s] ... and that point creeps after the CoM with this time constant (0: it does not)
  hold_max_speed: 0.3  # [m/s] no hold while the CoM is faster (the catching steps of a push go with it)
gait:                # the gait period while moving (thesis 2.27): T = 2 h tan(alpha_max) / |v + yawdot x r| + T_swing
  period_adaptation: false  # off until it passes everything (docs/controller.md, "Gait period"); cheetah-run --gait-period adapt
  alpha_max: 0.45    # [rad] largest leg angle hip -> foot over a stance (0.35 slowed the 1 m/s lateral trot)
  period_min: 0.25   # [s] never shorter; never longer than the gait's own period (Table 6.1)
adaptation:          # model-parameter learning laws (thesis 4.33-4.34; docs/controller.md, "Adaptation")
  enabled: []        # of pitch, stepping; [] = off (cheetah-run --adapt overrides)
  pitch:             # orientation compensation pitch = a1 pdot_x + a0; error: level body (0) - estimated pitch
    k0: 0.5          # a0 += k0 S per gait cycle, S the cycle's mean error [rad], while |v| < v_min
    k1: 0.5          # a1 += k1 S / v otherwise, v the cycle's mean commanded forward velocity
    v_min: 0.3       # [m/s]
    max_step_a0: 0.02    # [rad] at most per cycle
    max_step_a1: 0.02    # [rad s/m]
    range_a0: 0.2    # [rad] a0 stays within this of the heuristics file's value
    range_a1: 0.2    # [rad s/m]
  stepping:          # translational stepping r += a1 .* pdot + a0 (x, y); error: nominal footstep - touchdown
    k0: 0.5
    k1: 0.5
    v_min: 0.3       # [m/s] along the axis
    max_step_a0: 0.01    # [m] at most per cycle
    max_step_a1: 0.01    # [s]
    range_a0: 0.1    # [m]
    range_a1: 0.1    # [s]
safety:
  leg_timeout: 0.02  # [s] leg without fresh joint data -> damping
  max_tilt: 1.0      # [rad] beyond: damping (fallen)
files:
  rpc: ../../rpc/rpc.yaml                    # relative to this file
  heuristics: ../../heuristics/mini_cheetah.yaml
