# Locomotion heuristic parameters for MIT Cheetah 3 (thesis Table C.2, chapter 4; orientation values are the
# extracted fits (4.11)-(4.13)).  Velocities in the heading frame; every key is required.
# An optional `enabled: [NAME, ...]` list (the block names below) switches heuristics on: [] = none, the
# thesis' base case (4.20); no list = all (docs/controller.md, "Heuristics").
robot: cheetah3

translational_stepping:      # (4.23); a1 = T_stance / 2 for a 0.33 s trot stance
  a1: [0.165, 0.165, 0.0]
  a0: [0.0, 0.0, 0.0]
in_place_turning:            # (4.26)
  gain: 0.165
  a0: [0.0, 0.0, 0.0]
high_speed_turning:          # (4.30); a1 = p_z / g = 0.45 / 9.81  (4.31)
  a1: [0.0459, 0.0459, 0.0]
  a0: [0.0, 0.0, 0.0]
capture_point:
  gain: 1.0
orientation_compensation:    # (4.11): roll = -0.339 pdot_y + 0.00027; (4.12): pitch = 0.073 pdot_x - 0.0475
  a1: [-0.339, 0.073]
  a0: [0.00027, -0.0475]
periodic_orientation:        # (4.13): pitch = 0.023 sin(12.553 Phi + 2.999)
  b1: [0.0, 0.023]
  c1: [12.553, 12.553]
  d1: [0.0, 2.999]
height_compensation:
  a2: 0.0
  a1: 0.0
  a0: 0.0
