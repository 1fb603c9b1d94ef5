# The Mini Cheetah heuristics with translational stepping zeroed (a1 = a0 = 0), the start of thesis Fig. 4-15
# (docs/adaptation.md).  Everything else is config/heuristics/mini_cheetah.yaml.
# Locomotion heuristic parameters for the MIT Mini Cheetah (thesis Table C.2, chapter 4).
# Velocities are in the heading frame (world rotated by yaw); footstep offsets are CoM-to-foot vectors in the
# same frame, projected on the ground.  Every key is required.
# An optional `enabled: [NAME, ...]` list (the block names below) switches heuristics on: [] = none, the
# thesis' base case (4.20); no list = all (docs/controller.md, "Heuristics").
robot: mini_cheetah

translational_stepping:      # r += a1 .* pdot + a0  (4.23); a1 = T_stance / 2 for the 0.25 s trot stance
  a1: [0.0, 0.0, 0.0]        # [s] zero: the adaptation starts from a1 = a0 = 0 (Fig. 4-15)
  a0: [0.0, 0.0, 0.0]        # [m]
in_place_turning:            # r_i += gain * yawdot * (z x r_hip,i) + a0  (4.26)
  gain: 0.125                # [s]
  a0: [0.0, 0.0, 0.0]        # [m]
high_speed_turning:          # r += a1 .* (pdot x Thetadot) + a0  (4.30); a1 = p_z / g = 0.29 / 9.81 (4.31)
  a1: [0.0296, 0.0296, 0.0]  # [s^2]
  a0: [0.0, 0.0, 0.0]        # [m]
capture_point:               # r += gain * sqrt(p_z / g) (pdot - pdot_des)  (Table C.1)
  gain: 1.0
orientation_compensation:    # roll = a1[0] pdot_y + a0[0], pitch = a1[1] pdot_x + a0[1]  (4.11-4.12)
  a1: [-0.05, 0.02]          # [rad s/m]; milder than the Cheetah 3 extraction, the Mini Cheetah trots flatter
  a0: [0.0, 0.0]             # [rad]
periodic_orientation:        # (roll, pitch) += b1 .* sin(c1 .* Phi + d1)  (4.13); c1 = 4 pi: two halves per cycle
  b1: [0.0, 0.01]            # [rad]
  c1: [12.566, 12.566]
  d1: [0.0, 3.0]
height_compensation:         # z offset = a2 v^2 + a1 v + a0, v = pdot_x  (Table 4.1)
  a2: -0.004                 # [s^2/m]: slightly lower at speed, more leg workspace
  a1: 0.0                    # [s]
  a0: 0.0                    # [m]
