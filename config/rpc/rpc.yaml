# Regularized Predictive Control: horizon, regularization weights, constraints, solver limits and the
# real-time machinery (thesis chapters 3 and 5).  Every key is required.  Units SI.
horizon:
  dt_nominal: 0.05            # [s] nominal segment length (Algorithm 1)
  num_segments: 10            # N
  velocity_tau: 0.2            # [s] reference velocity: current -> command (0: the command at once) ...
  velocity_deadband: 0.2       # [m/s] ... for the velocity error beyond this, per axis
weights:                      # W_k = diag(Q, R) (3.15)
  Q_p: [1.0e2, 1.0e2, 5.0e3]          # position x, y, z
  Q_theta: [1.0e4, 3.0e3, 5.0e2]      # roll, pitch, yaw (roll heavier: the trot pair's roll authority is small)
  Q_pdot: [1.0e3, 1.0e3, 1.0e2]       # velocity
  Q_thetadot: [1.0e2, 1.0e2, 5.0e1]   # angular rates (damping: robust to 20 ms solver latency)
  R_foot: [5.0e2, 5.0e2, 0.0]         # world foot position vs heuristic footstep
  R_force: [3.0e-2, 3.0e-2, 3.0e-2]   # force vs heuristic force
constraints:
  mu: 0.5                     # friction coefficient assumed (3.22)
  f_z_min: 1.0                # [N] minimum normal force in stance (3.21)
  f_z_max: 200.0              # [N] the knee (26 N m) gives 150-175 N with the foot under the hip at 0.20-0.27 m, more as the leg straightens or shares load with the hip
  tan_beta: 1.0               # kinematic cone (3.19), applied to the horizontal offset
  p_z_min: 0.12               # [m]
  p_z_max: 0.45               # [m]
solver:
  max_iterations: 100
  max_cpu_time: 0.05          # [s] IPOPT's own limit
  max_solve_time: 0.05        # [s] wall time after which a solution is dropped (thesis: 50 ms)
  tol: 1.0e-6
  linear_solver: ldl          # IPOPT's KKT solver: ldl (ours, 2-3.5x faster here, docs/rpc.md) or mumps
delay_compensation:           # (5.1)-(5.3)
  filter_alpha: 0.2           # weight of the newest solve time in the running average
  initial_solve_time: 0.01    # [s] before any solve was measured
solution_filter:              # thesis 5.3
  force_tau: 0.01             # [s] first-order smoothing of forces across solutions
  footstep_tau: 0.02          # [s] first-order smoothing of swing footsteps across solutions
gait_switch:                  # stand -> trot when pushed, back when settled (6.3.3)
  trigger_speed: 0.3          # [m/s] horizontal CoM speed
  trigger_tilt: 0.25          # [rad] roll or pitch
  settle_speed: 0.1           # [m/s]
  settle_tilt: 0.08           # [rad]
  settle_time: 0.5            # [s] settled this long before standing again
  recovery_gait: trot
  recovery_period: 0.3        # [s] period of the recovery gait; 0: its own T_P (quicker steps catch a push sooner)
